"""The largest walking speed each gait reaches on a robot (bisection on feasibility, by continuation).

Starts from the reference results in tests/data (table3) or from an optimization at --start-speed, then
steps the speed up by --increment with each solve warm-started from the last optimal one, and bisects
between the last optimal and the first non-optimal speed down to --resolution.

usage: python benchmarks/max_speed.py [--robot table3] [--gaits 1,2,3,4,5,6] [--workers 2] [--solvers optim,slsqp]
"""

import argparse
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from biped_gaits.solve.optimize import optimize
from biped_gaits.solve.result import GaitResult
from biped_gaits.study.sweeps import max_speed

REFERENCE = Path(__file__).resolve().parents[1] / "tests" / "data"


def one_gait(job):
    robot, gait, arguments = job
    began = time.perf_counter()
    files = sorted(REFERENCE.glob(f"{robot}_gait{gait}_*.json"))
    if files:
        start = GaitResult.load(files[0])
    else:
        start = optimize(robot, gait, arguments.start_speed, solver=arguments.solvers.split(",")[0])
    if not start.optimal:
        return gait, None, None, time.perf_counter() - began
    speed, result = max_speed(robot, gait, start, increment=arguments.increment, resolution=arguments.resolution,
                              solvers=tuple(arguments.solvers.split(",")), output_samples=5)
    return gait, speed, result, time.perf_counter() - began


parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("--robot", default="table3")
parser.add_argument("--gaits", default="1,2,3,4,5,6")
parser.add_argument("--workers", type=int, default=2)
parser.add_argument("--solvers", default="optim,slsqp", help="solvers tried in turn at each speed")
parser.add_argument("--increment", type=float, default=0.2)
parser.add_argument("--resolution", type=float, default=0.025)
parser.add_argument("--start-speed", type=float, default=0.5)
arguments = parser.parse_args()
jobs = [(arguments.robot, int(g), arguments) for g in arguments.gaits.split(",")]
print(f"{'gait':>4} {'max speed m/s':>14} {'cost there N²ms':>16} {'step m':>7} {'T s':>6} {'time s':>7}", flush=True)
with ProcessPoolExecutor(max_workers=arguments.workers) as pool:
    for gait, speed, result, elapsed in pool.map(one_gait, jobs):
        if speed is None:
            print(f"{gait:>4} {'no optimal start':>14} {'':>16} {'':>7} {'':>6} {elapsed:>7.0f}", flush=True)
        else:
            print(f"{gait:>4} {speed:>14.3f} {result.cost:>16.1f} {result.step_length:>7.3f} {result.duration:>6.3f} "
                  f"{elapsed:>7.0f}", flush=True)
