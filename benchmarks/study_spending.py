"""Where a study's CPU goes: every ``optimize`` call of a sweep, by what it was for, and whether it paid.

Runs ``sweep`` (table3, gaits 1-6, 0.1..2.0 m/s, two workers by default: the figure of ``side_by_side.sh study``)
with each call of the sweep's solver recorded in its worker: its role, its CPU time, its status and cost. Roles:

* ``anchor: START``: a default start, alone, at a gait's anchor speed;
* ``carried: cheapest`` and ``carried: runner-up``: a speed solved from the optima carried from the last one;
* ``default: START``: a default start at the other speeds of the ways up and down (``portfolio_every``);
* ``consistency``: the consistency pass's re-solves from a neighbour's optimum;
* ``bisection``: the midpoints between the fastest optimal speed and the next one.

Then, per role: the calls, their CPU and its share, the calls whose result is the one kept at its speed, and how
often the role alone reached the kept optimum (no call of another role at that speed came within 0.5 %): "cheaper"
when another role had an optimum there, dearer, "gained" when none had. That count sees a call's own speed only:
a basin a default start finds and continuation carries to the next speeds counts as ``carried`` there. The CPU
of the calls that ended ``infeasible`` (the certificates: a converged violation minimization) is given apart. The
kept share is the CPU of one call per kept result (the first that reached it) over all. The critical path is each
gait's anchor, then the longer of its ways, then its consistency pass, after the gait it waits for (a toe gait
waits for its flat-foot gait), in the calls' own CPU time; what N workers could give is the larger of
total CPU / N and that path.

usage: python benchmarks/study_spending.py [--robot table3] [--gaits 1,2,3,4,5,6] [--speeds 0.1:2.0:0.1]
                                          [--workers 2] [--out DIR] [--records FILE] [--portfolio-every K] [--joins]
                                          [--basins K]
With --records an earlier run's records are read instead of running the sweep again.

``--joins`` also asks, of every default start's solves: from which iteration on was its iterate feasible and within
``JOIN_DISTANCES`` (max-norm, the solver's variables scaled onto [-1, 1]) of an optimum the carried basins had
found at that speed, and did it end there? The iterations after that point are what stopping a start as it joins a
known basin would save (its CPU share by the call's CPU per iteration); a start that came that near and still
ended elsewhere (cheaper or not) is counted apart.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from collections import defaultdict
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from biped_gaits import optim
from biped_gaits.options import PORTFOLIO_EVERY
from biped_gaits.solve.problem import GaitProblem
from biped_gaits.solve.starts import FLAT_FOOT_GAIT
from biped_gaits.study import sweeps
from biped_gaits.study.store import Store

JOIN_DISTANCES = (0.05, 0.01, 0.001)
"""Distances to a known optimum at which ``--joins`` counts a start as joining it."""
JOINED_FEASIBLE = 1e-6
"""Largest violation of an iterate that counts as joining (``FEASIBILITY_TOLERANCE``)."""
TIE = 0.005
"""Two optima within this share of each other's cost are the same basin (``sweeps.CONSISTENCY``)."""


class Recorder:
    """Wraps the sweep's functions (before its workers fork) and appends one JSON line per solve to ``path``."""

    def __init__(self, path: Path, joins: bool = False):
        self.path = path
        self.joins = joins
        self.context: dict[str, Any] = {"stage": "", "role": None, "carried": [], "found": {}, "solves": []}

    def install(self) -> None:
        """Patch ``sweeps``: the stage, the role of each call, and the solve itself."""
        run, solved_speed, consistent, bisect, solved = (sweeps.GaitSweep.run, sweeps._solved_speed,
                                                         sweeps._consistent, sweeps._bisect, sweeps._solved)

        def staged(plan: sweeps.GaitSweep, stage: str) -> None:
            self.context["stage"] = stage
            run(plan, stage)

        def with_role(role: str | None, function: Callable[..., Any]) -> Callable[..., Any]:
            def call(*args: Any, **kwargs: Any) -> Any:
                self.context["role"] = role
                if function is solved_speed:
                    self.context["carried"] = [np.asarray(basin.parameters) for basin in args[3]]
                try:
                    return function(*args, **kwargs)
                finally:
                    self.context["role"] = None
            return call

        def recorded(robot: Any, gait: int, speed: float, solvers: tuple[str, ...], **options: Any) -> Any:
            began, wall = time.process_time(), time.time()
            role = self._role(options)
            self.context["solves"] = []
            result = solved(robot, gait, speed, solvers, **options)
            record = {"pid": os.getpid(), "gait": gait, "speed": speed, "stage": self.context["stage"],
                      "role": role, "status": result.status, "cost": result.cost,
                      "cpu_s": time.process_time() - began, "began": wall, "ended": time.time()}
            found = self.context["found"].setdefault((gait, speed), [])  # the carried optima: (scaled y, cost)
            problem = GaitProblem(robot, gait, speed, options.get("options"))
            if self.joins and role.startswith("default") and found:
                record["joins"] = self._joins([y for y, _ in found], self.context["solves"])
                record["trace"] = self._trace(problem, self.context["solves"])
                record["found_cost"] = min(cost for _, cost in found)
            if role.startswith("carried") and result.optimal:
                found.append((problem.scaled(np.asarray(result.parameters)), result.cost))
            self._write(record)
            return result

        if self.joins:
            solve = optim.solve

            def kept_history(problem: Any, x0: Any, *args: Any, **kwargs: Any) -> Any:
                result = solve(problem, x0, *args, **kwargs)
                self.context["solves"].append(result)
                return result

            optim.solve = kept_history

        sweeps.GaitSweep.run = staged  # type: ignore[method-assign,assignment]
        sweeps._solved_speed = with_role(None, solved_speed)
        sweeps._consistent = with_role("consistency", consistent)
        sweeps._bisect = with_role("bisection", bisect)
        sweeps._solved = recorded

    @staticmethod
    def _joins(found: list[np.ndarray], solves: list[Any]) -> list[dict[str, Any]]:
        """Per solve of the gait's own variables: iterations, the first joining one per distance, and the end."""
        out = []
        for result in solves:
            if result.x.shape != found[0].shape or not result.history:
                continue
            distance = np.array([min(float(np.max(np.abs(r.x - y))) for y in found) for r in result.history])
            feasible = np.array([r.max_violation <= JOINED_FEASIBLE for r in result.history])
            first = {str(d): next((int(k) for k in np.flatnonzero((distance <= d) & feasible)), None)
                     for d in JOIN_DISTANCES}
            end = min(float(np.max(np.abs(result.x - y))) for y in found)
            out.append({"iterations": len(result.history), "first": first, "end_distance": end,
                        "status": result.status})
        return out

    @staticmethod
    def _trace(problem: GaitProblem, solves: list[Any]) -> list[tuple[float, float]]:
        """The call's iterations on the gait's own variables, in order: (cost N² m s, largest violation)."""
        size = problem.layout.size
        return [(record.fun * problem.cost_scale, record.max_violation) for result in solves
                if result.x.shape == (size,) for record in result.history]

    def _role(self, options: dict[str, Any]) -> str:
        if self.context["role"]:
            return str(self.context["role"])
        if "starts" in options:
            return f"{'anchor' if self.context['stage'] == 'anchor' else 'default'}: {options['starts'][0]}"
        start = np.asarray(options["start"])
        index = next(i for i, basin in enumerate(self.context["carried"]) if np.array_equal(basin, start))
        return "carried: cheapest" if index == 0 else "carried: runner-up"

    def _write(self, record: dict[str, Any]) -> None:
        with self.path.open("a") as out:
            out.write(json.dumps(record) + "\n")


def table(records: list[dict[str, Any]], kept: dict[tuple[int, float], tuple[str, float]]) -> None:
    """Print the roles' table, the kept share, the critical path and what N workers could give."""
    total = sum(r["cpu_s"] for r in records)
    by_speed: dict[tuple[int, float], list[dict[str, Any]]] = defaultdict(list)
    for r in records:
        by_speed[(r["gait"], r["speed"])].append(r)

    def reaches(r: dict[str, Any], cost: float) -> bool:
        return r["status"] == "optimal" and r["cost"] <= (1.0 + TIE) * cost

    first_kept: set[int] = set()
    sole: dict[str, list[str]] = defaultdict(list)
    for key, (status, cost) in kept.items():
        calls = by_speed.get(key, [])
        if status != "optimal":
            continue
        matching = [r for r in calls if r["status"] == "optimal" and abs(r["cost"] - cost) <= 1e-9 * cost]
        if matching:
            first_kept.add(id(min(matching, key=lambda r: r["began"])))
        roles = {r["role"] for r in calls if reaches(r, cost)}
        if len(roles) == 1:
            role = roles.pop()
            others = [r for r in calls if r["role"] != role and r["status"] == "optimal"]
            sole[role].append("cheaper" if others else "gained")
    print(f"{'role':<24} {'calls':>5} {'CPU s':>8} {'share':>6} {'kept':>5} {'alone: cheaper':>14} {'gained':>6}")
    for role in sorted({r["role"] for r in records}):
        mine = [r for r in records if r["role"] == role]
        cpu = sum(r["cpu_s"] for r in mine)
        kept_calls = sum(id(r) in first_kept for r in mine)
        print(f"{role:<24} {len(mine):>5} {cpu:>8.1f} {cpu / total:>6.1%} {kept_calls:>5} "
              f"{sole[role].count('cheaper'):>14} {sole[role].count('gained'):>6}")
    infeasible = sum(r["cpu_s"] for r in records if r["status"] == "infeasible")
    kept_cpu = sum(r["cpu_s"] for r in records if id(r) in first_kept)
    print(f"{'all':<24} {len(records):>5} {total:>8.1f}")
    print(f"calls ending infeasible (the certificates): {infeasible:.1f} CPU s ({infeasible / total:.1%})")
    print(f"kept results' own calls: {kept_cpu:.1f} CPU s, {kept_cpu / total:.1%} of the study's solves")
    stage_cpu: dict[tuple[int, str], float] = defaultdict(float)
    for r in records:
        stage_cpu[(r["gait"], r["stage"])] += r["cpu_s"]
    ends: dict[int, float] = {}
    for gait in sorted({r["gait"] for r in records}, key=lambda g: FLAT_FOOT_GAIT.get(g, 0)):
        before = ends.get(FLAT_FOOT_GAIT.get(gait, 0), 0.0)
        ends[gait] = before + stage_cpu[(gait, "anchor")] + max(stage_cpu[(gait, "up")],
                                                                stage_cpu[(gait, "down")]) + stage_cpu[
                                                                    (gait, "consistent")]
    path = max(ends.values())
    print(f"critical path: {path:.1f} CPU s (" + ", ".join(f"gait {g} ends at {t:.0f}" for g, t in ends.items())
          + ")")
    for workers in (2, 8, 32):
        print(f"  {workers:>2} workers: at best {max(total / workers, path):.0f} s "
              f"(parallel efficiency at most {total / workers / max(total / workers, path):.0%})")


def joins_table(records: list[dict[str, Any]]) -> None:
    """Print, per distance, what stopping the default starts as they join a known optimum would have saved."""
    starts = [r for r in records if "joins" in r]
    total = sum(r["cpu_s"] for r in records)
    print(f"default starts at speeds where a carried basin had an optimum: {len(starts)} calls, "
          f"{sum(r['cpu_s'] for r in starts):.1f} CPU s")
    for distance in JOIN_DISTANCES:
        saved, joined, elsewhere = 0.0, 0, 0
        for r in starts:
            iterations = sum(s["iterations"] for s in r["joins"]) or 1
            for s in r["joins"]:
                k = s["first"][str(distance)]
                if k is None:
                    continue
                joined += 1
                if s["end_distance"] > distance:
                    elsewhere += 1
                saved += r["cpu_s"] * (s["iterations"] - k) / iterations
        print(f"  within {distance:g}: {joined} solves joined, {elsewhere} of them then ended farther than that; "
              f"stopping at the join saves at most {saved:.1f} CPU s ({saved / total:.1%} of all)")


def stops_table(records: list[dict[str, Any]]) -> None:
    """Print what stopping a default start would have saved and lost: feasible at iteration k and X % dearer."""
    starts = [r for r in records if r.get("trace")]
    total = sum(r["cpu_s"] for r in records)
    print("stop a default start at iteration k if it is feasible (1e-6) and X % dearer than the carried optimum:")
    print(f"{'k':>4} {'X %':>5} {'stopped':>8} {'CPU s saved':>11} {'share':>6} {'would have ended cheaper':>24}")
    for k in (5, 10, 20, 40):
        for dearer in (5.0, 20.0, 50.0):
            stopped, saved, lost = 0, 0.0, 0
            for r in starts:
                trace = r["trace"]
                if len(trace) <= k:
                    continue
                cost, violation = trace[k]
                if violation <= JOINED_FEASIBLE and cost > (1.0 + dearer / 100) * r["found_cost"]:
                    stopped += 1
                    saved += r["cpu_s"] * (len(trace) - k) / len(trace)
                    lost += int(r["status"] == "optimal" and r["cost"] < (1.0 - TIE) * r["found_cost"])
            print(f"{k:>4} {dearer:>5.0f} {stopped:>8} {saved:>11.1f} {saved / total:>6.1%} {lost:>24}")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--robot", default="table3")
    parser.add_argument("--gaits", default="1,2,3,4,5,6")
    parser.add_argument("--speeds", default="0.1:2.0:0.1")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--portfolio-every", type=int, default=PORTFOLIO_EVERY)
    parser.add_argument("--out", type=Path, help="the sweep's store (default: a temporary folder)")
    parser.add_argument("--records", type=Path, help="read these records instead of sweeping")
    parser.add_argument("--joins", action="store_true", help="also measure the default starts' joins (see above)")
    parser.add_argument("--basins", type=int, default=sweeps.BASINS,
                        help=f"optima carried from speed to speed (default {sweeps.BASINS}: the cheapest, a runner-up)")
    arguments = parser.parse_args()
    out = arguments.out or Path(tempfile.mkdtemp(prefix="study_spending_"))
    records_path = arguments.records or out / "solves.jsonl"
    if arguments.records is None:
        records_path.parent.mkdir(parents=True, exist_ok=True)
        records_path.unlink(missing_ok=True)
        Recorder(records_path, arguments.joins).install()
        sweeps.BASINS = arguments.basins
        began = time.perf_counter()
        gaits = [int(gait) for gait in arguments.gaits.split(",")]
        sweeps.sweep(arguments.robot, gaits, sweeps.parse_speeds(arguments.speeds), out, workers=arguments.workers,
                     portfolio_every=arguments.portfolio_every)
        print(f"sweep: {time.perf_counter() - began:.0f} s wall, {arguments.workers} workers, store {out}")
    records = [json.loads(line) for line in records_path.read_text().splitlines()]
    store = Store(records_path.parent)
    kept = {(r.gait, round(r.speed, 6)): (r.status, r.cost) for r in store.results()}
    for r in records:
        r["speed"] = round(r["speed"], 6)
    table(records, kept)
    if any("joins" in r for r in records):
        joins_table(records)
    if any("trace" in r for r in records):
        stops_table(records)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
