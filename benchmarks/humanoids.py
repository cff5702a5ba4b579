"""The humanoids of example-robot-data, reduced by `biped-gaits reduce`, walking: the table of docs/your_own_biped.md.

usage: python benchmarks/humanoids.py [--robots talos,romeo,...] [--gaits 1,2,...] [--out DIR] [--workers N]

Each robot is reduced with no option but what it needs (simple_humanoid has no foot geometry: --sole), then
the six gaits are optimized at two speeds, 0.25 and 0.4 √(g·leg) rounded to 0.01 m/s (leg: the hip-to-sole
height of the straight leg), with optimize's default starts. Every optimal result is re-checked as
`biped-gaits check --samples 200` does (the motion recomputed with 200 samples per phase, the physics and every
constraint on those samples); a case that is not optimal shows its status message as it comes. Prints one
markdown row per case as it ends, then the count of optimal cases and the total wall time.
"""

import argparse
import math
import tempfile
import time
import warnings
from pathlib import Path

from biped_gaits import load_robot
from biped_gaits.audit.verify import check_result
from biped_gaits.errors import BipedGaitsWarning
from biped_gaits.reduction.pipeline import reduce
from biped_gaits.solve.optimize import optimize

ROBOTS = {"talos": ("talos_full_v2_box", {}), "romeo": ("romeo", {}), "icub": ("icub", {}), "g1": ("g1", {}),
          "alexander": ("alexander", {}),
          "simple_humanoid": ("simple_humanoid", {"sole": (-0.05, 0.15, 0.08)})}
"""Name in the table: (SOURCE, the options of reduce); simple_humanoid's sole: heel 5 cm behind the ankle, toe 15
cm ahead, ankle 8 cm above the sole (it has no foot geometry; these are a human foot's proportions)."""
SPEEDS = (0.25, 0.4)
"""Speeds in units of √(g·leg), the Froude-scaled walking speed."""
CHECK_SAMPLES = 200

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("--robots", default=",".join(ROBOTS), help="comma-separated names of ROBOTS")
parser.add_argument("--gaits", default="1,2,3,4,5,6", help="comma-separated gaits")
parser.add_argument("--out", type=Path, help="keep the reduced robots in this folder (default: a temporary one)")
parser.add_argument("--workers", type=int, help="processes for the starts (default: optimize's)")
arguments = parser.parse_args()

gaits = [int(g) for g in arguments.gaits.split(",")]
folder = arguments.out or Path(tempfile.mkdtemp(prefix="humanoids-"))
print("| robot | mass kg | leg m | gait | speed m/s | status | cost N² m s | step m | half step s | time s | "
      f"check --samples {CHECK_SAMPLES} |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
optimal = cases = 0
begin = time.perf_counter()
for name in arguments.robots.split(","):
    source, options = ROBOTS[name]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", BipedGaitsWarning)  # the reduction's own warnings are in its docs
        reduction = reduce(source, folder, **options)
        robot = load_robot(reduction.files[0])
    for fraction in SPEEDS:
        speed = round(fraction * math.sqrt(robot.gravity * robot.leg_length), 2)
        for gait in gaits:
            result = optimize(robot, gait, speed, workers=arguments.workers)
            cases += 1
            if result.optimal:
                optimal += 1
                check = check_result(result.resampled(CHECK_SAMPLES), robot)
                verdict = "consistent" if check.ok and not check.exceeded() else f"FAILS: {check}".replace("\n", "; ")
                figures = f"{result.cost:.1f} | {result.step_length:.3f} | {result.duration:.3f}"
            else:
                verdict = result.message.replace("|", "/")
                figures = "| |"
            print(f"| {name} | {robot.mass:.2f} | {robot.leg_length:.3f} | {gait} | {speed:.2f} | {result.status} | "
                  f"{figures} | {result.solver['time_s']:.1f} | {verdict} |", flush=True)
print(f"\n{optimal} of {cases} cases optimal; {time.perf_counter() - begin:.0f} s in all; reduced robots in {folder}")
