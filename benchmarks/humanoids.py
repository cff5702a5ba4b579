"""The humanoids of example-robot-data, reduced by `biped-gaits reduce`, walking: the table of docs/your_own_biped.md.

usage: python benchmarks/humanoids.py [--robots talos,romeo,...] [--gaits 1,2,...] [--speeds 0.25,0.4]
                                     [--trust] [--out DIR] [--workers N]

Each robot is reduced with no option but what it needs (simple_humanoid has no foot geometry: --sole), then
the six gaits are optimized at two speeds, 0.25 and 0.4 √(g·leg) rounded to 0.01 m/s (leg: the hip-to-sole
height of the straight leg), with optimize's default starts. Every optimal result is re-checked as
`biped-gaits check --samples 200` does (the motion recomputed with 200 samples per phase, the physics and every
constraint on those samples); a case that is not optimal shows its status message as it comes. Prints one
markdown row per case as it ends, then the count of optimal cases and the total wall time.

With --trust, each case is also solved from other starts, to know how far the default is from the best known
optimum on robots it was not tuned to: with the continuations in speed (``continuations=True``: the gait solved at
0.8 and 1.2 times the speed first), with ``starts=4``, and by continuation from each
neighbouring speed (−0.1, −0.05, +0.05, +0.1 m/s: the neighbour solved by default, then the case re-solved from
its parameters). A second table gives every case's costs, the best, the default's cost over the best, and the
time of the default call beside the call with the continuations (``solver.time_s``, the same process, one after the
other); the last line counts the cases where the default is more than 0.5 % dearer than the best, or not optimal
where another start found an optimum. About 15 solves a case: hours for the six robots.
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
SPEEDS = "0.25,0.4"
"""Speeds in units of √(g·leg), the Froude-scaled walking speed."""
CHECK_SAMPLES = 200
NEIGHBOURS = (-0.1, -0.05, 0.05, 0.1)
"""The speed offsets (m/s) of the neighbours that --trust continues from."""
MORE_STARTS = 4
"""The number of starts of --trust's third solve: the first four of ``ordered``, without the continuations."""
DEARER = 1.005
"""A default cost above this many times the best known counts as a miss."""


def trust_row(name: str, robot, gait: int, speed: float, default, solved: dict) -> tuple[str, bool]:
    """The markdown row of one case's costs from other starts, and whether the default misses the best known.

    ``solved`` caches the default solves by (gait, speed), so that a neighbour is solved once.
    """
    def by_default(at: float):
        if (gait, at) not in solved:
            solved[gait, at] = optimize(robot, gait, at, workers=arguments.workers)
        return solved[gait, at]

    def cost(result) -> float:
        return result.cost if result is not None and result.optimal else math.inf

    continuing = optimize(robot, gait, speed, continuations=True, workers=arguments.workers)
    more = optimize(robot, gait, speed, starts=MORE_STARTS, workers=arguments.workers)
    continued = []
    for offset in NEIGHBOURS:
        at = round(speed + offset, 2)
        neighbour = by_default(at) if at > 0 else None
        start = None if neighbour is None else neighbour.parameters
        continued.append(None if start is None else optimize(robot, gait, speed, start=start,
                                                             workers=arguments.workers))
    solves = (default, continuing, more, *continued)
    best = min(cost(r) for r in solves)
    ratio = cost(default) / best if math.isfinite(best) else math.nan
    miss = math.isfinite(best) and not ratio <= DEARER
    cells = " | ".join(f"{cost(r):.1f}" if math.isfinite(cost(r)) else (r.status if r else "—") for r in solves)
    return (f"| {name} | {gait} | {speed:.2f} | {cells} | {best:.1f} | {ratio:.4f} | "
            f"{default.solver['time_s']:.1f} | {continuing.solver['time_s']:.1f} |"), miss

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("--robots", default=",".join(ROBOTS), help="comma-separated names of ROBOTS")
parser.add_argument("--gaits", default="1,2,3,4,5,6", help="comma-separated gaits")
parser.add_argument("--speeds", default=SPEEDS, help="comma-separated speeds in units of √(g·leg)")
parser.add_argument("--trust", action="store_true", help="also solve each case from other starts (see above)")
parser.add_argument("--out", type=Path, help="keep the reduced robots in this folder (default: a temporary one)")
parser.add_argument("--workers", type=int, help="processes for the starts (default: optimize's)")
arguments = parser.parse_args()

gaits = [int(g) for g in arguments.gaits.split(",")]
folder = arguments.out or Path(tempfile.mkdtemp(prefix="humanoids-"))
print("| robot | mass kg | leg m | gait | speed m/s | status | cost N² m s | step m | half step s | time s | "
      f"check --samples {CHECK_SAMPLES} |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
optimal = cases = misses = 0
trust_rows = []
begin = time.perf_counter()
for name in arguments.robots.split(","):
    source, options = ROBOTS[name]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", BipedGaitsWarning)  # the reduction's own warnings are in its docs
        reduction = reduce(source, folder, **options)
        robot = load_robot(reduction.files[0])
    solved: dict = {}
    for fraction in (float(s) for s in arguments.speeds.split(",")):
        speed = round(fraction * math.sqrt(robot.gravity * robot.leg_length), 2)
        for gait in gaits:
            result = solved.get((gait, speed)) or optimize(robot, gait, speed, workers=arguments.workers)
            solved[gait, speed] = result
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
            if arguments.trust:
                row, miss = trust_row(name, robot, gait, speed, result, solved)
                trust_rows.append(row)
                misses += miss
                print(f"trust: {row}", flush=True)
print(f"\n{optimal} of {cases} cases optimal; {time.perf_counter() - begin:.0f} s in all; reduced robots in {folder}")
if arguments.trust:
    offsets = " | ".join(f"from {o:+.2f}" for o in NEIGHBOURS)
    print(f"\n| robot | gait | speed m/s | default | continuations | starts={MORE_STARTS} | {offsets} | "
          f"best | default / best | default s | continuations s |")
    print("|---|---|---|---|---|---|" + "---|" * len(NEIGHBOURS) + "---|---|---|---|")
    print("\n".join(trust_rows))
    print(f"\n{misses} of {cases} cases: the default more than {100 * (DEARER - 1):.1f} % dearer than the best known, "
          "or not optimal where another start found an optimum")
