"""``optimize``: one gait at one speed, from a robot to a ``GaitResult``."""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Any

import numpy as np
from scipy.optimize import minimize

import optim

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


def _solve_optim(problem: GaitProblem, y0: np.ndarray, max_iter: int, tol: float) -> dict[str, Any]:
    n = len(y0)
    nlp = optim.Problem(objective=problem.objective, eq=problem.equalities, ineq=problem.inequalities,
                        lb=-np.ones(n), ub=np.ones(n))
    result = optim.solve(nlp, y0, tol=tol, max_iter=max_iter, feasibility_tol=FEASIBILITY_TOLERANCE * 1e-2)
    return {"x": result.x, "status": result.status, "message": result.message, "iterations": result.nit,
            "evaluations": result.nfev, "kkt_error": result.kkt_error}


def _solve_slsqp(problem: GaitProblem, y0: np.ndarray, max_iter: int, tol: float) -> dict[str, Any]:
    result = minimize(
        problem.objective, y0, method="SLSQP", bounds=[(-1.0, 1.0)] * len(y0),
        constraints=[{"type": "eq", "fun": problem.equalities},
                     {"type": "ineq", "fun": lambda y: -problem.inequalities(y)}],
        options={"maxiter": max_iter, "ftol": tol})
    status = {0: "optimal", 9: "iteration_limit", 4: "infeasible"}.get(int(result.status), "failed")
    return {"x": result.x, "status": status, "message": str(result.message), "iterations": int(result.nit),
            "evaluations": int(result.nfev)}


def _violations(problem: GaitProblem, y: np.ndarray, samples: int | None = None) -> tuple[dict[str, float], float]:
    """Largest violation per constraint group (``speed`` for the equality) at ``y``, and the criterion there."""
    step = half_step(problem.robot, problem.gait, problem.parameters(y), problem.options, samples)
    out: dict[str, float] = {}
    for name, value in zip(step.inequality_names(), step.inequalities(), strict=True):
        out[name] = max(out.get(name, 0.0), float(value) if math.isfinite(value) else math.inf)
    out["speed"] = abs(step.step - problem.speed * step.duration) / problem.robot.leg_length
    return out, step.cost


def optimize(
    robot: Biped | str | Path,
    gait: int,
    speed: float,
    *,
    options: GaitOptions | None = None,
    start: np.ndarray | None = None,
    samples: int = 50,
    solver: str = "optim",
    max_iter: int = 300,
    tol: float = 1e-6,
) -> GaitResult:
    """Optimize the cyclic gait ``gait`` (1..6) of ``robot`` at ``speed`` (m/s).

    Args:
        robot: a ``Biped``, a shipped robot name or a URDF path.
        gait: gait number of Table 1.
        speed: walking speed d/T, m/s.
        options: constraint settings (paper section 4.1 by default).
        start: parameter vector to start from (for instance a solved neighbour's ``parameters``); the kinematic
            guess by default.
        samples: evenly spaced output samples per phase written to the result.
        solver: ``"optim"`` (this project's SQP) or ``"slsqp"`` (SciPy's, for comparison).
        max_iter: iteration limit of the solver.
        tol: the solver's optimality tolerance.

    Returns:
        The result, ``status == "optimal"`` only when the solver converged and every constraint holds on the
        optimization grid to ``FEASIBILITY_TOLERANCE``.
    """
    robot = robot if isinstance(robot, Biped) else load_robot(robot)
    gait = check_gait(gait)
    if not isinstance(speed, int | float) or not math.isfinite(speed) or speed <= 0:
        raise InvalidInput(f"speed {speed!r} m/s: give a finite positive walking speed, e.g. 0.5")
    if samples < 2:
        raise InvalidInput(f"samples {samples}: give at least 2 output samples per phase")
    if solver not in SOLVERS:
        raise InvalidInput(f"unknown solver '{solver}': give one of {', '.join(SOLVERS)}")
    problem = GaitProblem(robot, gait, float(speed), options)
    if start is None:
        y0 = problem.initial_guess()
    else:
        start = np.asarray(start, dtype=float)
        if start.shape != (problem.layout.size,) or not np.all(np.isfinite(start)):
            raise InvalidInput(f"start must be {problem.layout.size} finite parameters for gait {gait}")
        y0 = np.clip(problem.scaled(start), -1.0, 1.0)
    began = time.perf_counter()
    run = (_solve_optim if solver == "optim" else _solve_slsqp)(problem, y0, max_iter, tol)
    elapsed = time.perf_counter() - began
    y = np.asarray(run["x"], dtype=float)
    grid, grid_cost = _violations(problem, y)
    max_violation = max(grid.values())
    status, message = run["status"], run["message"]
    if status == "optimal" and not max_violation <= FEASIBILITY_TOLERANCE:
        status, message = "failed", f"the solver stopped at a point violating constraints by {max_violation:.3g}"
    elif status != "optimal":
        worst = sorted(grid.items(), key=lambda item: -item[1])[:3]
        message = f"{message}; largest violations: " + ", ".join(f"{k} {v:.3g}" for k, v in worst)
    dense, cost = _violations(problem, y, DENSE_SAMPLES)
    output = half_step(robot, gait, problem.parameters(y), problem.options, samples)
    details = {k: v for k, v in run.items() if k not in ("x", "status", "message")}
    solver_record = {"name": solver, "time_s": elapsed, "grid_cost": grid_cost, **details}
    return GaitResult(
        robot=robot_record(robot), gait=gait, speed=float(speed), status=status, message=message,
        cost=cost, step_length=output.step, duration=output.duration, max_violation=max_violation,
        solver=solver_record, parameters=problem.parameters(y).tolist(),
        phases=phase_records(output), transitions=transition_records(output),
        violations={"grid": max_violation, "between_grid_points": max(dense.values()),
                    **{f"grid.{k}": v for k, v in grid.items()}},
    )
