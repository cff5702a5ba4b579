"""``optimize``: one gait at one speed, from a robot to a ``GaitResult``."""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, replace
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from threadpoolctl import threadpool_limits

from ..errors import BipedGaitsWarning, InvalidInput
from ..motion.gaits import GAITS, check_gait, layout, sampled_half_step
from ..motion.limits import binding_statement
from ..motion.quadrature import PhaseGrid
from ..options import DEFAULT_STARTS, GaitOptions, check_output_samples
from ..robot.biped import Biped, load_robot
from . import starts as portfolio
from .explanations import explain_problem
from .forks import checked_workers, default_workers, run_all
from .live import Board, Leading
from .problem import FEASIBILITY_TOLERANCE, GaitProblem, check_reachable_speed
from .refinement import Solve, dense_check, refine
from .result import GaitResult, phase_records, robot_record, transition_records

if TYPE_CHECKING:
    from ..optim.result import IterationRecord

REFINEMENT = "refinement"
"""The progress board's name for the best start's refinement solves."""
SOLVERS = ("optim", "slsqp")
PHASE_ONE_ITERATIONS = 1000
"""Iteration limit of the violation minimization after a failed solve."""
PHASE_ONE_RESTARTS = 3
"""Restarts of the violation minimization from where its engine stopped short of convergence (SLSQP: "positive
directional derivative")."""
PHASE_ONE_TOLERANCE = 1e-6
"""optim's KKT tolerance in phase 1 (``_phase_one_optim``): the objective ``t`` has a unit gradient, so it bounds
the first-order decrease of the largest violation (scaled units) per unit step of ``y`` at a converged point."""
DOUBTFUL_START_ITERATIONS = 100
"""Iteration limit of the solve from a start whose violation minimization converged outside the feasible set."""
FEASIBILITY_MARGIN = 1e-2
"""Violation, in multiples of ``FEASIBILITY_TOLERANCE``, at which phase 1 has found a feasible start."""
INFEASIBILITY_THRESHOLD = 1e-3
"""Smallest violation (scaled units) at a stationary point of the violation for the status ``infeasible``;
between ``FEASIBILITY_TOLERANCE`` and this the result is ``failed``, not proven infeasible."""


SLSQP_KKT_TOLERANCE = 0.05
"""Largest relative KKT error (``kkt_error``) of a point SLSQP reports converged for the status ``optimal``.
SLSQP stops on a small change of the objective, not on the KKT conditions: measured, 3e-3 to 4e-3 at optima
that optim reaches too on table3 (gaits 1 and 2 at 0.5 and 0.4 m/s) and 0.02 on the biped of
tests/test_own_biped.py (gait 1 at 0.5 m/s); 0.69 at table3's gait 3 'optimal' at 1584 N² m s at 0.7 m/s from
the kinematic guess (optim reaches 1466 from there). It once stopped after one iteration, 'optimal', at 19701 on
gait 1 where other starts reach 750. The test tells a point that is no KKT point, not which local optimum."""
DERIVATIVES = ("exact", "finite_differences")


def _solve(solver: str, problem: GaitProblem, exact: bool, x0: np.ndarray, max_iter: int,
           tol: float, report: Callable[[IterationRecord], None] | None = None) -> dict[str, Any]:
    """Minimize the criterion s.t. the speed equality, the inequalities and ``-1 <= y <= 1`` with ``solver``.

    With ``exact``, the derivatives are Pinocchio's (``GaitProblem.differentiate``) and optim gets the
    criterion's Gauss–Newton matrix as the known part of its Hessian (``optim.structured.StructuredSR1``:
    gait 4 of table3 from its phase-1 start in 31 iterations, 57 with a damped-BFGS remainder); else the
    solvers' finite differences, and optim's damped BFGS rescales its identity at each (re)start. optim calls
    ``report`` at each iteration (SLSQP does not).
    """
    nlp = problem.nlp(exact)
    if solver == "optim":
        from biped_gaits import optim  # this project's SQP; SciPy's SLSQP below needs no import of it

        result = optim.solve(nlp, x0, tol=tol, max_iter=max_iter, feasibility_tol=FEASIBILITY_TOLERANCE * 1e-2,
                             hessian_scaling=not exact, callback=report)  # it returns None: go on
        # JSON has no inf: a solve that never solved a QP has no KKT error (null).
        return {"x": result.x, "status": result.status, "message": result.message, "iterations": result.nit,
                "evaluations": result.nfev, "kkt_error": result.kkt_error if math.isfinite(result.kkt_error) else None}
    from scipy.optimize import minimize  # imported where SLSQP runs (``import scipy.optimize`` takes 0.3 s)

    scipy_result = minimize(
        problem.objective, x0, method="SLSQP", jac=nlp.gradient, bounds=[(-1.0, 1.0)] * problem.layout.size,
        constraints=[{"type": "eq", "fun": problem.equalities, **({"jac": nlp.eq_jacobian} if exact else {})},
                     {"type": "ineq", "fun": lambda x: -problem.inequalities(x),
                      **({"jac": lambda x: -problem.inequality_jacobian(x)} if exact else {})}],
    options={"maxiter": max_iter, "ftol": tol})
    status = {0: "optimal", 9: "iteration_limit", 4: "infeasible"}.get(int(scipy_result.status), "failed")
    message = str(scipy_result.message)
    kkt = kkt_error(problem, scipy_result.x)
    if status == "optimal" and kkt > SLSQP_KKT_TOLERANCE:
        status, message = "failed", (f"SLSQP reported convergence ({message}) at a point whose KKT error is "
                                     f"{kkt:.2g} (relative to the gradient; optim's test with least-squares "
                                     f"multipliers; above {SLSQP_KKT_TOLERANCE:g})")
    return {"x": scipy_result.x, "status": status, "message": message, "iterations": int(scipy_result.nit),
            "evaluations": int(scipy_result.nfev), "kkt_error": kkt}


def kkt_error(problem: GaitProblem, y: np.ndarray) -> float:
    """The scaled KKT error of ``optim.kkt`` at ``y`` with least-squares multipliers, relative to the gradient.

    Divided by ``max(1, ||∇f||∞)``: SLSQP stops on a small change of the objective, and at the optima optim
    reaches too its points have absolute errors of 1e-3 to 1e-2 with gradients of 10 to 200 (scaled units).
    """
    from biped_gaits.optim.kkt import kkt_error as error
    from biped_gaits.optim.kkt import least_squares_multipliers

    y = np.clip(np.asarray(y, dtype=float), -1.0, 1.0)
    lower, upper = -np.ones(len(y)), np.ones(len(y))
    arrays = (problem.objective_gradient(y), problem.equality_jacobian(y), problem.inequality_jacobian(y),
              problem.inequalities(y))
    absolute = error(*arrays, y, lower, upper, *least_squares_multipliers(*arrays, y, lower, upper))
    return float(absolute / max(1.0, float(np.max(np.abs(arrays[0])))))


def smallest_violation(problem: GaitProblem, y0: np.ndarray, max_iter: int, exact: bool = False,
                       solver: str = "optim") -> tuple[np.ndarray, float, bool]:
    """Minimize the largest constraint violation over the bounds from ``y0`` (a phase-1 problem).

    ``min t  s.t.  c_in(y) ≤ t,  |c_eq(y)| ≤ t,  −1 ≤ y ≤ 1`` on ``(y, t)`` by ``solver`` (``_PHASE_ONE``: optim's
    SQP or SciPy's SLSQP), with the exact Jacobians when ``exact``; the engine restarts from where it stopped short
    of convergence, up to ``PHASE_ONE_RESTARTS`` times. Returns the point, its largest violation and whether the
    engine converged: a KKT point of the min-max violation, a local certificate that no nearby point is feasible
    when ``t > 0``. It stops at the first iterate within ``FEASIBILITY_MARGIN`` times ``FEASIBILITY_TOLERANCE`` of
    the feasible set (reported as converged): phase 1 needs a feasible point, not the most feasible one.
    ``solver`` is a name of ``SOLVERS``, the gait's solver (``--solver slsqp`` runs both on SciPy's SLSQP).
    """
    phase = _PhaseOne(problem, len(y0), exact)
    y = np.asarray(y0, dtype=float)
    for _ in range(PHASE_ONE_RESTARTS + 1):
        z, converged = _PHASE_ONE[solver](phase, np.append(y, phase.largest(y)), max_iter)
        end = np.clip(z[:phase.n], -1.0, 1.0)
        violation = phase.largest(end)
        if converged or violation <= FEASIBILITY_MARGIN * FEASIBILITY_TOLERANCE:
            return end, violation, True
        if np.array_equal(end, y):  # the engine did not move: a restart would repeat it
            break
        y = end
    return y, violation, False


@dataclass(frozen=True)
class _PhaseOne:
    """The phase-1 problem of ``smallest_violation`` in ``z = (y, t)``: its constraints, Jacobian and stop test."""

    problem: GaitProblem
    n: int
    """Variables of the gait (``z`` has one more: ``t``)."""
    exact: bool

    def violations(self, z: np.ndarray) -> np.ndarray:
        """``c_in(y) − t``, ``c_eq(y) − t``, ``−c_eq(y) − t`` (scaled units), feasible where ``≤ 0``."""
        equalities = self.problem.equalities(z[:self.n])
        return np.concatenate([self.problem.inequalities(z[:self.n]), equalities, -equalities]) - z[self.n]

    def jacobian(self, z: np.ndarray) -> np.ndarray:
        """Jacobian of ``violations`` with respect to ``z``."""
        equalities = self.problem.equality_jacobian(z[:self.n])
        rows = np.vstack([self.problem.inequality_jacobian(z[:self.n]), equalities, -equalities])
        return np.hstack([rows, -np.ones((rows.shape[0], 1))])

    def gradient(self, z: np.ndarray) -> np.ndarray:
        """Gradient of the objective ``t``."""
        return np.eye(self.n + 1)[self.n]

    def largest(self, y: np.ndarray) -> float:
        """The largest violation at ``y`` (``_largest_violation``)."""
        return _largest_violation(self.problem, y)

    def feasible(self, z: np.ndarray) -> bool:
        """Whether ``z``'s ``y`` is within ``FEASIBILITY_MARGIN × FEASIBILITY_TOLERANCE`` of the feasible set."""
        return self.largest(np.clip(z[:self.n], -1.0, 1.0)) <= FEASIBILITY_MARGIN * FEASIBILITY_TOLERANCE


def _phase_one_slsqp(phase: _PhaseOne, z0: np.ndarray, max_iter: int) -> tuple[np.ndarray, bool]:
    """SciPy's SLSQP on the phase-1 problem from ``z0``: its end point and whether it converged."""
    from scipy.optimize import minimize  # imported where SLSQP runs

    def stop_when_feasible(z: np.ndarray) -> None:
        if phase.feasible(z):
            raise StopIteration

    run = minimize(lambda z: z[phase.n], z0, jac=phase.gradient, method="SLSQP",
                   bounds=[(-1.0, 1.0)] * phase.n + [(0.0, None)],
                   constraints=[{"type": "ineq", "fun": lambda z: -phase.violations(z),
                                 **({"jac": lambda z: -phase.jacobian(z)} if phase.exact else {})}],
                   options={"maxiter": max_iter, "ftol": 1e-12}, callback=stop_when_feasible)
    return np.asarray(run.x), bool(run.success)


def _phase_one_optim(phase: _PhaseOne, z0: np.ndarray, max_iter: int) -> tuple[np.ndarray, bool]:
    """The project's SQP (optim) on the phase-1 problem from ``z0``: its end point and whether it ended ``optimal``.

    ``t`` has no lower bound here: ``|c_eq(y)| ≤ t`` keeps it at or above 0, so the problem is SLSQP's, but a bound
    ``t ≥ 0`` would let optim's KKT test pass any point with ``t`` below its ``tol`` (the bound's multiplier −1
    makes the gradient vanish, and its complementarity term is ``t``): "optimal" would not mean a KKT point of the
    violation. Without it, "optimal" needs multipliers of the rows at ``t`` that sum to 1 and whose combination of
    the rows' gradients in ``y`` vanishes to ``PHASE_ONE_TOLERANCE``, no row above ``t`` by more than
    ``FEASIBILITY_MARGIN`` times ``FEASIBILITY_TOLERANCE``; a feasible iterate stops the solve before (the
    callback: status "failed", "stopped by callback"). The damped BFGS matrix starts as the identity, not
    rescaled (as for the gaits, ``DampedBFGS``): rescaled, gait 1 of table3 at 4 m/s from the kinematic start
    failed at its second QP, and gait 6 at 1.2 m/s took 266 iterations against 16.
    """
    from biped_gaits import optim

    bounds = np.append(np.ones(phase.n), np.inf)
    nlp = optim.Problem(objective=lambda z: float(z[phase.n]), gradient=phase.gradient, ineq=phase.violations,
                        ineq_jacobian=phase.jacobian if phase.exact else None, lb=-bounds, ub=bounds)
    result = optim.solve(nlp, z0, tol=PHASE_ONE_TOLERANCE, max_iter=max_iter,
                         feasibility_tol=FEASIBILITY_MARGIN * FEASIBILITY_TOLERANCE,
                         hessian_scaling=False, callback=partial(_phase_one_stop, phase))
    return result.x, result.status == "optimal"


def _phase_one_stop(phase: _PhaseOne, record: IterationRecord) -> bool:
    """The callback of optim in phase 1: stop at a feasible iterate, or after a zero step (the SQP would repeat it).

    A zero step: where the values overflow the QP (phema's gait 6 at 1.5 m/s from the bent-knees start, a violation
    of 3e51) the QP's step is exactly 0 at a point that is no KKT point, up to the iteration limit (13 s).
    """
    return phase.feasible(record.x) or (record.iteration > 0 and record.step_norm == 0.0)


_PHASE_ONE: dict[str, Callable[[_PhaseOne, np.ndarray, int], tuple[np.ndarray, bool]]] = {
    "optim": _phase_one_optim, "slsqp": _phase_one_slsqp}
"""The engines of phase 1 by the gait's solver name (``SOLVERS``)."""


def _largest_violation(problem: GaitProblem, y: np.ndarray) -> float:
    """Largest violation (scaled units) of the inequalities and of the speed equality at ``y``, 0 if none."""
    return max(float(np.max(problem.inequalities(y))), float(np.max(np.abs(problem.equalities(y)))), 0.0)


def _violations(problem: GaitProblem, y: np.ndarray, dense: bool = False) -> tuple[dict[str, float], float]:
    """Largest violation per constraint group (``speed`` for the equality) at ``y``, and the criterion there.

    On the problem's grid, or with ``dense`` on the dense check grid (``refinement.dense_check``).
    """
    step = dense_check(problem, y) if dense else problem.evaluate(y)
    out: dict[str, float] = {}
    for name, value in zip(step.inequality_names(), step.inequalities(), strict=True):
        out[name] = max(out.get(name, 0.0), float(value) if math.isfinite(value) else math.inf)
    out["speed"] = abs(step.step - problem.speed * step.duration) / problem.robot.leg_length
    return out, step.cost


@dataclass
class Attempt:
    """One solve from one start: where it started, how it ended, and what it took.

    ``y`` is the end point (scaled variables of the problem solved); ``iterations``, ``evaluations`` and
    ``time_s`` (wall, s) add up every stage of the start (phase 1, the solve, a retry, a homotopy's steps).
    """

    start: str
    solver: str
    status: str
    message: str
    y: np.ndarray
    grid_cost: float
    iterations: int = 0
    evaluations: int = 0
    time_s: float = 0.0
    kkt_error: float | None = None
    violation: float = 0.0

    def record(self) -> dict[str, Any]:
        """The attempt as the result file keeps it (``solver.attempts``)."""
        def finite(value: float) -> float | None:  # JSON has no inf
            return value if math.isfinite(value) else None

        return {"start": self.start, "solver": self.solver, "status": self.status, "cost": finite(self.grid_cost),
                "iterations": self.iterations, "evaluations": self.evaluations, "time_s": self.time_s,
                "max_violation": finite(self.violation)}


@dataclass(frozen=True)
class _Settings:
    """What every attempt of one ``optimize`` call shares."""

    solver: str
    exact: bool
    max_iter: int
    tol: float
    board: Board | None = None
    """Where each start posts its iterations (``optimize``'s ``progress``), or None."""
    label: str = ""
    """The start of ``starts`` being solved (its solves post under this name: the flat-foot start's homotopy too)."""

    def reporter(self, problem: GaitProblem, start: str) -> Callable[[IterationRecord], None] | None:
        """The per-iteration report of a solve of ``problem`` from ``start`` to the board, if there is one."""
        board, start = self.board, self.label or start
        if board is None:
            return None
        # The iterate was just evaluated: the cost comes from the problem's cache.
        return lambda record: board.post(start, record.iteration, problem.values(record.x).cost,
                                         record.max_violation)


def _attempt(problem: GaitProblem, y0: np.ndarray, start: str, settings: _Settings) -> Attempt:
    """Solve ``problem`` from ``y0``: phase 1, the solver, and the verdict on a solve that did not end optimal.

    A start that violates the constraints is first moved to the feasible set (phase 1, ``smallest_violation``):
    the SQP's elastic iterations from far outside it crawl (gait 6 of table3 from the kinematic guess: 300
    iterations). After a failed solve the violation is minimized from where the solver stopped; a feasible
    point found there is solved from once more. ``infeasible`` needs a converged violation minimization above
    ``INFEASIBILITY_THRESHOLD`` at a regular point (the toe rotation's time law exists there).
    """
    began = time.perf_counter()
    iterations = evaluations = 0
    run: dict[str, Any] = {}
    for retry in (False, True):
        first = None
        if _largest_violation(problem, y0) > FEASIBILITY_TOLERANCE:
            first = smallest_violation(problem, y0, PHASE_ONE_ITERATIONS, settings.exact, settings.solver)
            if first[1] <= FEASIBILITY_TOLERANCE:
                y0 = first[0]
        # Where the start's violation minimization converged outside the feasible set, the SQP gets a shorter
        # budget: that is a hint (not a proof: gait 1 at 1.1 m/s from the kinematic start stalls at 0.008, and
        # the SQP from there ends optimal in 24 iterations), and at speeds a gait cannot reach the SQP otherwise
        # runs its whole limit (300 iterations, 20 to 30 s) before the violation is minimized again.
        doubtful = (first is not None and first[2] and first[1] > INFEASIBILITY_THRESHOLD
                    and problem.values(first[0]).regular)
        budget = min(settings.max_iter, DOUBTFUL_START_ITERATIONS) if doubtful else settings.max_iter
        run = _solve(settings.solver, problem, settings.exact, y0, budget, settings.tol,
                     settings.reporter(problem, start))
        iterations, evaluations = iterations + run["iterations"], evaluations + run["evaluations"]
        y = np.asarray(run["x"], dtype=float)
        grid, grid_cost = _violations(problem, y)
        max_violation = max(grid.values())
        status, message = run["status"], run["message"]
        if status == "optimal" and not max_violation <= FEASIBILITY_TOLERANCE:
            status, message = "failed", (f"the solver stopped at a point violating constraints by {max_violation:.3g}: "
                                         + binding_statement(problem.robot, problem.options, problem.evaluate(y)))
        if status == "optimal" or max_violation <= FEASIBILITY_TOLERANCE:
            break
        # Is there a feasible point at all? Minimize the violation from where the solver stopped; the start's
        # own minimization ran before the solve (a start the solver left infeasible when it was feasible says
        # nothing about the feasible set). A solver that stopped where it started (a first QP it could not
        # solve) would repeat that minimization: its result is reused.
        from_end = first if first is not None and np.array_equal(y, y0) else smallest_violation(
            problem, y, PHASE_ONE_ITERATIONS, settings.exact, settings.solver)
        if from_end[1] <= FEASIBILITY_TOLERANCE and not retry:
            y0 = from_end[0]
            continue
        y_best, violation, converged = min([from_end, first or (y0, 0.0, True)], key=lambda attempt: attempt[1])
        regular = problem.values(y_best).regular
        if converged and regular and violation > INFEASIBILITY_THRESHOLD:
            status, y = "infeasible", y_best
            grid, grid_cost = _violations(problem, y)
            max_violation = max(grid.values())
            message = (f"gait {problem.gait} of {problem.robot.name} cannot walk at {problem.speed:g} m/s: "
                       f"minimizing the largest constraint violation from the start and from where the solver "
                       f"stopped ({message}) converged, at best to {violation:.3g} (a local minimum: another start "
                       f"may still find a gait)")
        else:
            status = "failed" if status == "infeasible" else status
            message += (f"; minimizing the violation from there and from the start reached {violation:.3g}"
                        f"{'' if converged else ' without converging'}"
                        f"{'' if regular else ' where the toe rotation has no time law (no evidence either way)'}")
        message = (f"{message}; largest violations: "
                   + binding_statement(problem.robot, problem.options, problem.evaluate(y)))
        break
    return Attempt(start, settings.solver, status, message, y, grid_cost, iterations, evaluations,
                   time.perf_counter() - began, run.get("kkt_error"), max_violation)


def _from_start(problem: GaitProblem, robot: Biped, name: str, settings: _Settings,
                given: np.ndarray | None = None, flat_parameters: np.ndarray | None = None) -> Attempt:
    """The attempt from the start ``name`` of ``starts.PORTFOLIO`` (or ``"given"``: the parameters ``given``).

    The ``flat_foot`` start embeds ``flat_parameters`` (parameters of the flat-foot gait at the same speed) when
    given, else that gait's optimum from its own start first.

    A point where the half step's linear systems are singular (a double support whose heel and toe coincide,
    from a step shorter than the foot) ends the attempt ``failed`` with that reason, not with a traceback.
    """
    began = time.perf_counter()
    settings = replace(settings, label=name)
    try:
        return _prepared(problem, robot, name, settings, given, flat_parameters)
    except np.linalg.LinAlgError as error:
        return Attempt(name, settings.solver, "failed", f"the solve from the {name} start reached a point where the "
                       f"half step cannot be evaluated: a singular linear system ({error}), a degenerate contact "
                       f"geometry",
                       np.clip(problem.initial_guess(), -1.0, 1.0), math.inf, time_s=time.perf_counter() - began,
                       violation=math.inf)


def _prepared(problem: GaitProblem, robot: Biped, name: str, settings: _Settings,
              given: np.ndarray | None, flat_parameters: np.ndarray | None = None) -> Attempt:
    """``_from_start`` without its guard."""
    if name == "given":
        assert given is not None
        return _attempt(problem, np.clip(problem.scaled(given), -1.0, 1.0), name, settings)
    if name in portfolio.SHAPES:
        return _attempt(problem, problem.initial_guess(portfolio.SHAPES[name]), name, settings)
    if name == "homotopy":
        stages = [GaitProblem(robot, problem.gait, problem.speed, options)
                  for options in portfolio.knee_homotopy(problem)]
        return _chain(stages, stages[0].initial_guess(), name, settings)
    if name in portfolio.NEIGHBOUR_SPEEDS:
        return _continued_in_speed(problem, robot, name, settings)
    assert name == "flat_foot"
    if flat_parameters is not None:
        return _attempt(problem, problem.scaled(portfolio.embed_flat_foot(problem, flat_parameters)), name, settings)
    flat_problem = GaitProblem(robot, portfolio.FLAT_FOOT_GAIT[problem.gait], problem.speed, problem.options)
    flat = _prepared(flat_problem, robot, "homotopy" if portfolio.applicable(flat_problem, "homotopy")
                     else "kinematic", settings, None)
    embedded = portfolio.embed_flat_foot(problem, flat_problem.parameters(flat.y))
    attempt = _attempt(problem, problem.scaled(embedded), name, settings)
    return _added(attempt, flat)


def _continued_in_speed(problem: GaitProblem, robot: Biped, name: str, settings: _Settings) -> Attempt:
    """A continuation in speed (``name``: ``slower``, ``faster``): from the optima at a neighbouring speed.

    The gait is solved first at ``starts.NEIGHBOUR_SPEEDS[name]`` times the speed (m/s), from the first
    ``DEFAULT_STARTS`` starts of ``starts.ordered`` there (each as ``_from_start``, unrefined, posting nothing to
    the progress board: its costs are another speed's), then at the speed from each optimum found there. Returns
    the cheapest of those solves, with every stage's iterations, evaluations and time; without an optimum at the
    neighbouring speed, ``failed``, saying so.
    """
    share = portfolio.NEIGHBOUR_SPEEDS[name]
    neighbour = GaitProblem(robot, problem.gait, share * problem.speed, problem.options)
    unposted = replace(settings, board=None)
    found = [_from_start(neighbour, robot, first, unposted)
             for first in portfolio.ordered(neighbour)[:DEFAULT_STARTS]]
    continued = [_attempt(problem, np.clip(problem.scaled(neighbour.parameters(a.y)), -1.0, 1.0), name, settings)
                 for a in found if a.status == "optimal"]
    last = _best(continued) if continued else Attempt(
        name, settings.solver, "failed", f"no start ended optimal at {neighbour.speed:g} m/s ({share:g} times the "
        f"speed) to continue from", np.clip(problem.initial_guess(), -1.0, 1.0), math.inf, violation=math.inf)
    for attempt in [*found, *(a for a in continued if a is not last)]:
        last = _added(last, attempt)
    return last


def _chain(stages: list[GaitProblem], y0: np.ndarray, name: str, settings: _Settings) -> Attempt:
    """Solve each problem of ``stages`` from the last one's end point (a homotopy); the last attempt, totalled."""
    done: list[Attempt] = []
    for stage in stages:
        start = y0 if not done else np.clip(stage.scaled(stages[len(done) - 1].parameters(done[-1].y)), -1.0, 1.0)
        done.append(_attempt(stage, start, name, settings))
    last = done[-1]
    for attempt in done[:-1]:
        last = _added(last, attempt)
    return last


def _added(attempt: Attempt, before: Attempt) -> Attempt:
    """``attempt`` with the iterations, evaluations and time of ``before`` (a stage that prepared its start)."""
    return replace(attempt, iterations=attempt.iterations + before.iterations,
                   evaluations=attempt.evaluations + before.evaluations, time_s=attempt.time_s + before.time_s)


def _best(attempts: list[Attempt]) -> Attempt:
    """The cheapest optimal attempt; without one, the least violating infeasible one, else the least violating."""
    optimal = [a for a in attempts if a.status == "optimal"]
    if optimal:
        return min(optimal, key=lambda a: a.grid_cost)
    infeasible = [a for a in attempts if a.status == "infeasible"]
    return min(infeasible or attempts, key=lambda a: a.violation)


SAME_OPTIMUM = 1e-4
"""Relative difference of two attempts' grid costs under which ``_refined_best`` takes them for one optimum reached
from two starts, and refines it once."""


def _refined_best(problem: GaitProblem, attempts: list[Attempt], solve: Solve,
                  refine_below: float | None) -> tuple[Attempt, dict[str, Any], dict[str, Any]]:
    """The optimal attempt whose refinement (``refinement.refine``) ends cheapest: its attempt, run and record.

    The optimal attempts are refined cheapest grid optimum first, each from the grids they were solved on, until
    the next one's grid cost is no lower than the cheapest refined optimum's cost (refining adds constraints, so
    it does not lower an optimum's cost): G1's gait 1 at 1.04 m/s, 528.1 N² m s refined from a 527.2 grid optimum
    and 532.3 from a 477.2 one. An optimum within ``SAME_OPTIMUM`` of one refined is not refined again. Where no
    refinement ends optimal, the cheapest attempt's; without an optimal attempt, ``_best``'s, as it is (rabbit's
    gait 4 at 1.0 m/s: the continuation's 1381 grid optimum ends its refinement at the iteration limit, and the
    next, 1650, refines to an optimum). An attempt whose grid cost is at least ``refine_below`` gets the dense check
    alone. ``problem``'s grids are left as the returned run's refinement made them.
    """
    optimal = sorted((a for a in attempts if a.status == "optimal"), key=lambda a: a.grid_cost)
    grids, tried = problem.grids, list[_Refinement]()
    for attempt in optimal or [_best(attempts)]:
        if any(done.cost <= attempt.grid_cost for done in tried):
            break
        if any(abs(attempt.grid_cost - done.attempt.grid_cost) <= SAME_OPTIMUM * abs(done.attempt.grid_cost)
               for done in tried):
            continue
        problem.use_grids(grids)
        unrefined = refine_below is not None and attempt.status == "optimal" and attempt.grid_cost >= refine_below
        run, record = refine(problem, {"x": attempt.y, "status": attempt.status, "message": attempt.message,
                                       "iterations": attempt.iterations, "evaluations": attempt.evaluations},
                             solve, FEASIBILITY_TOLERANCE, rounds=0 if unrefined else None)
        if unrefined and run["status"] != "optimal":
            run["message"] += (f" (not refined: its grid cost {attempt.grid_cost:.6g} N² m s is not below "
                               f"refine_below {refine_below:.6g})")
        cost = problem.values(np.asarray(run["x"], dtype=float)).cost if run["status"] == "optimal" else math.inf
        tried.append(_Refinement(attempt, run, record, problem.grids, cost))
    kept = min(tried, key=lambda done: done.cost) if any(math.isfinite(done.cost) for done in tried) else tried[0]
    problem.use_grids(kept.grids)
    return kept.attempt, kept.run, kept.record


@dataclass(frozen=True)
class _Refinement:
    """One attempt refined by ``_refined_best``: the run, its record, its grids, and its cost.

    The cost is N² m s on the grids the refinement ended on; inf where it did not end optimal.
    """

    attempt: Attempt
    run: dict[str, Any]
    record: dict[str, Any]
    grids: tuple[PhaseGrid, ...]
    cost: float


def optimize(
    robot: Biped | str | Path,
    gait: int,
    speed: float,
    *,
    options: GaitOptions | None = None,
    start: np.ndarray | None = None,
    starts: int | Sequence[str] | None = None,
    output_samples: int = 50,
    solver: str = "optim",
    max_iter: int = 300,
    tol: float = 1e-6,
    derivatives: str = "exact",
    workers: int | None = None,
    refine_below: float | None = None,
    flat_foot_parameters: np.ndarray | None = None,
    progress: Callable[[Leading], None] | None = None,
    continuations: bool = False,
) -> GaitResult:
    """Optimize the cyclic gait ``gait`` (1..6) of ``robot`` at ``speed`` (m/s).

    Args:
        robot: a ``Biped``, a shipped robot name or a URDF path.
        gait: gait number of Table 1.
        speed: walking speed d/T, m/s.
        options: constraint settings (paper section 4.1 by default).
        start: parameter vector to start from (for instance a solved neighbour's ``parameters``), tried first.
        starts: which starts to try, the cheapest optimum kept: a number N, the first N of
            ``biped_gaits.solve.starts.ordered(problem)`` (after ``start`` when one is given), or names from
            ``biped_gaits.solve.starts.PORTFOLIO``. Default: ``start`` alone when one is given, else
            ``biped_gaits.solve.starts.default(problem, continuations)``, the first ``DEFAULT_STARTS`` of
            ``ordered``.
        output_samples: evenly spaced samples per phase written to the result (the constraint grid is
            ``options.samples``).
        solver: ``"optim"`` (this project's SQP) or ``"slsqp"`` (SciPy's, for comparison).
        max_iter: iteration limit of the solver, per solve.
        tol: the solver's optimality tolerance.
        derivatives: ``"exact"`` (from Pinocchio's analytic derivatives, ``GaitProblem.differentiate``) or
            ``"finite_differences"`` (the solver's).
        workers: processes the starts run on side by side (forked: ``biped_gaits.solve.forks``); None: one per start
            up to the cores on Linux, 1 (in turn, in this process) inside a sweep's worker, off the main thread,
            and on other systems. The result does not depend on it.
        refine_below: N² m s; a best start whose grid optimum costs at least this is not refined, only checked on
            the dense grid (``optimal`` if it holds there too, else ``failed``, saying so). Refining adds
            constraints, so it would cost at least as much: a sweep passes the cost a result must beat to be
            kept (``sweep``).
        flat_foot_parameters: parameters of the flat-foot gait (1, 2 or 3 for 4, 5 or 6) at ``speed`` for the
            ``flat_foot`` start to embed, instead of solving that gait there first: a sweep passes its own result
            (its optimum, or where its solves ended when none is optimal, as the start's own solve would).
        continuations: add the continuations in speed to the default starts (``starts`` None, no ``start``): the gait
            solved first at ``NEIGHBOUR_SPEEDS`` (0.8 and 1.2) times the speed from the default starts, then at the
            speed from each optimum found there. On robots unlike the paper's they reach optima the default misses
            (iCub: four of 12 cases, 2 to 13 % cheaper), in 2 to 7 times the time (docs/your_own_biped.md).
        progress: called in this process at each of its own SQP iterations with the leading start (``Leading``:
            the start, its iteration, cost and violation, read from every start's process), then with the
            refinement's (the command line's progress line).

    Returns:
        The result, ``status == "optimal"`` only when the solver converged and every constraint holds to
        ``FEASIBILITY_TOLERANCE`` on the optimization grid and on the dense check grid (the best start's solve
        refined, ``refinement``). ``solver.attempts`` records every start; ``solver.time_s`` is the wall time of
        the whole call.

    BLAS runs on one thread meanwhile: its threads only slow down the small matrices of a gait (measured: one
    evaluation with derivatives 16 ms on one thread, 34 ms on two), and sweeps run one solve per core.
    """
    began = time.perf_counter()
    base = robot if isinstance(robot, Biped) else load_robot(robot)
    gait = check_gait(gait)
    if not isinstance(speed, int | float) or not math.isfinite(speed) or speed <= 0:
        raise InvalidInput(f"speed {speed!r} m/s: give a finite positive walking speed, e.g. 0.5")
    check_output_samples(output_samples)
    if solver not in SOLVERS:
        raise InvalidInput(f"unknown solver '{solver}': give one of {', '.join(SOLVERS)}")
    if derivatives not in DERIVATIVES:
        raise InvalidInput(f"unknown derivatives '{derivatives}': give one of {', '.join(DERIVATIVES)}")
    checked_workers(workers)
    if refine_below is not None and (isinstance(refine_below, bool) or not isinstance(refine_below, int | float)
                                     or math.isnan(refine_below)):
        raise InvalidInput(f"refine_below {refine_below!r}: give a cost in N² m s, or None to refine every result")
    check_reachable_speed(base, gait, float(speed), options or GaitOptions())
    problem = GaitProblem(base, gait, float(speed), options)
    exact = derivatives == "exact"
    problem.differentiate_every_evaluation = exact and solver == "optim"
    flat = None
    if flat_foot_parameters is not None:
        if not GAITS[gait].toe_rotation:
            raise InvalidInput(f"flat_foot_parameters: gait {gait} has no toe rotation, hence no flat-foot start")
        flat = np.asarray(flat_foot_parameters, dtype=float)
        size = layout(base, portfolio.FLAT_FOOT_GAIT[gait], problem.options).size
        if flat.shape != (size,) or not np.all(np.isfinite(flat)):
            raise InvalidInput(f"flat_foot_parameters must be {size} finite parameters of gait "
                               f"{portfolio.FLAT_FOOT_GAIT[gait]}")
    names: list[str] = []
    if start is not None:
        start = np.asarray(start, dtype=float)
        if start.shape != (problem.layout.size,) or not np.all(np.isfinite(start)):
            raise InvalidInput(f"start must be {problem.layout.size} finite parameters for gait {gait}")
        names.append("given")
    if isinstance(starts, str) or (starts is not None and not isinstance(starts, int)):
        chosen = [starts] if isinstance(starts, str) else list(starts)
        unknown = [name for name in chosen if name not in portfolio.PORTFOLIO]
        if unknown or not chosen:
            raise InvalidInput(f"starts {starts!r}: give a number, or names from {', '.join(portfolio.PORTFOLIO)}")
        names += [name for name in chosen if portfolio.applicable(problem, name)]
    elif starts is None:
        names = names or portfolio.default(problem, continuations)
    else:
        if isinstance(starts, bool) or starts < 1:
            raise InvalidInput(f"starts {starts!r}: give a positive number of starts")
        available = names + portfolio.ordered(problem)
        if starts > len(available):
            warnings.warn(f"starts {starts}: gait {gait} has {len(available)} starts; all {len(available)} are tried",
                          BipedGaitsWarning, stacklevel=2)
        names = available[:starts]
    if not names:
        raise InvalidInput(f"starts {starts!r}: none of them applies to gait {gait} of {base.name}")
    board = Board([*names, REFINEMENT], progress) if progress else None
    settings = _Settings(solver, exact, max_iter, tol, board)
    if solver == "slsqp":
        # Before the limit below, which applies to the BLAS libraries loaded by then: SLSQP's (SciPy's) would
        # otherwise run on every core's threads in a process that had not imported SciPy yet, and its rounding, so
        # its path and its optimum to 1e-6, would depend on what the process did before.
        import scipy.optimize  # noqa: F401
    with threadpool_limits(limits=1, user_api="blas"):  # inside the timed call: its first use takes 0.1 s
        attempts = run_all([partial(_from_start, problem, base, name, settings, start, flat) for name in names],
                           default_workers(len(names)) if workers is None else workers)
        best, run, refinement = _refined_best(problem, attempts, lambda refined, y0: _solve(
            solver, refined, exact, y0, max_iter, tol, settings.reporter(refined, REFINEMENT)), refine_below)
        y = np.asarray(run["x"], dtype=float)
        grid, grid_cost = _violations(problem, y)
        dense, cost = _violations(problem, y, dense=True)
        output = sampled_half_step(problem.robot, gait, problem.parameters(y), problem.options, output_samples)
        refinement["instants"] = [phase_grid.instants.tolist() for phase_grid in problem.grids]
        binding = explain_problem(problem, y).record() if run["status"] == "optimal" else {}
    optimal_costs = [a.grid_cost for a in attempts if a.status == "optimal"]
    solver_record = {
        "name": solver, "time_s": time.perf_counter() - began, "grid_cost": grid_cost,
        "derivatives": "exact" if exact else "finite_differences", "start": best.start,
        "iterations": run["iterations"], "evaluations": run["evaluations"],
        "kkt_error": run.get("kkt_error", best.kkt_error), "refinement": refinement, "refine_below": refine_below,
        "attempts": [a.record() for a in attempts],
        "starts": {"tried": len(attempts), "optimal": len(optimal_costs),
                   "within_1_percent": sum(c <= 1.01 * best.grid_cost for c in optimal_costs)},
    }
    return GaitResult(
        robot=robot_record(problem.robot), gait=gait, speed=float(speed), status=run["status"], message=run["message"],
        cost=cost, step_length=output.step, duration=output.duration, max_violation=max(grid.values()),
        solver=solver_record, parameters=problem.parameters(y).tolist(), parameter_names=problem.layout.names(),
        phases=phase_records(output), transitions=transition_records(output),
        options=asdict(problem.options),
        violations={"grid": max(grid.values()), "between_grid_points": max(dense.values()),
                    **{f"grid.{k}": v for k, v in grid.items()}},
        limits=binding,
    )
