"""The study: the six gaits of each robot over walking speed, with a report per robot, timed.

For each robot: ``biped_gaits.sweep.sweep`` over 0.1, 0.2, ... m/s (each gait until two speeds in a row fail
past an optimal one, then its largest speed refined by bisection to --resolution), with two worker
processes, into OUT/ROBOT (resumable: rerun to continue); then ``viz.report.write_report`` into
DOCS/ROBOT (REPORT.md, PNG and SVG figures). Prints each robot's time and the total.

usage: python benchmarks/study.py [--robots table3,phema,rabbit] [--out study] [--docs docs/study]
                                  [--speeds 0.1:2.5:0.1] [--workers 2] [--resolution 0.025] [--solvers optim,slsqp]
"""

import argparse
import time
from pathlib import Path

from biped_gaits.sweep import Store, parse_speeds, sweep
from viz.report import write_report

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("--robots", default="table3,phema,rabbit")
parser.add_argument("--out", type=Path, default=Path("study"), help="the sweep stores (one directory per robot)")
parser.add_argument("--docs", type=Path, default=Path("docs/study"), help="the reports (one directory per robot)")
parser.add_argument("--speeds", default="0.1:2.5:0.1")
parser.add_argument("--workers", type=int, default=2)
parser.add_argument("--resolution", type=float, default=0.025)
parser.add_argument("--solvers", default="optim,slsqp",
                    help="tried in turn at each speed and start until one ends optimal")
arguments = parser.parse_args()
total = 0.0
for robot in arguments.robots.split(","):
    began = time.perf_counter()
    results = sweep(robot, range(1, 7), parse_speeds(arguments.speeds), arguments.out / robot,
                    workers=arguments.workers, resolution=arguments.resolution,
                    solvers=tuple(arguments.solvers.split(",")))
    elapsed = time.perf_counter() - began
    total += elapsed
    report = write_report(Store(arguments.out / robot).results(), arguments.docs / robot)
    optimal = sum(r.optimal for r in results)
    print(f"{robot}: {len(results)} optimizations, {optimal} optimal, {elapsed:.0f} s -> {report}", flush=True)
print(f"study: {total:.0f} s in all")
