"""Adaptive constraint refinement: feasible on a dense check grid, not only at the optimizer's grid points.

The paper imposes the inequalities of section 3.4.1 at 20 instants per phase; between them the motion breaks
its limits (joint speeds by up to 1.4 %, the swing foot 1.3 mm under its sinusoid). After a solve, every
inequality is evaluated on a dense check grid (``dense_samples``: at least ``DENSE_SAMPLES``, and 10 times
the grid's points, evenly spaced in each phase's own parameter, ``t/T`` or the toe rotation's ``s``); at the
instants where a constraint is violated by more than the feasibility tolerance (its local maxima along the
phase), all the phase's constraints become extra rows of the problem, and the gait is solved again from where
it was. Up to ``GaitOptions.refinement_rounds`` times, until nothing on the dense grid is violated.

One constraint stays on the grid: the clearance sinusoid in time (``grid_only``; the default profile is along
the ground). A swing foot that lifts off at rest (every impactless gait) has no vertical speed while that
sinusoid rises at ``π h / T``: no motion is above it just after lift-off, and an impact gait must throw its
foot up at that speed. Refined, it drove the lift-off ever closer to the sinusoid: table3's gait 1 at 0.5 m/s
from 1884 to 4705 N² m s, gait 3 at 0.7 m/s from 2066 to 6206, both then ``failed``. The dense check still
reports it (``violations.between_grid_points``). The clearance as a sinusoid of each swing point's progress
along the ground has no such corner and is refined like the rest (``benchmarks/refinement.py``: 18 cases on
the three robots end optimal, no dip left).

What stays: the criterion keeps its quadrature on the grid's nodes, and the toe rotation keeps the time law
integrated on them (``PhaseGrid``): an extra row is a sample of the same motion, with exact derivatives (the
phase's own functions at one more instant), and the dense check samples the motion the optimizer saw, the
one the result file holds and ``biped-gaits check --samples`` re-checks.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from ..motion.gaits import HalfStep, half_step
from ..motion.limits import binding_statement
from ..motion.quadrature import PhaseGrid
from ..options import GaitOptions
from .problem import GaitProblem

DENSE_SAMPLES = 200
"""Fewest evenly spaced instants per phase of the dense check."""
DENSE_FACTOR = 10
"""Fewest instants of the dense check per optimization grid point."""
NEIGHBOURS = 1
"""Instants of the dense check either side of a violation's peak that are added with it."""

Solve = Callable[[GaitProblem, np.ndarray], dict[str, Any]]
"""Solve a problem from a scaled start: the run's ``x``, ``status``, ``message`` and ``iterations``, ... ."""


def grid_only(options: GaitOptions) -> frozenset[str]:
    """The constraints held on the optimizer's grid only: the clearance sinusoid in time (module docstring)."""
    return frozenset({"clearance"}) if options.clearance_profile == "time" else frozenset()


def dense_samples(problem: GaitProblem) -> int:
    """Instants per phase of the dense check: ``max(DENSE_SAMPLES, DENSE_FACTOR · options.samples)``."""
    return max(DENSE_SAMPLES, DENSE_FACTOR * problem.options.samples)


def dense_grid(problem: GaitProblem) -> PhaseGrid:
    """The dense check's grid of one phase.

    Its evenly spaced instants, the optimizer's nodes (for the toe rotation's time law), and the criterion by
    Simpson's rule on the instants.
    """
    return PhaseGrid.build(problem.options.samples, quadrature=dense_samples(problem))


def dense_check(problem: GaitProblem, y: np.ndarray) -> HalfStep:
    """The half step at the scaled point ``y`` on the dense check grid (``dense_grid`` in every phase)."""
    return half_step(problem.robot, problem.gait, problem.parameters(y), problem.options,
                     grids=[dense_grid(problem)] * len(problem.grids))


def violated_instants(step: HalfStep, grid: PhaseGrid, tolerance: float, skip: frozenset[str]) -> list[np.ndarray]:
    """Per phase, the instants of ``grid`` where a constraint not in ``skip`` has a local maximum above ``tolerance``.

    ``step`` is evaluated on ``grid``; the instants are in the phase's parameter, ``tolerance`` in the scaled
    units of ``constraints``; each peak comes with the ``NEIGHBOURS`` instants either side.

    The neighbours bound the constraint between them once it holds at all three: a peak alone moves to its
    neighbour at the next solve (table3's gait 4 at 1.2 m/s: 4 rounds and 5.7e-5 left with peaks alone).
    """
    found = []
    for phase in step.phases:
        samples: list[np.ndarray] = [np.empty(0, dtype=int)]
        for name, values in phase.constraints.items():
            if name in skip:
                continue
            rows = values.reshape(len(values), -1)
            lowest = np.full((1, rows.shape[1]), -np.inf)
            before, after = np.vstack([lowest, rows[:-1]]), np.vstack([rows[1:], lowest])
            peaks = np.flatnonzero(np.any((rows > tolerance) & (rows >= before) & (rows >= after), axis=1))
            around = np.concatenate([peaks + k for k in range(-NEIGHBOURS, NEIGHBOURS + 1)])
            around = np.unique(np.clip(around, 0, len(rows) - 1))
            samples.append(phase.constraint_samples(name)[around])
        found.append(grid.points[np.unique(np.concatenate(samples))])
    return found


def refine(problem: GaitProblem, run: dict[str, Any], solve: Solve, tolerance: float,
           rounds: int | None = None) -> tuple[dict[str, Any], dict[str, Any]]:
    """Add rows where the dense check finds violations and solve again, until it finds none.

    Args:
        problem: the gait problem ``run`` solved; its grids gain the instants added (``GaitProblem.use_grids``).
        run: the solver's run (``x``, ``status``, ``message``, ``iterations``, ``evaluations``); an ``optimal``
            one is refined.
        solve: re-runs the solver on the refined problem from a scaled start (warm, from the current point).
        tolerance: the feasibility tolerance (scaled units, ``constraints``).
        rounds: at most this many rounds (default ``problem.options.refinement_rounds``; 0: the dense check only).

    Returns:
        The last run, its ``iterations`` and ``evaluations`` those of every solve; ``failed`` when the dense
        check still finds a violation after ``problem.options.refinement_rounds`` rounds, or when a re-solve
        does not end optimal (then the point and the grids before that round). And the record: ``rounds``,
        ``rows_added`` (inequality rows), ``instants_added`` (per phase), ``iterations`` (of the re-solves),
        ``violations`` (the dense check's largest violation of the phases' constraints but ``grid_only``, before
        each round and at the end, scaled units), ``grid_only`` and ``dense_samples`` (per phase).
    """
    skip = grid_only(problem.options)
    record: dict[str, Any] = {"rounds": 0, "rows_added": 0, "instants_added": [0] * len(problem.grids),
                              "iterations": 0, "violations": [], "grid_only": sorted(skip),
                              "dense_samples": dense_samples(problem)}
    if run["status"] != "optimal":
        return run, record
    grid, rows = dense_grid(problem), len(problem.inequalities(run["x"]))
    totals = {key: run[key] for key in ("iterations", "evaluations")}
    rounds = problem.options.refinement_rounds if rounds is None else rounds
    while True:
        y = np.asarray(run["x"], dtype=float)
        dense = dense_check(problem, y)
        record["violations"].append(max([0.0] + [float(np.max(values)) for phase in dense.phases
                                                 for name, values in phase.constraints.items() if name not in skip]))
        found = violated_instants(dense, grid, tolerance, skip)
        if not any(len(instants) for instants in found):
            return {**run, **totals}, record
        if record["rounds"] >= rounds:
            return {**run, **totals, "status": "failed", "message": (
                f"{run['message']}; a constraint is violated by {record['violations'][-1]:.3g} between the grid "
                f"points after {record['rounds']} refinement rounds: "
                f"{binding_statement(problem.robot, problem.options, dense)}")}, record
        previous = problem.grids
        problem.use_grids(tuple(PhaseGrid.build(problem.options.samples, np.union1d(old.instants, new))
                                for old, new in zip(previous, found, strict=True)))
        record["rounds"] += 1
        attempt = solve(problem, y)
        record["iterations"] += attempt["iterations"]
        totals = {key: totals[key] + attempt[key] for key in totals}
        if attempt["status"] != "optimal":
            worst = binding_statement(problem.robot, problem.options, problem.evaluate(attempt["x"]))
            problem.use_grids(previous)
            return {**run, **totals, "status": "failed", "message": (
                f"{run['message']}; refinement round {record['rounds']} ended {attempt['status']} "
                f"({attempt['message']}; largest violations: {worst})")}, record
        record["rows_added"] = len(problem.inequalities(attempt["x"])) - rows
        record["instants_added"] = [len(g.instants) for g in problem.grids]
        run = attempt
