"""How long a toe rotation to embed in the flat-foot optimum (``biped_gaits.solve.starts.EMBEDDED_ROTATIONS``).

For each case, the flat-foot gait's optimum at the same speed (``optimize(..., starts=["homotopy"])``) gets a
toe rotation of each (duration s, end pitch rad) in turn, and the toe gait is solved from there
(``optimize(..., start=...)``); prints whether the start has a time law, the iterations of that solve, its
status and cost.

    python benchmarks/embedding.py
    python benchmarks/embedding.py --cases 4@1.2 6@0.4 --rotations 0.003:1e-4 0.01:1e-3
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from biped_gaits import GaitProblem, load_robot, optimize
from biped_gaits.solve.starts import FLAT_FOOT_GAIT, embedded_rotation


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--robot", default="table3")
    parser.add_argument("--cases", nargs="+", default=["4@1.2", "5@1.2", "6@1.2", "4@0.6", "4@0.3", "5@0.3", "6@0.4"],
                        help="GAIT@SPEED")
    parser.add_argument("--rotations", nargs="+", default=["0.003:1e-4", "0.01:1e-3", "0.03:1e-2"],
                        help="DURATION:PITCH (s, rad)")
    arguments = parser.parse_args()
    robot = load_robot(arguments.robot)
    rotations = [tuple(float(v) for v in text.split(":")) for text in arguments.rotations]
    print(f"{'case':>7} {'rotation':>14} {'time law':>8} {'iterations':>10} {'status':>15} {'cost':>9}")
    for case in arguments.cases:
        gait, speed = int(case.split("@")[0]), float(case.split("@")[1])
        flat = np.asarray(optimize(robot, FLAT_FOOT_GAIT[gait], speed, starts=["homotopy"]).parameters)
        problem = GaitProblem(robot, gait, speed)
        for duration, pitch in rotations:
            start = embedded_rotation(problem, flat, duration, pitch)
            regular = problem.evaluate(problem.scaled(start)).regular
            result = optimize(robot, gait, speed, start=start)
            iterations = result.solver["attempts"][0]["iterations"]
            print(f"{case:>7} {f'{duration:g} s {pitch:g}':>14} {regular!s:>8} {iterations:>10} "
                  f"{result.status:>15} {result.cost:>9.1f}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
