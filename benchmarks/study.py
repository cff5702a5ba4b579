"""The study: the six gaits of each robot over walking speed, with a report per robot, timed.

``biped_gaits.study.sweeps.sweep_robots`` over 0.1, 0.2, ... m/s for every robot in one pool of worker processes (each
gait until a certified infeasible speed or two failed speeds in a row past an optimal one, the consistency pass,
then its largest speed refined by bisection to --resolution), into OUT/ROBOT (resumable: rerun to continue);
then ``viz.report.write_report`` into DOCS/ROBOT (REPORT.md, PNG and SVG figures) with the store's index.json
beside it; then the explorer page of the three sweeps (``viz.explorer``): DOCS/index.html when it is at most
DOCS_PAGE_LIMIT, else OUT/study.html (commit its screenshot instead). Prints the time, each robot's counts and the
page.

usage: python benchmarks/study.py [--robots table3,phema,rabbit] [--out study] [--docs docs/study]
                                  [--speeds 0.1:2.5:0.1] [--workers 2] [--resolution 0.025] [--solvers optim]
                                  [--portfolio-every K]
"""

import argparse
import shutil
import time
from pathlib import Path

from biped_gaits.viz.explorer import explorer_page, read_sweeps
from biped_gaits.viz.report import write_report

from biped_gaits.files import write_atomically
from biped_gaits.options import PORTFOLIO_EVERY
from biped_gaits.study.store import Store
from biped_gaits.study.sweeps import parse_speeds, sweep_robots

DOCS_PAGE_LIMIT = 5e6
"""Bytes: the largest explorer page committed as docs/study/index.html."""

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("--robots", default="table3,phema,rabbit")
parser.add_argument("--out", type=Path, default=Path("study"), help="the sweep stores (one directory per robot)")
parser.add_argument("--docs", type=Path, default=Path("docs/study"), help="the reports (one directory per robot)")
parser.add_argument("--speeds", default="0.1:2.5:0.1")
parser.add_argument("--workers", type=int, default=2)
parser.add_argument("--resolution", type=float, default=0.025)
parser.add_argument("--portfolio-every", type=int, default=PORTFOLIO_EVERY,
                    help="the default starts at every K-th speed from the anchor (1: every speed, the slow settings)")
parser.add_argument("--solvers", default="optim",
                    help="tried in turn at each speed and start until one ends optimal "
                         "(optim,slsqp: SciPy's SLSQP where optim fails)")
arguments = parser.parse_args()
began = time.perf_counter()
robots = arguments.robots.split(",")
swept = sweep_robots({robot: arguments.out / robot for robot in robots}, range(1, 7), parse_speeds(arguments.speeds),
                     workers=arguments.workers, resolution=arguments.resolution,
                     solvers=tuple(arguments.solvers.split(",")), portfolio_every=arguments.portfolio_every)
elapsed = time.perf_counter() - began
for robot in robots:
    results = swept[robot]
    report = write_report(Store(arguments.out / robot).results(), arguments.docs / robot)
    shutil.copyfile(arguments.out / robot / "index.json", arguments.docs / robot / "index.json")
    optimal = sum(r.optimal for r in results)
    print(f"{robot}: {len(results)} optimizations, {optimal} optimal -> {report}", flush=True)
print(f"study: {elapsed:.0f} s in all ({elapsed / 60:.1f} min, {arguments.workers} workers)")
# The page's `biped-gaits play` commands name the result files relative to the page's folder.
results, notes = read_sweeps(arguments.out / robot for robot in robots)
page = explorer_page(results, notes, base=arguments.docs)
target = arguments.docs / "index.html" if len(page.encode()) <= DOCS_PAGE_LIMIT else arguments.out / "study.html"
if target.parent != arguments.docs:
    page = explorer_page(results, notes, base=target.parent)
write_atomically(target, page)
print(f"explorer page {target} ({target.stat().st_size / 1e6:.1f} MB){'; left out: ' if notes else ''}"
      + "; ".join(notes))
