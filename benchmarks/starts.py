"""Which start finds the best optimum, and does the default portfolio reach it?

For each case, every start of ``biped_gaits.solve.starts.PORTFOLIO`` alone, continuation from the best optimum at
``v - 0.1`` and at ``v + 0.3`` (each found by the default portfolio there), and the default ``optimize`` call.
The best cost any of them reaches is the reference; the default must come within 1 % of it.

    python benchmarks/starts.py                      # the six headline cases of table3 and 12 more
    python benchmarks/starts.py --cases table3:4@0.4 rabbit:4@1.0 --out starts.json

Prints one row per case and writes every attempt to ``--out`` (JSON).
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from biped_gaits import load_robot, optimize
from biped_gaits.solve.problem import GaitProblem
from biped_gaits.solve.starts import PORTFOLIO, applicable

HEADLINE = ["table3:1@0.5", "table3:2@0.4", "table3:3@0.7", "table3:4@1.2", "table3:5@1.2", "table3:6@1.2"]
MORE = ["table3:1@0.3", "table3:4@0.4", "table3:6@0.8", "table3:5@1.5",
        "phema:1@0.5", "phema:3@0.8", "phema:4@1.2", "phema:6@1.5",
        "rabbit:2@0.4", "rabbit:4@1.0", "rabbit:5@1.4", "rabbit:6@1.8"]
NEIGHBOURS = (-0.1, 0.3)
"""Continuation: the speeds, relative to the case's, whose default optimum is a start."""


def parse(case: str) -> tuple[str, int, float]:
    robot, _, rest = case.partition(":")
    gait, _, speed = rest.partition("@")
    return robot, int(gait), float(speed)


def timed(**call) -> tuple[dict, float]:
    began = time.perf_counter()
    result = optimize(**call)
    return {"status": result.status, "cost": result.cost, "grid_cost": result.solver["grid_cost"],
            "parameters": result.parameters, "solver": result.solver}, time.perf_counter() - began


def study(case: str) -> dict:
    robot_name, gait, speed = parse(case)
    robot = load_robot(robot_name)
    problem = GaitProblem(robot, gait, speed)
    rows: dict[str, dict] = {}
    for name in PORTFOLIO:
        if applicable(problem, name):
            rows[name], rows[name]["wall_s"] = timed(robot=robot, gait=gait, speed=speed, starts=[name])
    for offset in NEIGHBOURS:
        neighbour = round(speed + offset, 3)
        if neighbour <= 0:
            continue
        other, _ = timed(robot=robot, gait=gait, speed=neighbour)
        if other["status"] == "optimal":
            label = f"from {neighbour:g}"
            rows[label], rows[label]["wall_s"] = timed(robot=robot, gait=gait, speed=speed,
                                                       start=np.array(other["parameters"]))
    default, wall = timed(robot=robot, gait=gait, speed=speed)
    default["wall_s"] = wall
    optimal = [r["grid_cost"] for r in [*rows.values(), default] if r["status"] == "optimal"]
    best = min(optimal) if optimal else float("nan")
    return {"case": case, "rows": rows, "default": default, "best": best}


def _cost(row: dict) -> str:
    """An attempt's grid cost and, when not optimal, its status; an infeasible point's cost is no figure (–)."""
    if row["status"] == "optimal":
        return f"{row['grid_cost']:.0f}"
    return f"{'–' if row['status'] == 'infeasible' else format(row['grid_cost'], '.0f')} ({row['status']})"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--cases", nargs="+", default=HEADLINE + MORE, help="ROBOT:GAIT@SPEED ...")
    parser.add_argument("--out", help="write every attempt here (JSON)")
    arguments = parser.parse_args()
    reports = []
    print(f"{'case':>16} {'best':>9} {'default':>9} {'status':>10} {'within 1%':>9} {'wall s':>7}  each start: cost")
    for case in arguments.cases:
        report = study(case)
        reports.append(report)
        default, best = report["default"], report["best"]
        within = default["status"] == "optimal" and default["grid_cost"] <= 1.01 * best
        each = ", ".join(f"{k} {_cost(r)}" for k, r in report["rows"].items())
        print(f"{case:>16} {best:9.1f} {default['grid_cost']:9.1f} {default['status']:>10} {within!s:>9} "
              f"{default['wall_s']:7.2f}  {each}", flush=True)
        if arguments.out:
            with open(arguments.out, "w") as stream:
                json.dump([{k: v for k, v in r.items()} for r in reports], stream, default=float)


if __name__ == "__main__":
    main()
