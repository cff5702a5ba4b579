"""The constraint refinement, before and after: violations on the dense check grid, cost, rounds, rows, time.

usage: python benchmarks/refinement.py [--cases headline|all]

For each (robot, gait, speed), two solves back to back from the kinematic start: with
``GaitOptions(refinement_rounds=0)`` (the solve on the optimizer's 20 points per phase, then the dense check
only: "before") and with the default rounds ("after"). Printed per case: each status; the largest violation
on the dense check grid (200 instants per phase, the same motion the optimizer saw) of every inequality but
the clearance, in units of its limit (``constraints``), and the clearance's dip under its sinusoid in mm; the
cost change; the refinement rounds and the inequality rows they added; and the time ratio after / before
(``solver.time_s``, the whole call). Targets (issue 16): ≤ 1e-4 of each limit, ≤ 0.01 mm, ≤ 1.5× the time.
"""

import argparse

import numpy as np

from biped_gaits.options import GaitOptions
from biped_gaits.robot.biped import load_robot
from biped_gaits.solve.optimize import optimize
from biped_gaits.solve.problem import GaitProblem
from biped_gaits.solve.refinement import dense_check
from biped_gaits.solve.result import GaitResult

HEADLINE = [("table3", 1, 0.5), ("table3", 2, 0.4), ("table3", 3, 0.7), ("table3", 4, 1.2), ("table3", 5, 1.2),
            ("table3", 6, 1.2)]
MORE = [("table3", 1, 0.3), ("table3", 3, 1.0), ("table3", 5, 0.8), ("table3", 6, 1.5),
        ("phema", 1, 0.4), ("phema", 2, 0.8), ("phema", 4, 1.4), ("phema", 6, 1.0),
        ("rabbit", 1, 0.5), ("rabbit", 3, 1.2), ("rabbit", 5, 1.0), ("rabbit", 6, 1.6)]
"""Low, middle and high speeds of the three robots (below each gait's largest speed in docs/study)."""


def dense_figures(result: GaitResult) -> tuple[float, float]:
    """Largest dense-grid violation of the inequalities but the clearance (scaled: units of each limit), and
    the clearance's largest dip under its sinusoid, mm (0 where none)."""
    robot = load_robot(result.robot["name"])
    problem = GaitProblem(robot, result.gait, result.speed, result.gait_options())
    step = dense_check(problem, problem.scaled(np.asarray(result.parameters)))
    values, names = step.inequalities(), step.inequality_names()
    clearance = np.array(["clearance" in name for name in names])
    dip = max(float(np.max(values[clearance], initial=0.0)), 0.0) * problem.options.clearance * 1e3
    return max(float(np.max(values[~clearance])), 0.0) + 0.0, dip  # + 0.0: no -0.0


parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("--cases", choices=("headline", "all"), default="all")
arguments = parser.parse_args()
print(f"{'robot':>6} {'gait':>4} {'speed':>5} | {'before':>9} {'limit':>8} {'dip mm':>7} | {'after':>9} {'limit':>8} "
      f"{'dip mm':>7} | {'cost before':>11} {'change %':>8} {'rounds':>6} {'rows':>5} {'time s':>6} {'ratio':>5}")
for name, gait, speed in HEADLINE + (MORE if arguments.cases == "all" else []):
    before = optimize(name, gait, speed, options=GaitOptions(refinement_rounds=0))
    after = optimize(name, gait, speed)
    (limit_before, dip_before), (limit_after, dip_after) = dense_figures(before), dense_figures(after)
    refinement = after.solver["refinement"]
    print(f"{name:>6} {gait:>4} {speed:>5} | {before.status[:9]:>9} {limit_before:8.1e} {dip_before:7.3f} | "
          f"{after.status[:9]:>9} {limit_after:8.1e} {dip_after:7.3f} | {before.cost:11.1f} "
          f"{100 * (after.cost / before.cost - 1):8.2f} {refinement['rounds']:>6} {refinement['rows_added']:>5} "
          f"{after.solver['time_s']:6.2f} {after.solver['time_s'] / before.solver['time_s']:5.2f}", flush=True)
