"""Adaptive constraint refinement: feasible on a dense check grid, not only at the optimizer's grid points.

The paper imposes the inequalities of section 3.4.1 at 20 instants per phase; between them the motion breaks
its limits (joint speeds by up to 1.4 %, the swing foot 1.3 mm under its sinusoid). After a solve, every
inequality is evaluated on a dense check grid (``dense_samples``: at least ``DENSE_SAMPLES``, and 10 times
the grid's points, evenly spaced in each phase's own parameter, ``t/T`` or the toe rotation's ``s``); at the
instants where a constraint is violated by more than the feasibility tolerance (its local maxima along the
phase), all the phase's constraints become extra rows of the problem, and the gait is solved again from where
it was. Up to ``GaitOptions.refinement_rounds`` times, until nothing on the dense grid is violated.

What stays: the criterion keeps its quadrature on the grid's nodes, and the toe rotation keeps the time law
integrated on them (``PhaseGrid``): an extra row is a sample of the same motion, with exact derivatives (the
phase's own functions at one more instant), and the dense check samples the motion the optimizer saw, the
one the result file holds and ``biped-gaits check --samples`` re-checks.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from .gaits import HalfStep, half_step
from .problem import GaitProblem
from .quadrature import PhaseGrid

DENSE_SAMPLES = 200
"""Fewest evenly spaced instants per phase of the dense check."""
DENSE_FACTOR = 10
"""Fewest instants of the dense check per optimization grid point."""

Solve = Callable[[GaitProblem, np.ndarray], dict[str, Any]]
"""Solve a problem from a scaled start: the run's ``x``, ``status``, ``message`` and ``iterations``, ... ."""


def dense_samples(problem: GaitProblem) -> int:
    """Instants per phase of the dense check: ``max(DENSE_SAMPLES, DENSE_FACTOR · options.samples)``."""
    return max(DENSE_SAMPLES, DENSE_FACTOR * problem.options.samples)


def dense_grid(problem: GaitProblem) -> PhaseGrid:
    """The dense check's grid of one phase: the evenly spaced instants, the optimizer's nodes (for the toe
    rotation's time law), the criterion by Simpson's rule on the instants."""
    return PhaseGrid.build(problem.options.samples, quadrature=dense_samples(problem))


def dense_check(problem: GaitProblem, y: np.ndarray) -> HalfStep:
    """The half step at the scaled point ``y`` on the dense check grid (``dense_grid`` in every phase)."""
    return half_step(problem.robot, problem.gait, problem.parameters(y), problem.options,
                     grids=[dense_grid(problem)] * len(problem.grids))


def violated_instants(step: HalfStep, grid: PhaseGrid, tolerance: float) -> list[np.ndarray]:
    """Per phase, the instants of ``grid`` (the phase's parameter) where a constraint has a local maximum along
    the phase above ``tolerance`` (scaled units, ``constraints``), with the instants either side of each
    (``step`` is evaluated on ``grid``).

    The neighbours bound the constraint between them once it holds at all three: a peak alone moves to its
    neighbour at the next solve (table3's gait 4 at 1.2 m/s: 4 rounds and 5.7e-5 left with peaks alone).
    """
    found = []
    for phase in step.phases:
        samples: list[np.ndarray] = []
        for name, values in phase.constraints.items():
            rows = values.reshape(len(values), -1)
            lowest = np.full((1, rows.shape[1]), -np.inf)
            before, after = np.vstack([lowest, rows[:-1]]), np.vstack([rows[1:], lowest])
            peaks = np.flatnonzero(np.any((rows > tolerance) & (rows >= before) & (rows >= after), axis=1))
            around = np.unique(np.clip(np.concatenate([peaks - 1, peaks, peaks + 1]), 0, len(rows) - 1))
            samples.append(phase.constraint_samples(name)[around])
        found.append(grid.points[np.unique(np.concatenate(samples))])
    return found


def refine(problem: GaitProblem, run: dict[str, Any], solve: Solve,
           tolerance: float) -> tuple[dict[str, Any], dict[str, Any]]:
    """Add rows where the dense check finds violations and solve again, until it finds none.

    Args:
        problem: the gait problem ``run`` solved; its grids gain the instants added (``GaitProblem.use_grids``).
        run: the solver's run (``x``, ``status``, ``message``, ``iterations``); an ``optimal`` one is refined.
        solve: re-runs the solver on the refined problem from a scaled start (warm, from the current point).
        tolerance: the feasibility tolerance (scaled units, ``constraints``).

    Returns:
        The last run, ``failed`` when the dense check still finds a violation after
        ``problem.options.refinement_rounds`` rounds, or when a re-solve does not end optimal (then from the
        point before it); and the record of the rounds: ``rounds``, ``rows_added`` (inequality rows),
        ``instants_added`` (per phase), ``iterations`` (of the re-solves), ``dense_samples`` per phase.
    """
    record: dict[str, Any] = {"rounds": 0, "rows_added": 0, "instants_added": [0] * len(problem.grids),
                              "iterations": 0, "dense_samples": dense_samples(problem)}
    if run["status"] != "optimal":
        return run, record
    grid, rows = dense_grid(problem), len(problem.inequalities(run["x"]))
    while True:
        y = np.asarray(run["x"], dtype=float)
        dense = dense_check(problem, y)
        found = violated_instants(dense, grid, tolerance)
        if not any(len(instants) for instants in found):
            return run, record
        if record["rounds"] == problem.options.refinement_rounds:
            return {**run, "status": "failed", "message": (
                f"{run['message']}; a constraint is violated by {np.max(dense.inequalities()):.3g} between the grid "
                f"points after {record['rounds']} refinement rounds")}, record
        previous = problem.grids
        problem.use_grids(tuple(PhaseGrid.build(problem.options.samples, np.union1d(old.instants, new))
                                for old, new in zip(previous, found, strict=True)))
        record["rounds"] += 1
        attempt = solve(problem, y)
        record["iterations"] += attempt["iterations"]
        if attempt["status"] != "optimal":
            problem.use_grids(previous)
            return {**run, "status": "failed", "message": (
                f"{run['message']}; refinement round {record['rounds']} ended {attempt['status']} "
                f"({attempt['message']})")}, record
        record["rows_added"] = len(problem.inequalities(attempt["x"])) - rows
        record["instants_added"] = [len(g.instants) for g in problem.grids]
        run = attempt
