"""A sweep is never dearer than ``optimize``: at each of its speeds, the sweep's cost against ``optimize``'s default.

Runs the README's example, ``sweep("table3", gaits=[1, 4], speeds=[0.4, 0.8, 1.2])``, and the CLI example of
issue 26, ``biped-gaits sweep --gaits 1 --speeds 0.4:1.0:0.2``, each into a scratch folder with the sweep's
defaults (the default starts at every speed, ``--portfolio-every 1``), then ``optimize`` with its defaults at
every (gait, speed) of the grid. Prints both costs, their ratio and the wall times; exit 1 when a sweep's result
is dearer than ``optimize``'s by more than ``SAME_OPTIMUM`` or is not optimal where ``optimize``'s is.

usage: python benchmarks/sweep_vs_optimize.py [--workers 2] [--portfolio-every 1]
"""

import argparse
import sys
import tempfile
import time
from pathlib import Path

from biped_gaits import optimize, sweep
from biped_gaits.study.sweeps import parse_speeds

CASES = {
    'README: sweep("table3", gaits=[1, 4], speeds=[0.4, 0.8, 1.2])': ([1, 4], [0.4, 0.8, 1.2]),
    "CLI: biped-gaits sweep --gaits 1 --speeds 0.4:1.0:0.2": ([1], parse_speeds("0.4:1.0:0.2")),
}
"""Label: (gaits, speeds), on table3."""
SAME_OPTIMUM = 1e-5
"""Relative cost difference below which two optimal results are the same optimum (solver tolerance 1e-8)."""


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--workers", type=int, default=2, help="the sweep's worker processes")
    parser.add_argument("--portfolio-every", type=int, default=None,
                        help="the sweep's --portfolio-every (default: the sweep's own default)")
    arguments = parser.parse_args()
    extra = {} if arguments.portfolio_every is None else {"portfolio_every": arguments.portfolio_every}
    dearer = []
    for label, (gaits, speeds) in CASES.items():
        with tempfile.TemporaryDirectory() as folder:
            began = time.perf_counter()
            results = sweep("table3", gaits=gaits, speeds=speeds, directory=Path(folder), workers=arguments.workers,
                            progress=False, **extra)
            swept = time.perf_counter() - began
        print(f"{label}: {swept:.0f} s with {arguments.workers} workers")
        print(f"{'gait':>4} {'m/s':>5} {'sweep N² m s':>14} {'optimize':>10} {'ratio':>8}  verdict")
        by_case = {(r.gait, r.speed): r for r in results}
        began = time.perf_counter()
        for gait in gaits:
            for speed in speeds:
                alone = optimize("table3", gait=gait, speed=speed)
                ours = by_case.get((gait, speed))
                cost = f"{ours.cost:.6g}" if ours and ours.optimal else (ours.status if ours else "absent")
                ratio = ours.cost / alone.cost if ours and ours.optimal and alone.optimal else float("nan")
                worse = alone.optimal and (ours is None or not ours.optimal or ratio > 1.0 + SAME_OPTIMUM)
                verdict = "DEARER" if worse else "ok"
                if worse:
                    dearer.append(f"{label}: gait {gait} at {speed:g} m/s")
                alone_cost = f"{alone.cost:.6g}" if alone.optimal else alone.status
                print(f"{gait:4d} {speed:5.2f} {cost:>14} {alone_cost:>10} {ratio:8.5f}  {verdict}")
        print(f"optimize at every (gait, speed): {time.perf_counter() - began:.0f} s\n")
    print("dearer: " + ("; ".join(dearer) if dearer else "none"))
    return 1 if dearer else 0


if __name__ == "__main__":
    sys.exit(main())
