"""Gaits over walking speeds: continuation, carried basins, the largest speed, on the workers.

Continuation (DESIGN.md section 3; ``sweep_gait``): a sweep solves its anchor speed from ``optimize``'s default
starts, then goes up and down from there, solving each speed from the optima it carries from the last one (the
cheapest and a runner-up of another basin), from the default starts too every ``PORTFOLIO_EVERY``-th speed and
wherever continuation fails; a consistency pass then re-solves each speed from its neighbours' optima. A speed
counts as reachable by a gait when its optimization ends ``optimal``.
The results go to a ``store.Store``.
"""

from __future__ import annotations

import logging
import math
import multiprocessing
import os
import re
import signal
import sys
import time
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import CancelledError, ProcessPoolExecutor
from contextlib import ExitStack, contextmanager, suppress
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from ..errors import InvalidInput, SweepStopped
from ..files import SPEED_DIGITS
from ..motion.gaits import check_gait
from ..options import DEFAULT_STARTS, OUTPUT_SAMPLES, PORTFOLIO_EVERY, WORKER_TIMEOUT, GaitOptions, check_output_samples
from ..robot.biped import Biped, load_robot
from ..solve.forks import die_with_parent, serve_in_turn
from ..solve.optimize import optimize
from ..solve.problem import GaitProblem, check_reachable_speed
from ..solve.result import GaitResult
from ..solve.starts import FLAT_FOOT_GAIT
from ..solve.starts import ordered as ordered_starts
from .lock import SweepLock
from .store import Store, sweep_record

GIVE_UP = 2
"""Failed speeds in a row, past an optimal one, after which a sweep stops going faster with a gait."""
CONSISTENCY = 0.005
"""A neighbour's optimum that lowers a speed's cost by more than this share replaces it (``_consistent``); two
optima whose costs are closer than this share are taken for one basin (``_basins``)."""
ANCHOR_FROUDE = 0.35
"""A sweep starts at the speed nearest ``ANCHOR_FROUDE √(g l)`` (leg length l: 0.92 m/s on table3, 1.0 on phema
and rabbit) and goes up and down from there: at low speed the toe gaits crawl from the kinematic and flat-foot
starts (table3's gait 6 at 0.3 m/s: both at their iteration limit, 111 s) and are reached by continuation
downward, as at high speed by continuation upward."""
BASINS = 2
"""Optima a sweep carries from one speed to the next: the cheapest and the runner-up of another basin (costs
more than ``CONSISTENCY`` apart), which may reach further (``_basins``)."""
SCHEDULER_ADDRESS = re.compile(r"^(tcp|tls|ws|wss|ucx)://[^\s/:]+:\d+/?$")
"""The form of a Dask scheduler's address."""
DASK_CONNECT_TIMEOUT = "10s"
"""How long to wait for a Dask scheduler to answer."""


def _better(first: GaitResult | None, second: GaitResult) -> GaitResult:
    """The optimal one of two results, the cheaper when both are."""
    if first is None or (second.optimal and (not first.optimal or second.cost < first.cost)):
        return second
    return first


def _solved(robot: Biped, gait: int, speed: float, solvers: tuple[str, ...], **options: Any) -> GaitResult:
    """``optimize`` with each solver in turn until one ends optimal; the better result."""
    best: GaitResult | None = None
    for solver in solvers:
        best = _better(best, optimize(robot, gait, speed, solver=solver, **options))
        if best.optimal:
            break
    assert best is not None
    return best


def solve_with_continuation(
    robot: Biped,
    gait: int,
    speed: float,
    neighbour: GaitResult | None,
    solvers: tuple[str, ...] = ("optim",),
    kinematic: bool = True,
    **options: Any,
) -> GaitResult:
    """Optimize from an optimal neighbour's parameters, or from ``optimize``'s default starts without one.

    Raises:
        ValueError: when there is no start to try (no optimal neighbour and ``kinematic`` false).
    """
    if neighbour is not None and neighbour.optimal:
        return _solved(robot, gait, speed, solvers, start=np.asarray(neighbour.parameters), **options)
    if not kinematic:
        raise ValueError("no start to try: give an optimal neighbour or allow the kinematic guess")
    return _solved(robot, gait, speed, solvers, **options)


def _basins(found: list[GaitResult]) -> list[GaitResult]:
    """The results of one speed as the basins a sweep carries, cheapest first (at most ``BASINS``).

    The optimal ones, one per basin (an optimum within ``CONSISTENCY`` of a cheaper one is taken for the same);
    without any, the best of the others alone.
    """
    optimal = sorted((r for r in found if r.optimal), key=lambda r: r.cost)
    kept: list[GaitResult] = []
    for result in optimal:
        if all(result.cost > (1.0 + CONSISTENCY) * other.cost for other in kept):
            kept.append(result)
    if kept:
        return kept[:BASINS]
    best: GaitResult | None = None
    for result in found:
        best = _better(best, result)
    assert best is not None
    return [best]


def _solved_speed(robot: Biped, gait: int, speed: float, carried: list[GaitResult], portfolio: bool,
                  certify: bool = False, flat: GaitResult | None = None, solvers: tuple[str, ...] = ("optim",),
                  **options: Any) -> list[GaitResult]:
    """One speed of a sweep's pass: from each carried basin's optimum, and from each default start alone.

    The default starts run with ``portfolio``, and wherever no carried basin ends optimal, except with
    ``certify`` where every carried basin ended ``infeasible`` (a converged violation minimization from each):
    past a gait's largest speed the default starts end infeasible too, and slowly (on table3, the twelve of the
    six gaits' first speeds past their largest took 138 s of a 1048 s sweep on one core, and none found a gait).
    A default start is refined only when its grid optimum is below the dearer of ``BASINS`` optima found already
    (``optimize``'s ``refine_below``): refining would not make it cheaper, and ``_basins`` would drop it.
    The flat-foot start embeds ``flat``, the sweep's result of the flat-foot gait at this speed, when there is
    one (instead of solving that gait again from its own start: table3's gait 6 at 1.5 m/s, 1.7 s against 12.8).
    Returns ``_basins`` of what was found.
    """
    found = [_solved(robot, gait, speed, solvers, start=np.asarray(basin.parameters), **options)
             for basin in carried]
    certified = certify and bool(found) and all(r.status == "infeasible" for r in found)
    if (portfolio or not any(r.optimal for r in found)) and not certified:
        problem = GaitProblem(robot, gait, speed, options.get("options"))
        for name in ordered_starts(problem)[:DEFAULT_STARTS]:
            kept = _basins(found) if found else []
            bound = kept[-1].cost if len(kept) == BASINS and all(r.optimal for r in kept) else None
            given = ({"flat_foot_parameters": np.asarray(flat.parameters)}
                     if flat is not None and name == "flat_foot" else {})
            found.append(_solved(robot, gait, speed, solvers, starts=[name], refine_below=bound, **given, **options))
    return _basins(found)


def _consistent(robot: Biped, gait: int, results: dict[float, GaitResult], store: Store | None,
                tried: set[tuple[float, float, float]], grid: list[float], **options: Any) -> None:
    """Re-solve every speed of ``grid`` from its neighbours' optima until none lowers a cost by ``CONSISTENCY``.

    The grid: the sweep's speeds, not the bisection's midpoints. Continuation stays in the basin it started in,
    so passes up and down can leave a spike (table3's gait 4 in an earlier release: 1265, 2100 and 1409 N² m s
    at 0.8, 0.9 and 1.0 m/s). Each (speed, neighbour optimum) pair is solved once (``tried``: those the passes
    solved already); a result that improves (or the first optimal one at a speed) is stored and its neighbours
    are tried again. A re-solve whose grid optimum does not beat the current cost by ``CONSISTENCY`` is not
    refined (``optimize``'s ``refine_below``): it would not replace the current one.
    """
    changed = True
    while changed:
        changed = False
        ordered = [speed for speed in grid if speed in results]
        for index, speed in enumerate(ordered):
            for other in ordered[max(index - 1, 0): index] + ordered[index + 1: index + 2]:
                neighbour = results[other]
                if not neighbour.optimal or (speed, other, neighbour.cost) in tried:
                    continue
                tried.add((speed, other, neighbour.cost))
                current = results[speed]
                bound = (1.0 - CONSISTENCY) * current.cost if current.optimal else None
                retry = solve_with_continuation(robot, gait, speed, neighbour, kinematic=False, refine_below=bound,
                                                **options)
                if retry.optimal and (not current.optimal or retry.cost < (1.0 - CONSISTENCY) * current.cost):
                    results[speed] = _keep(store, [retry])[0]
                    changed = True


def anchor_index(robot: Biped, speeds: list[float]) -> int:
    """Index of the speed of ``speeds`` (sorted) nearest ``ANCHOR_FROUDE √(g l)``, where a sweep starts."""
    target = ANCHOR_FROUDE * math.sqrt(robot.gravity * robot.leg_length)
    return min(range(len(speeds)), key=lambda i: abs(speeds[i] - target))


STAGES = ("anchor", "up", "down", "consistent")
"""A gait's sweep in the order its stages run (``GaitSweep``); "up" and "down" may run side by side."""


@dataclass
class GaitSweep:
    """One gait's sweep over speeds, in ``STAGES`` that the store links (so that each may run in its own process).

    ``anchor`` solves the anchor speed (``anchor_index``) from ``optimize``'s default starts, each alone. ``up``
    goes from there to faster speeds, each solved from the optima carried from the last (the cheapest and the
    runner-up of another basin, ``BASINS``), until a speed past an optimal one is certified ``infeasible`` or
    ``give_up`` speeds in a row fail (past its largest speed every start of a gait fails, slowly); then, with
    ``resolution``, it bisects between the fastest optimal speed and the next one. ``down`` goes from the anchor
    to the slowest speed. On both ways, every ``portfolio_every``-th speed from the anchor, and every speed where
    no carried basin ends optimal, is solved from the default starts too. ``consistent`` is the consistency pass
    (``_consistent``). Results already in the store are reused (resume).

    Attributes:
        robot: the biped.
        gait: 1..6.
        speeds: m/s, sorted.
        store: where results (and the runner-up basins) are written and read back; None keeps them in memory.
        options: passed to ``optimize`` (samples, ...), and ``solvers``: tried in turn until one ends optimal.
        resolution: m/s, the bisection's resolution (None: no refinement).
        give_up: consecutive failures past an optimal speed that end the way up (None: try every speed).
        portfolio_every: run the default starts at every this many speeds from the anchor besides the carried
            basins (1: at every speed, the slowest and surest; 0: at the anchor only): continuation stays in
            the basin it started in (table3's gait 4 at 1.2 m/s: 3441 N² m s from its neighbour, 2984 from
            the flat-foot start).
        consistent: whether the consistency pass runs.
        on_result: called after each speed of the ways (e.g. to advance a progress bar).
    """

    robot: Biped
    gait: int
    speeds: list[float]
    store: Store | None = None
    options: dict[str, Any] = field(default_factory=dict)
    resolution: float | None = None
    give_up: int | None = GIVE_UP
    portfolio_every: int = PORTFOLIO_EVERY
    consistent: bool = True
    on_result: Callable[[GaitResult], None] | None = None
    results: dict[float, GaitResult] = field(default_factory=dict)
    """What the stages found so far (or the store holds), by speed."""
    basins: dict[float, list[GaitResult]] = field(default_factory=dict)
    """The basins the ways found at each speed, cheapest first (``_basins``)."""

    @property
    def anchor(self) -> int:
        """Index of the anchor speed in ``speeds``."""
        return anchor_index(self.robot, self.speeds)

    def run(self, stage: str) -> None:
        """Run one of ``STAGES`` (the ones before it must have run, here or in another process on the store).

        The ways read the speeds they need from the store as they go; the consistency pass reads all of this
        gait's results first (those of both ways, and of a run that was resumed).
        """
        if stage == "anchor":
            self._anchor_basins()
        elif stage in ("up", "down"):
            self._way(stage == "up")
        else:
            if self.store:
                self.results |= {r.speed: r for r in self.store.results(self.gait)}
            if self.consistent:
                _consistent(self.robot, self.gait, self.results, self.store, self._tried(), self.speeds,
                            **self.options)

    def _solved_at(self, speed: float, carried: list[GaitResult], portfolio: bool,
                   upward: bool = False) -> list[GaitResult]:
        """The basins at ``speed``: found before, stored, or solved from the carried ones and the default starts.

        On the way ``upward``, no default starts where every carried basin is certified infeasible (``_solved_speed``).
        """
        found = self.basins.get(speed) or (self.store.basins(self.gait, speed) if self.store else [])
        if not found:
            flat = (self.store.load(FLAT_FOOT_GAIT[self.gait], speed)
                    if self.store and self.gait in FLAT_FOOT_GAIT else None)
            found = _keep(self.store, _solved_speed(self.robot, self.gait, speed, carried,
                                                    portfolio or not carried, upward, flat, **self.options))
        self.results[speed], self.basins[speed] = found[0], found
        return found

    def _anchor_basins(self) -> list[GaitResult]:
        """The optimal basins at the anchor (solved from the default starts, each alone, unless known)."""
        return [r for r in self._solved_at(self.speeds[self.anchor], [], portfolio=True) if r.optimal]

    def _way(self, upward: bool) -> None:
        """From the anchor up to the faster speeds (then the bisection), or down to the slower ones."""
        way = self.speeds[self.anchor + 1:] if upward else self.speeds[:self.anchor][::-1]
        carried, failures = self._anchor_basins(), 0
        for distance, speed in enumerate(way, start=1):
            every = self.portfolio_every
            found = self._solved_at(speed, carried, portfolio=every > 0 and distance % every == 0, upward=upward)
            optimal = [r for r in found if r.optimal]
            carried, failures = (optimal, 0) if optimal else (carried, failures + 1)
            if self.on_result:
                self.on_result(found[0])
            # Past an optimal speed, a certified infeasible one (a converged violation minimization, ``optimize``)
            # or ``give_up`` failures in a row end the way up: every start of a speed the gait cannot reach fails,
            # slowly (10 to 35 s each for the toe gaits).
            if upward and self.give_up and carried and (found[0].status == "infeasible"
                                                         or failures >= self.give_up):
                break
        # The way up's own speeds only: the way down may be storing the slower ones meanwhile.
        ours = [speed for speed in self.speeds[self.anchor:] if speed in self.results]
        reached = [speed for speed in ours if self.results[speed].optimal]
        beyond = [speed for speed in ours if reached and speed > reached[-1]]
        if upward and self.resolution and beyond:
            _, _, midpoints = _bisect(self.robot, self.gait, self.results[reached[-1]], beyond[0], self.resolution,
                                      self.store, **self.options)
            self.results.update(midpoints)

    def _tried(self) -> set[tuple[float, float, float]]:
        """The (speed, neighbour's speed, its cost) pairs the ways solved.

        Each grid speed from the optimum of its neighbour on the anchor's side.
        """
        tried = set()
        for index, speed in enumerate(self.speeds):
            if index != self.anchor:
                other = self.speeds[index - 1 if index > self.anchor else index + 1]
                if other in self.results and self.results[other].optimal:
                    tried.add((speed, other, self.results[other].cost))
        return tried


def sweep_gait(
    robot: Biped | str,
    gait: int,
    speeds: Iterable[float],
    store: Store | None = None,
    on_result: Callable[[GaitResult], None] | None = None,
    resolution: float | None = None,
    give_up: int | None = GIVE_UP,
    portfolio_every: int = PORTFOLIO_EVERY,
    consistent: bool = True,
    **options: Any,
) -> list[GaitResult]:
    """Solve one gait over speeds by continuation up and down from an anchor, in this process (``GaitSweep``).

    Returns every result, the bisection's midpoints too, by speed.
    """
    biped = robot if isinstance(robot, Biped) else load_robot(robot)
    ordered = sorted(round(float(s), SPEED_DIGITS) for s in speeds)
    plan = GaitSweep(biped, gait, ordered, store, options, resolution, give_up, portfolio_every, consistent,
                     on_result)
    for stage in STAGES:
        plan.run(stage)
    return [plan.results[speed] for speed in sorted(plan.results)]


def _keep(store: Store | None, basins: list[GaitResult]) -> list[GaitResult]:
    """Save a speed's result, and its runner-up basin when there is one, in the store (when there is one)."""
    if store:
        store.save(*basins[:2])
    return basins


def max_speed(
    robot: Biped | str,
    gait: int,
    start: GaitResult,
    increment: float = 0.1,
    resolution: float = 0.01,
    limit: float = 5.0,
    **options: Any,
) -> tuple[float, GaitResult]:
    """The largest speed the gait reaches, starting from an optimal result.

    Steps of ``increment`` (m/s) by continuation, then bisection down to ``resolution`` between the last
    reachable and the first unreachable speed.

    Returns:
        The speed and its optimal result.
    """
    if not start.optimal:
        raise ValueError("max_speed needs an optimal starting result")
    robot = robot if isinstance(robot, Biped) else load_robot(robot)
    best, high = start, None
    while high is None and best.speed + increment <= limit:
        result = solve_with_continuation(robot, gait, round(best.speed + increment, SPEED_DIGITS), best, **options)
        if result.optimal:
            best = result
        else:
            high = result.speed
    if high is None:
        return best.speed, best
    speed, best, _ = _bisect(robot, gait, best, high, resolution, None, **options)
    return speed, best


def _bisect(robot: Biped, gait: int, best: GaitResult, high: float, resolution: float, store: Store | None,
            **options: Any) -> tuple[float, GaitResult, dict[float, GaitResult]]:
    """Bisect between an optimal result's speed and an unreachable speed ``high`` down to ``resolution``.

    Each midpoint starts from the fastest optimal result so far; stored midpoints are reused (resume).
    Returns the largest reachable speed, its result, and every midpoint's result by speed.
    """
    low, tried = best.speed, {}
    while high - low > resolution + 1e-12:
        middle = round(0.5 * (low + high), SPEED_DIGITS)
        if middle in (low, high):
            break
        stored = store.load(gait, middle) if store else None
        result = stored or _keep(store, [solve_with_continuation(robot, gait, middle, best, **options)])[0]
        tried[middle] = result
        if result.optimal:
            best, low = result, middle
        else:
            high = middle
    return low, best, tried


def parse_speeds(text: str) -> list[float]:
    """Speeds from ``START:STOP:STEP`` (inclusive of STOP) or a comma-separated list, m/s.

    A range runs upward: ``1.2:0.4:0.2`` (STOP below START) is refused with the range to write instead (a sweep
    solves its speeds from the slowest up, whatever their order).

    Raises:
        InvalidInput: not a range or list of numbers, a STEP that is not positive, STOP below START, or a speed
            that is not positive.
    """
    usage = "write START:STOP:STEP (m/s, STOP included), e.g. 0.1:1.5:0.1, or a list, e.g. 0.3,0.5"
    try:
        values = [float(v) for v in text.split(":" if ":" in text else ",")]
    except ValueError as error:
        raise InvalidInput(f"speeds '{text}': {usage}") from error
    if ":" in text:
        if len(values) != 3:
            raise InvalidInput(f"speeds '{text}': {usage}")
        start, stop, step = values
        if not step > 0:
            raise InvalidInput(f"speeds '{text}': STEP {step:g} is not positive; {usage}")
        if stop < start:
            raise InvalidInput(f"speeds '{text}': STOP {stop:g} is below START {start:g}; a range runs upward: "
                               f"{stop:g}:{start:g}:{step:g}")
        values = [start + i * step for i in range(int(np.floor((stop - start) / step + 1e-9)) + 1)]
    speeds = [round(v, SPEED_DIGITS) if math.isfinite(v) else v for v in values]
    if not all(math.isfinite(v) and v > 0 for v in speeds):
        raise InvalidInput(f"speeds '{text}': walking speeds are positive, at least 0.001 m/s; {usage}")
    return speeds


def largest_optimal_speeds(results: Iterable[GaitResult]) -> dict[int, tuple[GaitResult, bool]]:
    """Each gait's fastest optimal result, and whether it is capped.

    Capped: no faster speed was tried with that gait, so the sweep's range ended there and the gait may well go
    faster (otherwise a faster speed ended not optimal: the largest speed is bracketed).
    """
    results = list(results)
    out: dict[int, tuple[GaitResult, bool]] = {}
    for gait in sorted({r.gait for r in results}):
        tried = [r for r in results if r.gait == gait]
        optimal = [r for r in tried if r.optimal]
        if optimal:
            fastest = max(optimal, key=lambda r: r.speed)
            out[gait] = fastest, fastest.speed >= max(r.speed for r in tried)
    return out


Task = tuple[str, int, list[float], str, dict[str, Any], dict[str, Any], str]
"""One gait's sweep: robot, gait, speeds, directory, sweep record, options, the sweep's run id (``SweepLock``)."""


REPORT_EVERY = 1.0
"""Seconds between two progress reports while no stage ends (the results a stage stores meanwhile)."""
SETTINGS = ("resolution", "give_up", "portfolio_every", "consistent")
"""The options of a task that are ``GaitSweep``'s own; the others go to ``optimize``."""


def _run_stage(task: Task, stage: str) -> None:
    """Run one stage of a gait's sweep (in a worker process)."""
    robot, gait, speeds, directory, record, options, run = task
    settings = {key: options[key] for key in SETTINGS if key in options}
    rest = {key: value for key, value in options.items() if key not in SETTINGS}
    GaitSweep(load_robot(robot), gait, speeds, Store(Path(directory), record, run), rest, **settings).run(stage)


class _Handle(Protocol):
    """A stage running elsewhere: a process pool's or Dask's future behind ``_FutureHandle``."""

    def ready(self) -> bool: ...

    def get(self) -> Any: ...


def _run_stages(tasks: list[Task], submit: Callable[[Task, str], _Handle], report: Callable[[], None],
                capacity: int, watch: Callable[[], None] = lambda: None) -> None:
    """Run every task's ``STAGES``: the anchor, then the ways up and down side by side, then the consistency pass.

    Each stage is ready as soon as the one it needs has ended, and at most ``capacity`` stages (the workers) run
    at once: the ready stage of the task first in ``tasks`` (``_in_order``: by priority) is submitted next, so
    that the workers share one gait's ways (table3's gait 6 is half the study on one core), start the next
    gait's anchor meanwhile, and never queue a long gait behind short ones. A toe-rotation gait is ready once its
    flat-foot gait's sweep of the same store has ended (``_waits_for``): its flat-foot start embeds that sweep's
    results. ``watch`` is called while waiting (it raises when the workers are lost: ``_DaskWatch``).
    """
    waits = _waits_for(tasks)
    ready = [(index, "anchor") for index in range(len(tasks)) if waits[index] is None]
    running: dict[_Handle, tuple[int, str]] = {}
    ways_done = [0] * len(tasks)
    reported = time.monotonic()
    while ready or running:
        ready.sort(key=lambda item: item[0])
        while ready and len(running) < capacity:
            index, stage = ready.pop(0)
            running[submit(tasks[index], stage)] = (index, stage)
        finished = [handle for handle in running if handle.ready()]
        if not finished:
            watch()
            time.sleep(0.2)
            if time.monotonic() - reported < REPORT_EVERY:
                continue
        for handle in finished:
            index, stage = running.pop(handle)
            handle.get()  # raises a worker's error here
            if stage == "anchor":
                ready += [(index, "up"), (index, "down")]
            elif stage != "consistent":
                ways_done[index] += 1
                if ways_done[index] == 2:
                    ready.append((index, "consistent"))
            else:
                ready += [(other, "anchor") for other, needed in enumerate(waits) if needed == index]
        report()
        reported = time.monotonic()


def _waits_for(tasks: list[Task]) -> list[int | None]:
    """For each task, the index of the task whose sweep it waits for: its flat-foot gait's in the same store."""
    where = {(task[3], task[1]): index for index, task in enumerate(tasks)}
    return [where.get((task[3], FLAT_FOOT_GAIT[task[1]])) if task[1] in FLAT_FOOT_GAIT else None for task in tasks]


def _start_worker(parent: int) -> None:
    """In a worker process of ``parent`` (a pid): Ctrl-C left to the parent, every start solved in this process.

    The parent stops the workers on Ctrl-C or SIGTERM (no traceback from each: SIGTERM, the default action,
    ends a worker at once); the workers already use the cores. A worker ends with its parent, however the
    parent ends (``kill -9``: ``die_with_parent``), and writes nothing more.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    die_with_parent(parent)
    serve_in_turn()


def _checked_arguments(gaits: Iterable[int], speeds: Iterable[float], workers: int, scheduler: str | None,
                       options: dict[str, Any]) -> tuple[list[int], list[float], dict[str, Any]]:
    """A sweep's gaits, its speeds (sorted, rounded), and its options with ``portfolio_every`` (recorded there).

    The API's default of ``portfolio_every`` is then the CLI's, and both record the same sweep.

    Raises:
        InvalidInput: (or ``UnknownGait``) for a sweep that cannot run, before anything is written.
    """
    gaits, speeds = list(gaits), sorted(round(float(s), SPEED_DIGITS) for s in speeds)
    options = {"portfolio_every": PORTFOLIO_EVERY, **options}
    if not gaits:
        raise InvalidInput("no gaits: give at least one gait of Table 1, e.g. 1,4")
    for gait in gaits:
        check_gait(gait)
    if not speeds or not all(math.isfinite(s) and s > 0 for s in speeds):
        raise InvalidInput(f"speeds {speeds}: give positive walking speeds, m/s, e.g. 0.1:1.5:0.1")
    if not isinstance(workers, int) or workers < 1:
        raise InvalidInput(f"workers {workers}: give at least 1 worker process (--workers)")
    resolution = options.get("resolution")
    if resolution is not None and not (math.isfinite(resolution) and resolution > 0):
        raise InvalidInput(f"resolution {resolution}: give a positive bisection resolution in m/s, e.g. 0.025 "
                           "(--resolution 0: no refinement)")
    every = options.get("portfolio_every")
    if isinstance(every, bool) or not isinstance(every, int) or every < 0:
        raise InvalidInput(f"portfolio every {every!r} speeds: give a whole number >= 0 (--portfolio-every; 1: at "
                           "every speed, 0: at the anchor only)")
    check_output_samples(options.get("output_samples", OUTPUT_SAMPLES[0]), "output samples (--samples)")
    if scheduler is not None and not SCHEDULER_ADDRESS.match(scheduler):
        raise InvalidInput(f"scheduler '{scheduler}': give a Dask scheduler's address, e.g. tcp://host:8786")
    return gaits, speeds, options


def sweep(
    robot: str,
    gaits: Iterable[int],
    speeds: Iterable[float],
    directory: str | Path,
    workers: int = 1,
    progress: Callable[[int, int], None] | bool | None = None,
    scheduler: str | None = None,
    worker_timeout: float = WORKER_TIMEOUT,
    **options: Any,
) -> list[GaitResult]:
    """Sweep gaits over speeds into a store, each gait's stages on the workers; resumes what the store holds.

    Args:
        robot: shipped robot name or URDF path (each worker loads it).
        gaits: gait numbers.
        speeds: m/s.
        directory: the store: new, empty, or one this same sweep wrote (robot, gaits, speeds and options are
            recorded in its ``index.json``). With a Dask cluster its workers write there: they must see it (a
            LocalCluster, or a shared filesystem). It is locked for the sweep's lifetime (``lock.SweepLock``).
        workers: local processes (1 runs in this process); not used with ``scheduler``.
        progress: called as ``progress(done, total)`` while the sweep runs (``total``: the grid's results;
            ``done`` counts the refinement's results too, and a gait that gives up leaves fewer); ``True``: a bar
            on stderr; ``None`` (the default): a bar when stderr is a terminal; ``False``: nothing.
        scheduler: address of a running Dask distributed scheduler (``tcp://host:8786``) to run the gaits on
            its workers instead of local processes (needs ``pip install biped-gaits[dask]``).
        worker_timeout: s, how long a sweep on ``scheduler`` waits while the cluster has no worker before it
            stops with ``SweepStopped``.
        options: passed to ``sweep_gait`` (``resolution``, ``portfolio_every``) and ``optimize`` (``output_samples``,
            ...).

    Raises:
        InvalidInput: a bad gait, speed, worker count, resolution, output samples or scheduler address, or a
            scheduler that does not answer (checked before anything is written).
        SweepFolderError: ``directory`` holds another sweep or no sweep.
        SweepFolderLocked: another sweep is writing ``directory``.
        SweepStopped: the Dask scheduler was lost, or the cluster had no worker for ``worker_timeout``.
        DiskFull: no room left for a result (nothing partial is left).

    On Ctrl-C (``KeyboardInterrupt``) and on every error the worker processes are stopped (a Dask worker that
    goes on writes nothing more: ``lock.still_running``); the results stored so far stay, and the same call
    continues from them.
    """
    gaits, speeds, options = _checked_arguments(gaits, speeds, workers, scheduler, options)
    if not (math.isfinite(worker_timeout) and worker_timeout > 0):
        raise InvalidInput(f"worker timeout {worker_timeout:g} s: give a positive time in s (--worker-timeout)")
    with ExitStack() as held:
        client = held.enter_context(_dask_client(scheduler)) if scheduler is not None else None
        store, tasks = _claimed(robot, gaits, speeds, directory, options, held)
        total = len(speeds) * len(gaits)
        bar = _bar(f"sweep {store.directory}", total) if progress is True or (
            progress is None and sys.stderr.isatty()) else None
        call = progress if callable(progress) else None

        def report() -> None:
            done = len(list(store.directory.glob("gait*_*.json")))
            if call:
                call(done, total)
            if bar is not None:
                bar.total, bar.n = max(total, done), done
                bar.refresh()

        try:
            _run(_in_order(tasks), workers, client, report, worker_timeout)
        finally:
            if bar is not None:
                bar.close()
        store.write_index()
        return store.results()


def _bar(what: str, total: int) -> Any:
    """A progress bar on stderr counting a sweep's results (tqdm, imported when a bar is shown)."""
    from tqdm import tqdm

    return tqdm(total=total, desc=what, unit="result", file=sys.stderr)


def sweep_robots(
    robots: dict[str, str | Path],
    gaits: Iterable[int],
    speeds: Iterable[float],
    workers: int = 1,
    scheduler: str | None = None,
    worker_timeout: float = WORKER_TIMEOUT,
    **options: Any,
) -> dict[str, list[GaitResult]]:
    """``sweep`` of several robots (name or URDF: directory) in one pool: every (robot, gait) task, longest first.

    One pool keeps the workers busy where one robot's sweep would leave them idle behind its slowest gait.
    Returns each robot's results.
    """
    gaits, speeds, options = _checked_arguments(gaits, speeds, workers, scheduler, options)
    with ExitStack() as held:
        client = held.enter_context(_dask_client(scheduler)) if scheduler is not None else None
        claimed = {robot: _claimed(robot, gaits, speeds, directory, options, held)
                   for robot, directory in robots.items()}
        _run(_in_order([task for _, tasks in claimed.values() for task in tasks]), workers, client, lambda: None,
             worker_timeout)
        for store, _ in claimed.values():
            store.write_index()
        return {robot: store.results() for robot, (store, _) in claimed.items()}


def _claimed(robot: str, gaits: list[int], speeds: list[float], directory: str | Path,
             options: dict[str, Any], held: ExitStack) -> tuple[Store, list[Task]]:
    """The store of one robot's sweep, locked until ``held`` closes and claimed, and its gait tasks.

    Raises:
        SweepFolderLocked: another sweep writes the folder.
        SweepFolderError: the folder holds another sweep.
    """
    biped = load_robot(robot)
    for gait in gaits:
        check_reachable_speed(biped, gait, max(speeds), options.get("options") or GaitOptions(), "speeds up to")
    lock = held.enter_context(SweepLock(Path(directory)))
    store = Store(Path(directory), sweep_record(biped, gaits, speeds, options), lock.run)
    store.claim()
    location = biped.urdf and os.path.abspath(biped.urdf)  # workers may run elsewhere
    return store, [(location or robot, gait, speeds, str(store.directory.resolve()), store.sweep or {}, options,
                    lock.run) for gait in gaits]


PRIORITY = (3, 6, 1, 4, 2, 5)
"""The order of the gaits' tasks (``_in_order``): each toe-rotation gait right after its flat-foot gait, whose
sweep it waits for (``_run_stages``); the longest of those pairs first (this release's study, the kept results'
time on table3, phema and rabbit: gait 6 135, 137, 110 s; gait 4 67, 53, 74 s; gait 5 34, 39, 33 s)."""


def _in_order(tasks: list[Task]) -> list[Task]:
    """The tasks in ``PRIORITY`` order of their gaits, each gait for every store in turn."""
    return sorted(tasks, key=lambda task: PRIORITY.index(task[1]))


def _run(tasks: list[Task], workers: int, client: Any, report: Callable[[], None], worker_timeout: float) -> None:
    """Run the gait tasks on a Dask client's cluster, in this process (``workers <= 1``) or on a pool of processes."""
    report()
    if client is not None:
        _sweep_on_dask(client, tasks, report, worker_timeout)
    elif workers <= 1:
        for task in tasks:
            for stage in STAGES:
                _run_stage(task, stage)
                report()
    else:
        # A worker that dies (killed, out of memory) breaks the pool: its stage raises BrokenProcessPool, where
        # multiprocessing.Pool's would never end. On Ctrl-C or an error the workers are stopped: no solve runs on
        # unseen.
        with ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("fork"),
                                 initializer=_start_worker, initargs=(os.getpid(),)) as pool:
            try:
                _run_stages(tasks, lambda task, stage: _FutureHandle(pool.submit(_run_stage, task, stage)), report,
                            workers)
            except BaseException:
                _stop_workers(pool)
                raise


def _stop_workers(pool: ProcessPoolExecutor) -> None:
    """Terminate the pool's worker processes and cancel its queued stages."""
    # The executor's own map of its processes: Python has no public way to stop them before 3.14.
    for process in list((pool._processes or {}).values()):
        process.terminate()
    pool.shutdown(wait=False, cancel_futures=True)


@dataclass(eq=False)
class _FutureHandle:
    """A process pool's or Dask's future as a ``_Handle`` (hashed by identity)."""

    future: Any

    def ready(self) -> bool:
        return bool(self.future.done())

    def get(self) -> Any:
        return self.future.result()


DASK_LOGGERS = ("distributed", "tornado", "asyncio")
"""The loggers that report a lost Dask scheduler, each its own traceback: quiet while a sweep's client runs (the
sweep says it in one line, ``SweepStopped``)."""


class _ClosedGatherFilter(logging.Filter):
    """Drops asyncio's report of a Dask gather that the client's closing ended (``distributed.client.AllExit``).

    A stage whose worker was lost after it finished leaves its result's gather waiting (``_DaskHandle.get``); closing
    the client ends it with ``AllExit``, and asyncio reports that exception "never retrieved", with its traceback,
    when the task is collected, which can be after the sweep has restored the loggers' levels (at the process's
    exit). The sweep has said what happened in one line already.
    """

    def filter(self, record: logging.LogRecord) -> bool:
        error = record.exc_info[1] if record.exc_info else None
        return type(error).__name__ != "AllExit" or type(error).__module__ != "distributed.client"


_CLOSED_GATHER_FILTER = _ClosedGatherFilter()


@contextmanager
def _dask_client(scheduler: str) -> Iterator[Any]:
    """A client of the Dask scheduler at ``scheduler``, connected before the sweep writes anything.

    Raises:
        InvalidInput: ``distributed`` is not installed, or no scheduler answers at ``scheduler``.
    """
    try:
        from distributed import Client
    except ImportError as error:
        raise InvalidInput("a Dask scheduler needs the distributed package: pip install 'biped-gaits[dask]'") from error
    try:
        client = Client(scheduler, timeout=DASK_CONNECT_TIMEOUT)
    except OSError as error:
        raise InvalidInput(f"no Dask scheduler answers at '{scheduler}' ({error}): start one (dask scheduler) "
                           "or give its address, e.g. tcp://host:8786") from error
    logging.getLogger("asyncio").addFilter(_CLOSED_GATHER_FILTER)  # once: adding the same filter again adds none
    # Each logger of theirs: a child's record reaches its parents' handlers whatever the parents' levels.
    names = [*DASK_LOGGERS, *(name for name in logging.root.manager.loggerDict if name.split(".")[0] in DASK_LOGGERS)]
    levels = {name: logging.getLogger(name).level for name in names}
    for name in names:
        logging.getLogger(name).setLevel(logging.CRITICAL + 1)
    try:
        yield client
    finally:
        with suppress(Exception):  # a lost scheduler: closing says so once more
            client.close(timeout=2)
        for name, level in levels.items():
            logging.getLogger(name).setLevel(level)


@dataclass
class _DaskWatch:
    """``_run_stages``'s ``watch`` on a Dask cluster.

    Raises ``SweepStopped`` when the scheduler is lost, or when the cluster has had no worker for ``timeout`` s
    (asked every ``ASK_EVERY`` s).
    """

    client: Any
    timeout: float
    alone_since: float | None = None
    asked: float = -math.inf
    ASK_EVERY = 1.0

    def __call__(self) -> None:
        address = self.client.scheduler.address
        if self.client.status != "running":
            raise SweepStopped(f"the Dask scheduler at {address} was lost")
        now = time.monotonic()
        if now - self.asked < self.ASK_EVERY:
            return
        self.asked = now
        try:
            workers = len(self.client.scheduler_info().get("workers", {}))
        except Exception as error:  # the connection broke while asking
            raise SweepStopped(f"the Dask scheduler at {address} was lost ({error})") from error
        if workers:
            self.alone_since = None
            return
        self.alone_since = self.alone_since or now
        if now - self.alone_since >= self.timeout:
            raise SweepStopped(f"the Dask cluster at {address} has had no worker for {self.timeout:g} s "
                               "(--worker-timeout)")


@dataclass(eq=False)
class _DaskHandle(_FutureHandle):
    """A Dask future whose cancellation (the scheduler was lost) is ``SweepStopped``.

    A finished future can be lost again, its result with the worker that held it, and then waits for a worker to
    compute it anew: ``get`` waits ``WAIT`` s at a time and asks ``watch`` between (``_DaskWatch``, which raises
    when the cluster has had no worker for its timeout), instead of waiting for a worker that may never come.
    """

    address: str = ""
    watch: Callable[[], None] = lambda: None
    WAIT = 1.0

    def get(self) -> Any:
        from distributed import KilledWorker

        try:
            while True:
                try:
                    return self.future.result(timeout=self.WAIT)
                except TimeoutError:
                    self.watch()
        except CancelledError as error:
            raise SweepStopped(f"the Dask scheduler at {self.address} was lost (the stage was cancelled)") from error
        except KilledWorker as error:
            raise SweepStopped(f"a stage ended every Dask worker that ran it ({error}; out of memory?)") from error


def _sweep_on_dask(client: Any, tasks: list[Task], report: Callable[[], None], worker_timeout: float) -> None:
    """Run the sweep tasks on the workers of a Dask client's cluster; on any end but success, cancel them."""
    submitted: list[Any] = []
    address = client.scheduler.address
    watch = _DaskWatch(client, worker_timeout)

    def submit(task: Task, stage: str) -> _Handle:
        try:
            submitted.append(client.submit(_run_stage, task, stage, pure=False))
        except Exception as error:  # the connection broke while submitting
            raise SweepStopped(f"the Dask scheduler at {address} was lost ({error})") from error
        return _DaskHandle(submitted[-1], address, watch)

    try:
        _run_stages(tasks, submit, report, max(1, sum(client.nthreads().values())), watch)
    except BaseException:
        with suppress(Exception):  # a lost scheduler cancels nothing: its workers' writes are refused anyway
            client.cancel(submitted)
        raise
