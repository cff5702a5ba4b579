"""``optimize``: one gait at one speed, from a robot to a ``GaitResult``."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np
from scipy.optimize import minimize
from threadpoolctl import threadpool_limits

from .biped import Biped, load_robot
from .errors import InvalidInput
from .gaits import check_gait, half_step
from .options import GaitOptions
from .problem import GaitProblem
from .result import GaitResult, phase_records, robot_record, transition_records

FEASIBILITY_TOLERANCE = 1e-6
"""Largest violation (scaled units, see ``constraints``) of a result reported ``optimal``."""
DENSE_SAMPLES = 200
"""Samples per phase of the check between the optimization grid points."""
SOLVERS = ("optim", "slsqp")
PHASE_ONE_ITERATIONS = 1000
"""Iteration limit of the violation minimization after a failed solve."""
PHASE_ONE_RESTARTS = 3
"""Restarts of the violation minimization from where SLSQP broke down ("positive directional derivative")."""
DOUBTFUL_START_ITERATIONS = 100
"""Iteration limit of the solve from a start whose violation minimization converged outside the feasible set."""
FEASIBILITY_MARGIN = 1e-2
"""Violation, in multiples of ``FEASIBILITY_TOLERANCE``, at which phase 1 has found a feasible start."""
INFEASIBILITY_THRESHOLD = 1e-3
"""Smallest violation (scaled units) at a stationary point of the violation for the status ``infeasible``;
between ``FEASIBILITY_TOLERANCE`` and this the result is ``failed``, not proven infeasible."""


DERIVATIVES = ("exact", "finite_differences")


def _solve(solver: str, problem: GaitProblem, exact: bool, x0: np.ndarray, max_iter: int,
           tol: float) -> dict[str, Any]:
    """Minimize the criterion s.t. the speed equality, the inequalities and ``-1 <= y <= 1`` with ``solver``.

    With ``exact``, the derivatives are Pinocchio's (``GaitProblem.differentiate``) and optim gets the
    criterion's Gauss–Newton matrix as the known part of its Hessian (``optim.structured.StructuredSR1``:
    gait 4 of table3 from its phase-1 start in 31 iterations, 57 with a damped-BFGS remainder); else the
    solvers' finite differences, and optim's damped BFGS rescales its identity at each (re)start.
    """
    n = problem.layout.size
    lower, upper = -np.ones(n), np.ones(n)
    objective, eq, ineq = problem.objective, problem.equalities, problem.inequalities
    gradient: Callable | None = problem.objective_gradient if exact else None
    eq_jacobian: Callable | None = problem.equality_jacobian if exact else None
    ineq_jacobian: Callable | None = problem.inequality_jacobian if exact else None
    if solver == "optim":
        import optim  # this project's SQP; SciPy's SLSQP below needs no import of it

        result = optim.solve(optim.Problem(objective=objective, gradient=gradient, eq=eq, eq_jacobian=eq_jacobian,
                                           ineq=ineq, ineq_jacobian=ineq_jacobian, lb=lower, ub=upper,
                                           hessian=problem.objective_gauss_newton if exact else None), x0,
                             tol=tol, max_iter=max_iter, feasibility_tol=FEASIBILITY_TOLERANCE * 1e-2,
                             hessian_scaling=not exact)
        # JSON has no inf: a solve that never solved a QP has no KKT error (null).
        return {"x": result.x, "status": result.status, "message": result.message, "iterations": result.nit,
                "evaluations": result.nfev, "kkt_error": result.kkt_error if math.isfinite(result.kkt_error) else None}
    scipy_result = minimize(
        objective, x0, method="SLSQP", jac=gradient, bounds=list(zip(lower, upper, strict=True)),
        constraints=[{"type": "eq", "fun": eq, **({"jac": eq_jacobian} if exact else {})},
                     {"type": "ineq", "fun": lambda x: -ineq(x),
                      **({"jac": lambda x: -problem.inequality_jacobian(x)} if exact else {})}],
        options={"maxiter": max_iter, "ftol": tol})
    status = {0: "optimal", 9: "iteration_limit", 4: "infeasible"}.get(int(scipy_result.status), "failed")
    return {"x": scipy_result.x, "status": status, "message": str(scipy_result.message),
            "iterations": int(scipy_result.nit), "evaluations": int(scipy_result.nfev)}


def smallest_violation(problem: GaitProblem, y0: np.ndarray, max_iter: int,
                       exact: bool = False) -> tuple[np.ndarray, float, bool]:
    """Minimize the largest constraint violation over the bounds from ``y0`` (a phase-1 problem).

    ``min t  s.t.  c_in(y) ≤ t,  |c_eq(y)| ≤ t,  −1 ≤ y ≤ 1`` by SLSQP on ``(y, t)``, with the exact Jacobians
    when ``exact``; SLSQP restarts from where it broke down, up to ``PHASE_ONE_RESTARTS`` times. Returns the point,
    its largest violation and whether SLSQP converged: a KKT point of the min-max violation, a local certificate
    that no nearby point is feasible when ``t > 0``. It stops at the first iterate within ``FEASIBILITY_MARGIN``
    times ``FEASIBILITY_TOLERANCE`` of the feasible set (reported as converged): phase 1 needs a feasible point,
    not the most feasible one.
    """
    n = len(y0)

    def violations(z: np.ndarray) -> np.ndarray:
        equalities = problem.equalities(z[:n])
        return np.concatenate([problem.inequalities(z[:n]), equalities, -equalities]) - z[n]

    def jacobian(z: np.ndarray) -> np.ndarray:
        equalities = problem.equality_jacobian(z[:n])
        rows = np.vstack([problem.inequality_jacobian(z[:n]), equalities, -equalities])
        return np.hstack([rows, -np.ones((rows.shape[0], 1))])

    def stop_when_feasible(z: np.ndarray) -> None:
        if _largest_violation(problem, np.clip(z[:n], -1.0, 1.0)) <= FEASIBILITY_MARGIN * FEASIBILITY_TOLERANCE:
            raise StopIteration

    y = np.asarray(y0, dtype=float)
    for _ in range(PHASE_ONE_RESTARTS + 1):
        start = np.append(y, max(float(np.max(violations(np.append(y, 0.0)))), 0.0))
        run = minimize(lambda z: z[n], start, jac=lambda z: np.eye(n + 1)[n], method="SLSQP",
                       bounds=[(-1.0, 1.0)] * n + [(0.0, None)],
                       constraints=[{"type": "ineq", "fun": lambda z: -violations(z),
                                     **({"jac": lambda z: -jacobian(z)} if exact else {})}],
                       options={"maxiter": max_iter, "ftol": 1e-12}, callback=stop_when_feasible)
        y = np.clip(np.asarray(run.x[:n]), -1.0, 1.0)
        violation = _largest_violation(problem, y)
        if run.success or violation <= FEASIBILITY_MARGIN * FEASIBILITY_TOLERANCE:
            return y, violation, True
    return y, violation, False


def _largest_violation(problem: GaitProblem, y: np.ndarray) -> float:
    """Largest violation (scaled units) of the inequalities and of the speed equality at ``y``, 0 if none."""
    return max(float(np.max(problem.inequalities(y))), float(np.max(np.abs(problem.equalities(y)))), 0.0)


def _violations(problem: GaitProblem, y: np.ndarray, samples: int | None = None) -> tuple[dict[str, float], float]:
    """Largest violation per constraint group (``speed`` for the equality) at ``y``, and the criterion there."""
    step = half_step(problem.robot, problem.gait, problem.parameters(y), problem.options, samples)
    out: dict[str, float] = {}
    for name, value in zip(step.inequality_names(), step.inequalities(), strict=True):
        out[name] = max(out.get(name, 0.0), float(value) if math.isfinite(value) else math.inf)
    out["speed"] = abs(step.step - problem.speed * step.duration) / problem.robot.leg_length
    return out, step.cost


@threadpool_limits.wrap(limits=1, user_api="blas")
def optimize(
    robot: Biped | str | Path,
    gait: int,
    speed: float,
    *,
    options: GaitOptions | None = None,
    start: np.ndarray | None = None,
    output_samples: int = 50,
    solver: str = "optim",
    max_iter: int = 300,
    tol: float = 1e-6,
    derivatives: str = "exact",
    _retried: bool = False,
) -> GaitResult:
    """Optimize the cyclic gait ``gait`` (1..6) of ``robot`` at ``speed`` (m/s).

    Args:
        robot: a ``Biped``, a shipped robot name or a URDF path.
        gait: gait number of Table 1.
        speed: walking speed d/T, m/s.
        options: constraint settings (paper section 4.1 by default).
        start: parameter vector to start from (for instance a solved neighbour's ``parameters``); the kinematic
            guess by default.
        output_samples: evenly spaced samples per phase written to the result (the constraint grid is
            ``options.samples``).
        solver: ``"optim"`` (this project's SQP) or ``"slsqp"`` (SciPy's, for comparison).
        max_iter: iteration limit of the solver.
        tol: the solver's optimality tolerance.
        derivatives: ``"exact"`` (from Pinocchio's analytic derivatives, ``GaitProblem.differentiate``) or
            ``"finite_differences"`` (the solver's).
        _retried: internal, set on the one retry from a feasible point found after a failed solve.

    Returns:
        The result, ``status == "optimal"`` only when the solver converged and every constraint holds on the
        optimization grid to ``FEASIBILITY_TOLERANCE``.

    BLAS runs on one thread meanwhile: its threads only slow down the small matrices of a gait (measured: one
    evaluation with derivatives 16 ms on one thread, 34 ms on two), and sweeps run one solve per core.
    """
    robot = robot if isinstance(robot, Biped) else load_robot(robot)
    gait = check_gait(gait)
    if not isinstance(speed, int | float) or not math.isfinite(speed) or speed <= 0:
        raise InvalidInput(f"speed {speed!r} m/s: give a finite positive walking speed, e.g. 0.5")
    if output_samples < 2:
        raise InvalidInput(f"output_samples {output_samples}: give at least 2 output samples per phase")
    if solver not in SOLVERS:
        raise InvalidInput(f"unknown solver '{solver}': give one of {', '.join(SOLVERS)}")
    if derivatives not in DERIVATIVES:
        raise InvalidInput(f"unknown derivatives '{derivatives}': give one of {', '.join(DERIVATIVES)}")
    problem = GaitProblem(robot, gait, float(speed), options)
    exact = derivatives == "exact"
    problem.differentiate_every_evaluation = exact and solver == "optim"
    options = problem.options
    if start is None:
        y0 = problem.initial_guess()
    else:
        start = np.asarray(start, dtype=float)
        if start.shape != (problem.layout.size,) or not np.all(np.isfinite(start)):
            raise InvalidInput(f"start must be {problem.layout.size} finite parameters for gait {gait}")
        y0 = np.clip(problem.scaled(start), -1.0, 1.0)
    began = time.perf_counter()
    # A start that violates the constraints is first moved to the feasible set (phase 1): the SQP's elastic
    # iterations from far outside it crawl (gait 6 of table3 from the kinematic guess: 300 iterations).
    first = None
    if _largest_violation(problem, y0) > FEASIBILITY_TOLERANCE:
        first = smallest_violation(problem, y0, PHASE_ONE_ITERATIONS, exact)
        if first[1] <= FEASIBILITY_TOLERANCE:
            y0 = first[0]
    # Where the start's violation minimization converged outside the feasible set, the SQP gets a shorter
    # budget: that is a hint (not a proof: gait 1 at 1.1 m/s from the kinematic start stalls at 0.008, and the
    # SQP from there ends optimal in 24 iterations), and at speeds a gait cannot reach the SQP otherwise runs
    # its whole limit (300 iterations, 20 to 30 s) before the violation is minimized again from where it
    # stopped.
    doubtful = (first is not None and first[2] and first[1] > INFEASIBILITY_THRESHOLD
                and problem.evaluate(first[0]).regular)
    run = _solve(solver, problem, exact, y0, min(max_iter, DOUBTFUL_START_ITERATIONS) if doubtful else max_iter, tol)
    elapsed = time.perf_counter() - began
    y = np.asarray(run["x"], dtype=float)
    grid, grid_cost = _violations(problem, y)
    max_violation = max(grid.values())
    status, message = run["status"], run["message"]
    if status == "optimal" and not max_violation <= FEASIBILITY_TOLERANCE:
        status, message = "failed", f"the solver stopped at a point violating constraints by {max_violation:.3g}"
    elif status != "optimal" and max_violation > FEASIBILITY_TOLERANCE:
        # Is there a feasible point at all? Minimize the violation from where the solver stopped; the start's own
        # minimization ran before the solve (a start the solver left infeasible when it was feasible says
        # nothing about the feasible set). A solver that stopped where it started (a first QP it could not
        # solve) would repeat that minimization: its result is reused.
        if first is not None and np.array_equal(y, y0):
            from_end = first
        else:
            from_end = smallest_violation(problem, y, PHASE_ONE_ITERATIONS, exact)
        if from_end[1] <= FEASIBILITY_TOLERANCE and not _retried:
            return optimize(robot, gait, speed, options=options, start=problem.parameters(from_end[0]),
                            output_samples=output_samples, solver=solver, max_iter=max_iter, tol=tol,
                            derivatives=derivatives, _retried=True)
        y_best, violation, converged = min([from_end, first or (y0, 0.0, True)], key=lambda attempt: attempt[1])
        regular = problem.evaluate(y_best).regular
        if converged and regular and violation > INFEASIBILITY_THRESHOLD:
            status, y = "infeasible", y_best
            grid, grid_cost = _violations(problem, y)
            max_violation = max(grid.values())
            message = (f"gait {gait} of {robot.name} cannot walk at {speed:g} m/s: minimizing the largest constraint "
                       f"violation from the start and from where the solver stopped ({message}) converged, at "
                       f"best to {violation:.3g} (a local minimum: another start may still find a gait)")
        else:
            status = "failed" if status == "infeasible" else status
            message += (f"; minimizing the violation from there and from the start reached {violation:.3g}"
                        f"{'' if converged else ' without converging'}"
                        f"{'' if regular else ' where the toe rotation has no time law (no evidence either way)'}")
        worst = sorted(grid.items(), key=lambda item: -item[1])[:3]
        message = f"{message}; largest violations: " + ", ".join(f"{k} {v:.3g}" for k, v in worst)
    dense, cost = _violations(problem, y, DENSE_SAMPLES)
    output = half_step(robot, gait, problem.parameters(y), problem.options, output_samples)
    details = {k: v for k, v in run.items() if k not in ("x", "status", "message")}
    solver_record = {"name": solver, "time_s": elapsed, "grid_cost": grid_cost,
                     "derivatives": "exact" if exact else "finite_differences", **details}
    return GaitResult(
        robot=robot_record(robot), gait=gait, speed=float(speed), status=status, message=message,
        cost=cost, step_length=output.step, duration=output.duration, max_violation=max_violation,
        solver=solver_record, parameters=problem.parameters(y).tolist(),
        phases=phase_records(output), transitions=transition_records(output),
        options=asdict(problem.options),
        violations={"grid": max_violation, "between_grid_points": max(dense.values()),
                    **{f"grid.{k}": v for k, v in grid.items()}},
    )
