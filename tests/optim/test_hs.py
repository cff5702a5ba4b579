"""Hock–Schittkowski library solved to published optima."""

from __future__ import annotations

import numpy as np
import pytest
from biped_gaits.optim import IterationRecord, solve

from tests.optim.hs_problems import HS035, HS071, LIBRARY, HSProblem

OBJECTIVE_RTOL = 1e-6
FEASIBILITY_TOL = 1e-8
FD_OBJECTIVE_RTOL = 1e-6
FD_PROBLEMS = ("HS007", "HS014", "HS035", "HS071", "HS076")


def _check(hs: HSProblem, analytic: bool, rtol: float, **options: object) -> None:
    result = solve(hs.problem(analytic=analytic), np.array(hs.x0), **options)
    assert result.status == "optimal", result.message
    assert result.success
    assert abs(result.fun - hs.f_opt) <= rtol * max(1.0, abs(hs.f_opt))
    assert result.max_violation <= FEASIBILITY_TOL
    assert len(result.history) >= result.nit


@pytest.mark.parametrize("hs", LIBRARY, ids=[p.name for p in LIBRARY])
def test_analytic_derivatives(hs: HSProblem) -> None:
    _check(hs, True, OBJECTIVE_RTOL)


@pytest.mark.parametrize("hs", LIBRARY, ids=[p.name for p in LIBRARY])
def test_proxsuite_qp_subproblems(hs: HSProblem) -> None:
    """The ProxQP engine, at the default tol=1e-8 as the least-distance solver (polished on its active sets)."""
    _check(hs, True, OBJECTIVE_RTOL, qp_solver="proxsuite", tol=1e-8)


@pytest.mark.parametrize("name", FD_PROBLEMS)
def test_forward_finite_differences(name: str) -> None:
    hs = next(p for p in LIBRARY if p.name == name)
    _check(hs, False, FD_OBJECTIVE_RTOL, tol=1e-6)


def test_central_finite_differences() -> None:
    _check(HS071, False, FD_OBJECTIVE_RTOL, finite_difference="central")


def test_kkt_multipliers_hs071() -> None:
    hs = HS071
    result = solve(hs.problem(), np.array(hs.x0))
    x, m = result.x, result.multipliers
    assert hs.eq_jacobian is not None and hs.ineq_jacobian is not None and hs.ineq is not None
    residual = (hs.gradient(x) + hs.eq_jacobian(x).T @ m.eq + hs.ineq_jacobian(x).T @ m.ineq + m.bounds)
    assert np.max(np.abs(residual)) <= 1e-6
    assert np.all(m.ineq >= 0)
    assert np.all(np.abs(m.ineq * hs.ineq(x)) <= 1e-8)
    assert m.bounds[0] < 0  # x1 = 1 sits on its lower bound
    assert np.allclose(m.bounds[1:], 0.0)
    assert hs.x_opt is not None
    assert np.allclose(x, hs.x_opt, atol=1e-6)


def test_callback_stops_and_records() -> None:
    seen: list[int] = []

    def stop_after_two(record: IterationRecord) -> bool:
        seen.append(record.iteration)
        return len(seen) >= 2

    result = solve(HS035.problem(), np.array(HS035.x0), callback=stop_after_two)
    assert seen == [0, 1]
    assert result.status == "failed"
    assert "callback" in result.message
    assert not result.success


def test_iteration_limit() -> None:
    result = solve(HS071.problem(), np.array(HS071.x0), max_iter=2)
    assert result.status == "iteration_limit"
    assert result.nit == 2
    assert not result.success
