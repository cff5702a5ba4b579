"""Exact derivatives against finite differences, optim against SciPy's SLSQP, on the paper's six cases.

For each case (table3: gait 1 at 0.5 m/s, gait 2 at 0.4, gait 3 at 0.7, gaits 4, 5, 6 at 1.2) and each method
— optim or SLSQP, with exact derivatives (chained from Pinocchio's analytic ones) or finite
differences — the same problem from the same kinematic start: status, time to the end of the solve,
iterations, function evaluations, cost and largest violation on the grid; then the ratio of each method's
time to that of optim with exact derivatives. With ``--sweep``, the time of a sweep over the given gaits
(0.1 m/s steps up to ``--top``) with two workers.

usage: python benchmarks/derivatives_vs_slsqp.py [--gaits 1,2] [--methods optim-exact,slsqp-exact,optim-fd,slsqp-fd]
                                                 [--sweep [--top 2.0] [--store DIR]]
"""

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

from biped_gaits.robot.paper_robots import HEADLINE_SPEEDS
from biped_gaits.solve.optimize import optimize
from biped_gaits.study.sweeps import sweep

CASES = HEADLINE_SPEEDS
METHODS = {"optim-exact": ("optim", "exact"), "slsqp-exact": ("slsqp", "exact"),
           "optim-fd": ("optim", "finite_differences"), "slsqp-fd": ("slsqp", "finite_differences")}

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("--gaits", default="1,2,3,4,5,6")
parser.add_argument("--methods", default=",".join(METHODS), help="comma-separated; empty for none")
parser.add_argument("--sweep", action="store_true", help="also time a sweep of --gaits with two workers")
parser.add_argument("--top", type=float, default=2.0, help="largest speed of the sweep, m/s")
parser.add_argument("--store", type=Path, help="keep the sweep's results in this new directory (a temporary one "
                                               "by default)")
arguments = parser.parse_args()
methods = [m for m in arguments.methods.split(",") if m]
print(f"{'gait':>4} {'v':>4} {'method':>12} {'status':>15} {'time s':>7} {'iter':>5} {'nfev':>5} {'cost N²ms':>10} "
      f"{'viol':>8} {'time / optim-exact':>18}", flush=True)
for gait in (int(g) for g in arguments.gaits.split(",")):
    speed, reference = CASES[gait], None
    for name in methods:
        solver, derivatives = METHODS[name]
        began = time.perf_counter()
        result = optimize("table3", gait, speed, solver=solver, derivatives=derivatives)
        elapsed = time.perf_counter() - began
        if name == "optim-exact":
            reference = elapsed
        ratio = f"{elapsed / reference:.2f}" if reference else ""
        print(f"{gait:>4} {speed:>4} {name:>12} {result.status:>15} {elapsed:>7.2f} {result.solver['iterations']:>5} "
              f"{result.solver['evaluations']:>5} {result.cost:>10.1f} {result.max_violation:>8.1e} {ratio:>18}",
              flush=True)
if arguments.sweep:
    gaits = [int(g) for g in arguments.gaits.split(",")]
    speeds = [round(v, 10) for v in np.arange(0.1, arguments.top + 1e-9, 0.1)]
    if arguments.store is not None and arguments.store.exists() and any(arguments.store.iterdir()):
        parser.error(f"--store {arguments.store} is not empty: a sweep would resume from it")
    with tempfile.TemporaryDirectory() as scratch:
        began = time.perf_counter()
        results = sweep("table3", gaits, speeds, arguments.store or Path(scratch), workers=2)
        elapsed = time.perf_counter() - began
    optimal = sum(r.optimal for r in results)
    print(f"sweep of gaits {gaits} over {len(speeds)} speeds (0.1..{arguments.top:g} m/s), two workers: "
          f"{elapsed:.1f} s, {optimal} of {len(results)} optimal")
