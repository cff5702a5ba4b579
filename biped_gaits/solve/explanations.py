"""What limits an optimal gait, and what each limit costs: the binding set and the envelope theorem.

At an optimum ``y*`` of ``min f(y) s.t. h(y) = 0, c(y) <= 0, −1 <= y <= 1`` (``problem.GaitProblem``: the
criterion divided by ``cost_scale``, the speed equality, the scaled inequalities, the scaled parameters) with
multipliers ``μ, λ >= 0, ν`` (least-squares, ``optim.kkt.least_squares_multipliers``), the optimal cost's
derivative with respect to a limit ``p`` is the Lagrangian's partial derivative at fixed parameters (the
envelope theorem):

    dC*/dp = ∂C/∂p + cost_scale · (μ ∂h/∂p + λᵀ ∂c/∂p − Σ_j ν_j / w_j ∂b_j/∂p)

where ``b_j`` is the active bound of parameter ``j`` (``x = centre + w y``). The partial derivatives are
central differences of the half step evaluated at the same parameters on the same grids with the limit changed
(``limits.with_limit``): whatever the limit enters (a row's scale, a bound, the sole's geometry) is accounted
for. ``relative`` is ``dC*/dp · p / C*``: percent of cost per percent of the limit.

A result file records the optimizer's grid (``solver.refinement.instants``) in this release; for older files
the instants of the dense check where a constraint is within ``ACTIVE`` of its limit are added to the grid
instead (the refinement adds rows at such instants).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InvalidInput, ResultFileError
from ..motion.gaits import half_step, layout
from ..motion.limits import Limit, Row, bound_limit, bound_limits, inequality_rows, limits, with_limit
from ..motion.quadrature import PhaseGrid
from .problem import FEASIBILITY_TOLERANCE, GaitProblem
from .refinement import dense_check, dense_grid
from .result import GaitResult, as_result

ACTIVE = 1e-6
"""A row or a bound is active where it is within this of its limit (scaled units, ``constraints``)."""
BINDING = 1e-9
"""A multiplier binds above this fraction of the largest multiplier."""
STEP = 1e-5
"""Relative step of the central differences of the Lagrangian in a limit."""


@dataclass
class Binding:
    """One binding limit: where it binds and what it costs.

    Attributes:
        limit: the limit (``limits.Limit``).
        where: where it binds: one text per phase or boundary, e.g. ``phase 0 (flat_foot): left_knee torque at
            t = 0.213, 0.219 s``.
        margin: the smallest margin of its active rows and bounds, scaled units (0: on the limit).
        multiplier: the sum of its multipliers (problem units, ``GaitProblem``).
        sensitivity: dC*/dp, N² m s per unit of the limit; None where the limit has no value to change.
        relative: ``sensitivity · value / cost``, % of cost per % of the limit; None with it.
    """

    limit: Limit
    where: list[str]
    margin: float
    multiplier: float
    sensitivity: float | None
    relative: float | None

    def record(self) -> dict[str, Any]:
        """The JSON entry (``explain --json``, the result file's ``limits.binding``)."""
        limit = self.limit
        return {"limit": limit.name, "key": limit.key, "kind": limit.kind,
                "joint": ", ".join(limit.joints) if limit.joints else None, "joints": list(limit.joints),
                "value": limit.value, "unit": limit.unit, "where": self.where, "margin": self.margin,
                "multiplier": self.multiplier, "sensitivity": self.sensitivity, "relative": self.relative}


@dataclass
class Explanation:
    """The binding limits of an optimum, sorted by ``|relative|`` (those without a value last)."""

    bindings: list[Binding]
    cost: float
    """The criterion on the optimizer's grid, N² m s (what the sensitivities are derivatives of)."""
    stationarity: float
    """``||∇f + Jᵀ multipliers||∞ / max(1, ||∇f||∞)`` at the multipliers used (problem units): how well they
    certify the optimum."""

    def record(self) -> dict[str, Any]:
        """The result file's ``limits`` field."""
        return {"cost": self.cost, "stationarity": self.stationarity,
                "binding": [binding.record() for binding in self.bindings]}


def multipliers(problem: GaitProblem, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """Least-squares multipliers at ``y`` (problem units) of the equality, the inequalities and the bounds.

    Returns ``(μ, λ, ν, stationarity)``: ν > 0 at an upper bound, < 0 at a lower one; the stationarity
    residual relative to the gradient (``Explanation.stationarity``).
    """
    from ..optim.kkt import least_squares_multipliers

    gradient = problem.objective_gradient(y)
    arrays = (gradient, problem.equality_jacobian(y), problem.inequality_jacobian(y), problem.inequalities(y))
    ones = np.ones(len(y))
    mu, lam, nu = least_squares_multipliers(*arrays, y, -ones, ones)
    residual = gradient + arrays[1].T @ mu + arrays[2].T @ lam + nu
    return mu, lam, nu, float(np.max(np.abs(residual)) / max(1.0, float(np.max(np.abs(gradient)))))


def _lagrangian(problem: GaitProblem, x: np.ndarray, key: str, value: float, mu: np.ndarray, lam: np.ndarray,
                bound_weights: np.ndarray, bound_side: np.ndarray) -> float:
    """The Lagrangian at parameters ``x`` with the limit ``key`` at ``value``, N² m s (multipliers fixed)."""
    robot, options = with_limit(problem.robot, problem.options, key, value)
    step = half_step(robot, problem.gait, x, options, grids=problem.grids)
    plan = layout(robot.with_joint_ranges(options.joint_ranges), problem.gait, options)
    bounds = np.where(bound_side > 0, plan.upper, plan.lower)
    equality = (step.step - problem.speed * step.duration) / problem.robot.leg_length
    total = step.cost / problem.cost_scale + float(mu @ np.array([equality])) + float(lam @ step.inequalities())
    return problem.cost_scale * (total - float(bound_weights @ bounds))


def explain_problem(problem: GaitProblem, y: np.ndarray) -> Explanation:
    """The binding limits at the optimum ``y`` (scaled) of ``problem`` and their sensitivities."""
    step = problem.differentiate(y)
    mu, lam, nu, stationarity = multipliers(problem, y)
    values = step.inequalities()
    largest = max(float(np.max(lam, initial=0.0)), float(np.max(np.abs(nu), initial=0.0)), 1e-300)
    rows = inequality_rows(problem.robot, problem.options, step,
                           only=np.flatnonzero((lam > BINDING * largest) & (values >= -ACTIVE)))
    table = limits(problem.robot, problem.options)
    bounds = bound_limits(problem.robot, problem.gait, problem.options)
    groups: dict[str, dict[str, Any]] = {}

    def group(key: str) -> dict[str, Any]:
        return groups.setdefault(key, {"rows": [], "bounds": [], "multiplier": 0.0, "margin": math.inf})

    for row in rows:
        if lam[row.index] > BINDING * largest and values[row.index] >= -ACTIVE:
            entry = group(row.limit)
            entry["rows"].append(row)
            entry["multiplier"] += float(lam[row.index])
            entry["margin"] = min(entry["margin"], float(-values[row.index]))
    weights = np.zeros(len(y))
    side = np.zeros(len(y))
    for j, value in enumerate(nu):
        if abs(value) > BINDING * largest:
            bound = bounds[2 * j + (1 if value > 0 else 0)]
            entry = group(bound.limit)
            entry["bounds"].append(bound)
            entry["multiplier"] += abs(float(value))
            entry["margin"] = min(entry["margin"], float(1.0 - abs(y[j])))
            weights[j], side[j] = value / problem.half_width[j], np.sign(value)
    x = problem.parameters(y)
    bindings = []
    for key, entry in groups.items():
        limit = table.get(key) or bound_limit(key, key.partition(":")[2])
        sensitivity = relative = None
        if limit.adjustable:
            assert limit.value is not None
            delta = STEP * max(abs(limit.value), 1e-3)
            ups, downs = (_lagrangian(problem, x, key, limit.value + sign * delta, mu, lam, weights, side)
                          for sign in (1.0, -1.0))
            sensitivity = (ups - downs) / (2.0 * delta)
            relative = sensitivity * limit.value / step.cost
        bindings.append(Binding(limit, _where(entry["rows"], entry["bounds"]), max(entry["margin"], 0.0),
                                entry["multiplier"], sensitivity, relative))
    bindings.sort(key=lambda b: (b.relative is None, -abs(b.relative or 0.0), -b.multiplier))
    return Explanation(bindings, float(step.cost), stationarity)


def _where(rows: list[Row], bounds: list[Any]) -> list[str]:
    """Where a limit binds: per phase (or boundary), what and at which instants; per bound, the parameter."""
    places: dict[str, dict[str, list[float]]] = {}
    for row in rows:
        place = "boundary" if row.phase is None else f"phase {row.phase} ({row.phase_kind})"
        places.setdefault(place, {}).setdefault(row.what, []).append(row.t)
    out = []
    for place, whats in places.items():
        parts = [f"{what} at t = {', '.join(dict.fromkeys(f'{t:.3f}' for t in sorted(times)))} s"
                 for what, times in whats.items()]
        out.append(f"{place}: " + "; ".join(parts))
    out += [f"parameter {bound.label} at its {bound.side} bound" for bound in bounds]
    return out


def problem_of(result: GaitResult) -> tuple[GaitProblem, np.ndarray]:
    """The gait problem of ``result`` on its optimizer's grid, and its optimum (scaled)."""
    robot = result.load_biped()
    problem = GaitProblem(robot, result.gait, result.speed, result.gait_options())
    names = problem.layout.names()
    if (result.parameter_names or names) != names or len(result.parameters) != len(names):
        raise ResultFileError(f"the parameters of this gait {result.gait} result were written with another layout "
                              "than this release's: optimize it again to explain it")
    y = problem.scaled(np.asarray(result.parameters, dtype=float))
    recorded = result.solver.get("refinement", {}).get("instants")
    samples = problem.options.samples
    if recorded is not None:
        problem.use_grids(tuple(PhaseGrid.build(samples, np.asarray(i, dtype=float)) for i in recorded))
    else:
        problem.use_grids(tuple(PhaseGrid.build(samples, instants) for instants in _active_instants(problem, y)))
    return problem, y


def _active_instants(problem: GaitProblem, y: np.ndarray) -> list[np.ndarray]:
    """Per phase, the dense check's instants where a constraint is within ``ACTIVE`` of its limit."""
    dense = dense_check(problem, y)
    grid = dense_grid(problem)
    out = []
    for phase in dense.phases:
        found: list[np.ndarray] = [np.empty(0, dtype=int)]
        for name, values in phase.constraints.items():
            rows = np.asarray(values).reshape(len(values), -1)
            found.append(phase.constraint_samples(name)[np.flatnonzero(np.any(rows >= -ACTIVE, axis=1))])
        instants = grid.points[np.unique(np.concatenate(found))]
        out.append(instants[(instants > 0.0) & (instants < 1.0)])
    return out


def explain(result: GaitResult | str | Path) -> Explanation:
    """The binding limits of an optimal result and what each costs (module docstring).

    ``result``: a ``GaitResult`` or the path of a result file.

    Raises:
        TypeError: ``result`` is neither a ``GaitResult`` nor a path.
        InvalidInput: the result is not optimal (there are no multipliers to read where there is no optimum).
        ResultFileError: its URDF is missing or changed, or its parameters are of another layout.
    """
    result = as_result(result, "explain")
    if not result.optimal:
        raise InvalidInput(f"this result is {result.status}, not optimal: only an optimum has binding limits with "
                           f"costs (its message: {result.message})")
    return explain_problem(*problem_of(result))


def resolve_with_limit(problem: GaitProblem, y: np.ndarray, key: str, value: float, tol: float = 1e-6,
                       max_iter: int = 300) -> tuple[str, float]:
    """Solve ``problem`` again with the limit ``key`` at ``value``, from its optimum ``y``, on the same grids.

    ``tol`` and ``max_iter`` are ``optimize``'s defaults.

    Returns the solver's status and the criterion at its end on those grids, N² m s: what the sensitivities
    predict to first order (``explain_problem``).
    """
    from ..optim import solve

    robot, options = with_limit(problem.robot, problem.options, key, value)
    changed = GaitProblem(robot, problem.gait, problem.speed, options)
    changed.use_grids(problem.grids)
    changed.differentiate_every_evaluation = True
    start = np.clip(changed.scaled(problem.parameters(y)), -1.0, 1.0)
    run = solve(changed.nlp(), start, tol=tol, max_iter=max_iter, feasibility_tol=FEASIBILITY_TOLERANCE * 1e-2)
    return run.status, float(changed.values(run.x).cost)


def format_explanation(explanation: Explanation) -> str:
    """The binding limits in words, one per line with where they bind below, most expensive first."""
    lines = [f"cost {explanation.cost:.6g} N² m s on the optimizer's grid; the multipliers certify the optimum to "
             f"{explanation.stationarity:.1e} (stationarity relative to the gradient)"]
    if not explanation.bindings:
        lines.append("no limit binds: an unconstrained optimum")
    for binding in explanation.bindings:
        limit = binding.limit
        joints = f" ({', '.join(limit.joints)})" if limit.joints else ""
        unit = f" {limit.unit}" if limit.unit else ""  # none for the friction coefficient: "μ 0.6667:", no space
        value = "" if limit.value is None else f" {limit.value:.4g}{unit}"
        if binding.sensitivity is None or binding.relative is None:
            lines.append(f"{limit.name}{value}{joints}: binds (multiplier {binding.multiplier:.3g}); no value to "
                         "change")
        else:
            per = f"per {limit.unit}" if limit.unit else "per unit"
            lines.append(f"{limit.name}{value}{joints}: {binding.sensitivity:+.4g} N² m s {per} "
                         f"({binding.relative:+.3g} % per +1 %)")
        lines += [f"    {where}" for where in binding.where]
    return "\n".join(lines)
