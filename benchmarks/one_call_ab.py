"""The half step in one call of the core against what the NLP read before it: the six headline calls' CPU time.

    python benchmarks/one_call_ab.py --pairs 3

Each pair runs two processes in turn: one as the package is (``GaitProblem`` reads each point from the core's one
call, ``CompiledHalfStep``), one with the one call switched off, so that the problem reads ``half_step``, the
orchestration in Python over the core's phase calls, and assembles the NLP's arrays with ``HalfStep``'s methods (as
before the one call; the phases, the solver and everything else the same). Each process solves the six headline
cases of table3 with ``optimize``'s default starts in turn (``workers=1``), after one call outside the figure, and
prints its CPU seconds per case and the costs. Prints, per case, the median CPU over the pairs of each and their
ratio: alternated in one session, the ratio is the figure, whatever the machine's load.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time

from biped_gaits.robot.paper_robots import HEADLINE_SPEEDS

MODES = ("one_call", "phases")


def child(mode: str) -> None:
    """Print a JSON line: per case, the CPU seconds and the cost with ``mode``."""
    from threadpoolctl import threadpool_limits

    from biped_gaits import load_robot, optimize
    from biped_gaits.motion import gaits

    if mode == "phases":
        gaits.CompiledHalfStep.__call__ = lambda self, x, tangents=None: None  # type: ignore[method-assign]
    robot = load_robot("table3")
    out = {}
    with threadpool_limits(limits=1, user_api="blas"):
        optimize(robot, 1, HEADLINE_SPEEDS[1], workers=1)  # imports and first calls outside the figure
        for gait, speed in sorted(HEADLINE_SPEEDS.items()):
            began = time.process_time()
            result = optimize(robot, gait, speed, workers=1)
            out[gait] = (time.process_time() - began, result.cost)
    print(json.dumps(out))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--pairs", type=int, default=3, help="alternated pairs of processes")
    parser.add_argument("--child", choices=MODES, help=argparse.SUPPRESS)
    arguments = parser.parse_args()
    if arguments.child:
        child(arguments.child)
        return 0
    runs: dict[str, list[dict[str, list[float]]]] = {mode: [] for mode in MODES}
    for _ in range(arguments.pairs):
        for mode in MODES:
            line = subprocess.run([sys.executable, __file__, "--child", mode], check=True, capture_output=True,
                                  text=True).stdout.strip().splitlines()[-1]
            runs[mode].append(json.loads(line))
    print(f"{'gait':>4} {'one call s':>10} {'phases s':>9} {'ratio':>6} {'cost, one call':>15} {'cost, phases':>13}")
    for gait in sorted(HEADLINE_SPEEDS):
        key = str(gait)
        one, phases = (statistics.median(run[key][0] for run in runs[mode]) for mode in MODES)
        print(f"{gait:4d} {one:10.3f} {phases:9.3f} {one / phases:6.2f} {runs['one_call'][0][key][1]:15.4f}"
              f" {runs['phases'][0][key][1]:13.4f}")
    totals = {mode: statistics.median(sum(v[0] for v in run.values()) for run in runs[mode]) for mode in MODES}
    print(f"all six: {totals['one_call']:.2f} s against {totals['phases']:.2f} s, ratio "
          f"{totals['one_call'] / totals['phases']:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
