"""What the continuations in speed cost and gain: ``optimize(continuations=True)`` against the default call.

    python benchmarks/speed_continuations.py                     # the paper robots' cases of docs/performance.md
    python benchmarks/speed_continuations.py --cases DIR/icub_sagittal.urdf:4@0.87 table3:6@1.2

Each case is solved with the continuations, then by ``optimize``'s default (the first ``DEFAULT_STARTS`` starts),
one after the other in this process and each start in turn (``workers=1``), so that the two times
(``solver.time_s``) see the same machine. Prints one row per case: both costs, both times, their ratio, and each
start's grid cost and time.
"""

from __future__ import annotations

import argparse
import warnings

from biped_gaits import load_robot, optimize
from biped_gaits.errors import BipedGaitsWarning
from biped_gaits.options import DEFAULT_STARTS

CASES = ["table3:1@0.5", "table3:2@0.4", "table3:3@0.7", "table3:4@1.2", "table3:5@1.2", "table3:6@1.2",
         "table3:4@0.4", "table3:6@0.8", "phema:4@1.2", "phema:6@1.5", "rabbit:4@1.0"]


def parse(case: str) -> tuple[str, int, float]:
    """``ROBOT:GAIT@SPEED`` (ROBOT a shipped name or a URDF path) as its parts."""
    robot, _, rest = case.rpartition(":")
    gait, _, speed = rest.partition("@")
    return robot, int(gait), float(speed)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--cases", nargs="+", default=CASES, help="ROBOT:GAIT@SPEED ...")
    arguments = parser.parse_args()
    print(f"| case | continuations N² m s | default ({DEFAULT_STARTS} starts) N² m s | continuations s | default s | "
          "ratio | the starts: grid cost, s |")
    print("|---|---|---|---|---|---|---|")
    for case in arguments.cases:
        name, gait, speed = parse(case)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", BipedGaitsWarning)  # a reduced robot's warnings are the reduction's
            robot = load_robot(name)
        continuing = optimize(robot, gait, speed, continuations=True, workers=1)
        default = optimize(robot, gait, speed, workers=1)
        costs = [f"{r.cost:.2f}" if r.optimal else r.status for r in (continuing, default)]
        times = [r.solver["time_s"] for r in (continuing, default)]
        each = ", ".join(f"{a['start']} {a['cost'] or float('nan'):.1f} {a['time_s']:.1f}"
                         for a in continuing.solver["attempts"])
        print(f"| {robot.name} {gait}@{speed:g} | {costs[0]} | {costs[1]} | {times[0]:.1f} | {times[1]:.1f} | "
              f"{times[0] / times[1]:.1f} | {each} |", flush=True)


if __name__ == "__main__":
    main()
