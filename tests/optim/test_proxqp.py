"""The ProxQP engine against the least-distance solver on QPs with the rows the SQP poses."""

from __future__ import annotations

import numpy as np
from biped_gaits.optim.proxqp import ProxQP
from biped_gaits.optim.qp import QPSolution, least_distance_qp, solve_qp

ENGINE = ProxQP(eps_abs=1e-10, eps_infeasible=1e-9)


def _qp(seed: int) -> tuple[np.ndarray, ...]:
    """A QP with general rows, a zero row ``0 d <= 0``, bound rows ``2 d_j <= 0.25``, ``-d_j <= 0.25``, an equality."""
    rng = np.random.default_rng(seed)
    n, m = 5, 12
    root = rng.standard_normal((n, n))
    bmat = root @ root.T + 0.1 * np.eye(n)
    g = 5.0 * rng.standard_normal(n)
    a = rng.standard_normal((1, n))
    b = np.array([0.05])
    gmat = np.vstack([rng.standard_normal((m, n)), np.zeros((1, n)), 2.0 * np.eye(n), -np.eye(n)])
    u = np.concatenate([rng.uniform(0.1, 1.0, m), [0.0], np.full(2 * n, 0.25)])
    return bmat, g, a, b, gmat, u


def _assert_same(sol: QPSolution | None, ref: QPSolution | None) -> None:
    assert sol is not None and ref is not None
    assert np.allclose(sol.d, ref.d, atol=1e-9)
    assert np.allclose(sol.y, ref.y, atol=1e-8)
    assert np.allclose(sol.z, ref.z, atol=1e-8)


def test_zero_rows_and_bounds_as_boxes_give_the_least_distance_solution() -> None:
    """A zero row made ProxQP certify feasible QPs infeasible; bound rows go in as boxes, multipliers come back."""
    bounds_active = 0
    for seed in range(5):
        bmat, g, a, b, gmat, u = _qp(seed)
        sol, ref = ENGINE(bmat, g, a, b, gmat, u), least_distance_qp(bmat, g, a, b, gmat, u)
        _assert_same(sol, ref)
        assert ref is not None
        bounds_active += int(np.count_nonzero(ref.z[-10:]))
    assert bounds_active >= 5  # the boxes matter


def test_a_violated_constant_row_makes_the_qp_inconsistent() -> None:
    bmat, g, a, b, gmat, u = _qp(0)
    u[12] = -1e-3  # 0 d <= -1e-3
    assert ENGINE(bmat, g, a, b, gmat, u) is None
    assert least_distance_qp(bmat, g, a, b, gmat, u) is None


def test_an_inconsistent_qp_is_reported() -> None:
    bmat, g, a, b, gmat, u = _qp(1)
    rows = np.vstack([gmat, -gmat[:1]])
    assert ENGINE(bmat, g, a, b, rows, np.concatenate([u, [-u[0] - 1.0]])) is None  # G_0 d <= u_0 and >= u_0 + 1


def test_the_polished_solution_is_exact_and_reproducible() -> None:
    """The active-set polish gives the exact solution, the same bits after other allocations in between."""
    bmat, g, a, b, gmat, u = _qp(2)
    first = ENGINE(bmat, g, a, b, gmat, u)
    clutter = [np.ones(k * 7 + 3) for k in range(200)]
    second = ENGINE(bmat, g, a, b, gmat, u)
    assert len(clutter) == 200 and first is not None and second is not None
    assert np.array_equal(first.d, second.d) and np.array_equal(first.z, second.z)
    active = first.z > 0.0
    assert np.max(np.abs(gmat[active] @ first.d - u[active])) <= 1e-12
    assert np.max(np.abs(bmat @ first.d + g + a.T @ first.y + gmat.T @ first.z)) <= 1e-12


def test_constraint_generation_with_proxqp_warm_starts() -> None:
    """Many rows: the working sets, warm-started, end at the solution on all rows."""
    rng = np.random.default_rng(7)
    n, m = 6, 400
    root = rng.standard_normal((n, n))
    bmat = root @ root.T + np.eye(n)
    g = 10.0 * rng.standard_normal(n)
    gmat = rng.standard_normal((m, n))
    u = rng.uniform(0.1, 1.0, m)
    empty = np.zeros((0, n)), np.zeros(0)
    _assert_same(solve_qp(bmat, g, *empty, gmat, u, ENGINE), least_distance_qp(bmat, g, *empty, gmat, u))


def test_a_qp_proxqp_does_not_solve_in_its_budget_is_solved_by_the_least_distance_engine(monkeypatch) -> None:
    """Out of iterations is no proof of inconsistency: the QP gets the least-distance solution, not None."""
    from biped_gaits.optim import proxqp

    monkeypatch.setattr(proxqp, "MAX_ITER", 1)
    monkeypatch.setattr(proxqp, "MAX_INNER_ITER", 1)
    bmat, g, a, b, gmat, u = _qp(11)
    assert isinstance(ENGINE._proxqp(bmat, g, a, b, gmat[:12], u[:12], proxqp._Boxes(gmat, u, np.arange(13, 23), 5),
                                     None), proxqp._Failed)
    _assert_same(ENGINE(bmat, g, a, b, gmat, u), least_distance_qp(bmat, g, a, b, gmat, u))
