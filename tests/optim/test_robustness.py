"""Infeasible problems, inconsistent linearizations and bad input."""

from __future__ import annotations

import numpy as np
import pytest
from biped_gaits.optim import BoundsError, NonFiniteError, OptimError, OptionError, Problem, ShapeError, solve
from biped_gaits.optim.options import QP_SOLVERS

FEASIBILITY_TOL = 1e-8
OBJECTIVE_TOL = 1e-6
SEED = 1234


def _disk_and_halfplane() -> Problem:
    """x'x <= 1 and x1 + x2 >= 3: disjoint, smallest l1 violation near (0.707, 0.707)."""
    return Problem(
        objective=lambda x: float(x @ x),
        gradient=lambda x: 2 * x,
        ineq=lambda x: np.array([x @ x - 1.0, 3.0 - x[0] - x[1]]),
        ineq_jacobian=lambda x: np.array([2 * x, [-1.0, -1.0]]))


@pytest.mark.parametrize("qp_solver", QP_SOLVERS)
def test_infeasible_problem_reports_violation(qp_solver: str) -> None:
    result = solve(_disk_and_halfplane(), np.array([2.0, -1.0]), qp_solver=qp_solver)
    assert result.status == "infeasible"
    assert not result.success
    assert result.max_violation > 0.1
    assert result.max_violation == min(r.max_violation for r in result.history)


@pytest.mark.parametrize("qp_solver", QP_SOLVERS)
def test_inconsistent_first_linearization_is_solved(qp_solver: str) -> None:
    """At x0 = (0.5, 0) the linearized rows read 2(d1 + d2) = 3 and d1 + d2 <= -0.5.

    The problem itself is feasible (x1 + x2 = 2, x2^2 >= 2); optimum 8 - 4 sqrt(2).
    """
    problem = Problem(
        objective=lambda x: float(x @ x),
        gradient=lambda x: 2 * x,
        eq=lambda x: np.array([2.0 * (x[0] + x[1] - 2.0)]),
        eq_jacobian=lambda x: np.array([[2.0, 2.0]]),
        ineq=lambda x: np.array([x[0] + x[1] - x[1] ** 2]),
        ineq_jacobian=lambda x: np.array([[1.0, 1.0 - 2.0 * x[1]]]))
    result = solve(problem, np.array([0.5, 0.0]), qp_solver=qp_solver)
    assert result.history[0].elastic
    assert result.status == "optimal", result.message
    assert abs(result.fun - (8.0 - 4.0 * np.sqrt(2.0))) <= OBJECTIVE_TOL
    assert result.max_violation <= FEASIBILITY_TOL


def test_random_quadratic_with_bounds() -> None:
    rng = np.random.default_rng(SEED)
    n = 12
    a = rng.standard_normal((n, n))
    q = a @ a.T + n * np.eye(n)
    c = rng.standard_normal(n)
    problem = Problem(objective=lambda x: float(0.5 * x @ q @ x + c @ x), gradient=lambda x: q @ x + c,
                      lb=-0.1 * np.ones(n), ub=0.1 * np.ones(n))
    result = solve(problem, np.zeros(n))
    assert result.status == "optimal"
    g = q @ result.x + c
    assert np.allclose(g + result.multipliers.bounds, 0.0, atol=1e-7)


def _simple() -> Problem:
    return Problem(objective=lambda x: float(x @ x), gradient=lambda x: 2 * x)


def test_nan_x0() -> None:
    with pytest.raises(NonFiniteError, match="x0"):
        solve(_simple(), np.array([1.0, np.nan]))


def test_x0_not_vector() -> None:
    with pytest.raises(ShapeError, match="1-D"):
        solve(_simple(), np.ones((2, 2)))


def test_bounds_shape() -> None:
    problem = Problem(objective=lambda x: float(x @ x), lb=np.zeros(3))
    with pytest.raises(ShapeError, match="lb"):
        solve(problem, np.ones(2))


def test_lb_greater_than_ub() -> None:
    problem = Problem(objective=lambda x: float(x @ x), lb=np.array([0.0, 2.0]), ub=np.array([1.0, 1.0]))
    with pytest.raises(BoundsError, match="lb > ub"):
        solve(problem, np.ones(2))


def test_wrong_gradient_shape() -> None:
    problem = Problem(objective=lambda x: float(x @ x), gradient=lambda x: np.ones(3))
    with pytest.raises(ShapeError, match="gradient"):
        solve(problem, np.ones(2))


def test_wrong_jacobian_shape() -> None:
    problem = Problem(objective=lambda x: float(x @ x), eq=lambda x: np.array([x[0] - 1.0]),
                      eq_jacobian=lambda x: np.ones((2, 2)))
    with pytest.raises(ShapeError, match="eq_jacobian"):
        solve(problem, np.ones(2))


def test_nan_objective_at_x0() -> None:
    problem = Problem(objective=lambda x: float("nan"))
    with pytest.raises(NonFiniteError, match="objective"):
        solve(problem, np.ones(2))


def test_unknown_option() -> None:
    with pytest.raises(OptionError, match="unknown option"):
        solve(_simple(), np.ones(2), feasiblity_tol=1e-6)


def test_errors_share_root() -> None:
    for exc in (ShapeError, NonFiniteError, BoundsError, OptionError):
        assert issubclass(exc, OptimError)
        assert issubclass(exc, ValueError)


def test_wrong_hessian_shape() -> None:
    problem = Problem(objective=lambda x: float(x @ x), gradient=lambda x: 2 * x, hessian=lambda x: np.eye(3))
    with pytest.raises(ShapeError, match="hessian"):
        solve(problem, np.zeros(2))


def test_unknown_qp_solver() -> None:
    with pytest.raises(OptionError, match="qp_solver"):
        solve(_simple(), np.zeros(2), qp_solver="quadprog")
