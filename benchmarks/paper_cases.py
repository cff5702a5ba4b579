"""Solve the paper's reference cases on table3 and print cost, duration, step, iterations and wall time.

usage: python benchmarks/paper_cases.py [--solver optim|slsqp] [--save DIR] [--workers N]
The calls are the default ones (four starts: two and the continuations in speed, side by side on two processes
where two cores are free; --workers 1: in turn); "iter" and "nfev" count the kept start's solve and its
refinement, "all nfev" every start's evaluations too, "time s" is ``solver.time_s`` (the whole call), and the last
line their median. With --save, writes each
result with 210 samples per phase (the optimization grid's 20 points are every 11th sample), as the test data
that tests/test_gaits.py re-checks from the file alone.
"""

import argparse
import statistics
from pathlib import Path

from biped_gaits.robot.paper_robots import HEADLINE_SPEEDS
from biped_gaits.solve.optimize import optimize

CASES = list(HEADLINE_SPEEDS.items())
CHECK_SAMPLES = 210

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("--solver", default="optim", choices=("optim", "slsqp"))
parser.add_argument("--save", type=Path)
parser.add_argument("--gaits", default="1,2,3,4,5,6", help="comma-separated gaits to run")
parser.add_argument("--workers", type=int, help="processes for the starts (default: optimize's)")
arguments = parser.parse_args()
print(f"{'gait':>4} {'speed':>6} {'status':>15} {'cost N²ms':>11} {'T s':>7} {'d m':>7} {'iter':>5} {'nfev':>6} "
      f"{'all nfev':>8} {'time s':>7} {'viol grid':>9} {'viol between':>12}  sub-phases s")
times = []
for gait, speed in CASES:
    if str(gait) not in arguments.gaits.split(","):
        continue
    result = optimize("table3", gait, speed, solver=arguments.solver, workers=arguments.workers,
                      **({"output_samples": CHECK_SAMPLES} if arguments.save else {}))
    s = result.solver
    every = sum(a["evaluations"] for a in s["attempts"]) + s["evaluations"] - next(
        a["evaluations"] for a in s["attempts"] if a["start"] == s["start"])
    times.append(s["time_s"])
    print(f"{gait:>4} {speed:>6} {result.status:>15} {result.cost:>11.2f} {result.duration:>7.4f} "
          f"{result.step_length:>7.4f} {s['iterations']:>5} {s['evaluations']:>6} {every:>8} {s['time_s']:>7.2f} "
          f"{result.max_violation:>9.2g} {result.violations['between_grid_points']:>12.2g}  "
          + " + ".join(f"{p['kind']} {p['duration']:.4f}" for p in result.phases), flush=True)
    if arguments.save:
        result.save(arguments.save / f"table3_gait{gait}_{speed:g}.json")
print(f"median wall time of the whole call: {statistics.median(times):.2f} s")
