"""Step-level behaviour: BFGS scaling and the evaluations spent by the line search."""

from __future__ import annotations

import numpy as np
from biped_gaits.optim import Problem, solve
from biped_gaits.optim.bfgs import DampedBFGS
from biped_gaits.optim.kkt import kkt_error

from tests.optim.hs_problems import LIBRARY


def test_first_bfgs_update_scale_is_below_shanno_phua() -> None:
    """The initial scale is ``|y| / |s|``, well below the largest curvature ``y'y / s'y``."""
    hessian = np.diag([1.0, 1e4, 1.0])
    s = np.array([1.0, 1e-2, 0.0])
    y = hessian @ s
    bfgs = DampedBFGS(3)
    bfgs.update(s, y)
    assert np.all(np.linalg.eigvalsh(bfgs.matrix) > 0.0)
    # The unexplored third axis keeps the scale |y|/|s| (about 100), not y'y/s'y (about 5000).
    assert np.isclose(bfgs.matrix[2, 2], np.linalg.norm(y) / np.linalg.norm(s))
    assert bfgs.matrix[2, 2] < 0.1 * (y @ y) / (s @ y)


def test_no_second_order_correction_with_linear_constraints() -> None:
    """With linear constraints a rejected full step never costs a correction evaluation."""
    hs = next(p for p in LIBRARY if p.name == "HS048")
    result = solve(hs.problem(), np.array(hs.x0))
    assert result.status == "optimal"
    assert not any(record.second_order_correction for record in result.history)
    # One evaluation at x0 and one per iteration, plus the backtracks of the first step.
    assert result.nfev <= result.nit + 3


def test_constraint_generation_solves_the_whole_qp() -> None:
    """A QP with many more rows than variables: the working-set solution is the solution on all rows."""
    from biped_gaits.optim.qp import least_distance_qp, solve_qp

    rng = np.random.default_rng(7)
    n, m = 6, 400
    a = rng.standard_normal((n, n))
    bmat = a @ a.T + np.eye(n)
    g = 10.0 * rng.standard_normal(n)
    gmat = rng.standard_normal((m, n))
    u = rng.uniform(0.1, 1.0, m)  # d = 0 is feasible; far from every row is the unconstrained minimizer
    screened, whole = solve_qp(bmat, g, np.zeros((0, n)), np.zeros(0), gmat, u), least_distance_qp(
        bmat, g, np.zeros((0, n)), np.zeros(0), gmat, u)
    assert screened is not None and whole is not None
    assert np.abs(gmat @ whole.d - u).min() < 1e-9  # some row is active: the constraints matter
    assert np.allclose(screened.d, whole.d, atol=1e-10)
    assert np.allclose(bmat @ screened.d + g + gmat.T @ screened.z, 0.0, atol=1e-8)
    assert np.all(screened.z >= 0.0) and np.all(gmat @ screened.d - u <= 1e-9)


def test_gauss_newton_hessian_speeds_up_a_least_squares_problem() -> None:
    """Rosenbrock as ``|r|²`` in a disk: the Gauss–Newton matrix plus BFGS needs fewer iterations."""
    def residual(x: np.ndarray) -> np.ndarray:
        return np.array([10.0 * (x[1] - x[0] ** 2), 1.0 - x[0]])

    def jacobian(x: np.ndarray) -> np.ndarray:
        return np.array([[-20.0 * x[0], 10.0], [-1.0, 0.0]])

    common = {"objective": lambda x: float(residual(x) @ residual(x)),
              "gradient": lambda x: 2.0 * jacobian(x).T @ residual(x),
              "ineq": lambda x: np.array([x @ x - 1.5]), "ineq_jacobian": lambda x: 2.0 * x[None, :]}
    x0 = np.array([-1.2, 1.0])
    plain = solve(Problem(**common), x0)
    structured = solve(Problem(**common, hessian=lambda x: 2.0 * jacobian(x).T @ jacobian(x)), x0)
    assert plain.status == structured.status == "optimal"
    assert np.allclose(structured.x, plain.x, atol=1e-6)
    assert structured.nit < plain.nit


def test_a_row_of_roundoff_is_a_constant_row() -> None:
    """An active row whose gradient is roundoff (1e-17) gets no multiplier: it cannot balance the gradient.

    (The first sample of a quantity fixed at a phase start, such as gait 3's back-foot pitch, gives such rows;
    with a 1e15 multiplier they drove every merit penalty to its cap.)
    """
    from biped_gaits.optim.qp import solve_qp

    bmat, g = np.eye(2), np.array([-2.0, 1.0])
    gmat, u = np.array([[1e-17, -1e-17], [0.0, 1.0]]), np.array([0.0, 1.0])
    sol = solve_qp(bmat, g, np.zeros((0, 2)), np.zeros(0), gmat, u)
    assert sol is not None
    # d = -g pushes 1e-17 (d1 - d2) up to 3e-17, a violation of roundoff size, not a constraint.
    assert np.allclose(sol.d, [2.0, -1.0]) and np.all(sol.z == 0.0)


def test_a_wrong_nnls_solution_is_recomputed() -> None:
    """The least-distance solution is checked against its rows; a non-optimal NNLS point is replaced."""
    from biped_gaits.optim import qp

    e, f = np.array([[1.0, 0.0], [0.0, 1.0], [1.0, 1.0]]), np.array([1.0, 1.0, 3.0])
    assert not qp._solves_least_distance(e, f / 3.0, np.array([0.1, 0.0, 0.0]))
    w, z = qp._least_distance(e, f)  # type: ignore[misc]
    assert np.allclose(w, [1.5, 1.5]) and np.all(e @ w >= f - 1e-12) and np.all(z >= 0.0)


def test_structured_sr1_survives_overflow_and_exact_secants() -> None:
    """A non-finite ``H`` falls back to the floor; ``r = 0`` (the secant already holds) skips the update."""
    from biped_gaits.optim.structured import EIGENVALUE_FLOOR, StructuredSR1

    quasi_newton = StructuredSR1(2)
    hessian = np.diag([2.0, 3.0])
    quasi_newton.update(np.array([1.0, 0.0]), hessian @ np.array([1.0, 0.0]), hessian)
    assert quasi_newton.identity and np.all(quasi_newton.remainder == 0.0)
    assert np.allclose(quasi_newton.combined(np.full((2, 2), np.inf)), EIGENVALUE_FLOOR * np.eye(2))
    assert np.allclose(quasi_newton.combined(np.diag([-1.0, 5.0])), np.diag([EIGENVALUE_FLOOR, 5.0]))


def test_cancelling_multipliers_of_dependent_rows_do_not_scale_the_kkt_error_away():
    """Two opposite rows with multipliers of 1e15 cancel in the stationarity sum: they certify nothing, and the
    residual (the whole gradient here) must stay the error (a least-squares estimate had scaled a residual of 38
    to 4e-10 that way, and a gait 6 % of the way to its optimum was reported optimal after 0 iterations)."""
    g = np.array([1.0, 0.0])
    ji = np.array([[0.0, 1.0], [0.0, -1.0]])
    z = np.array([1e15, 1e15])
    error = kkt_error(g, np.zeros((0, 2)), ji, np.zeros(2), np.zeros(2), -np.ones(2), np.ones(2), np.zeros(0), z,
                      np.zeros(2))
    assert error >= 1.0
