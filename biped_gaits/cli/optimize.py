"""``biped-gaits optimize``: one gait at one speed, its result file, figures and page."""

from __future__ import annotations

import argparse
import sys

from ..optimize import optimize
from .common import EXIT_NOT_OPTIMAL, Commands, add_problem_options, problem_options, progress


def add(commands: Commands) -> None:
    """Register the command and its options."""
    command = commands.add_parser(
        "optimize", help="optimize one gait at one speed and write its result file",
        description="Optimize the cyclic gait GAIT of ROBOT at SPEED; write the result file (DESIGN.md section 4).",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    add_problem_options(command)
    command.add_argument("--gait", type=int, default=6, help="gait of Table 1 (1..6)")
    command.add_argument("--speed", type=float, default=1.2, help="walking speed d/T, m/s")
    command.add_argument("--out", help="result file (default ROBOT_gaitG_SPEED.json)")
    command.add_argument("--derivatives", choices=("exact", "finite_differences"), default="exact",
                         help="exact: chained from Pinocchio's analytic derivatives; finite_differences: the solver's")
    command.add_argument("--plots", metavar="DIR", help="write a stick diagram and time histories (PNG, SVG) there")
    command.add_argument("--html", metavar="FILE", help="also write a self-contained HTML page of the gait in 3D")
    command.set_defaults(run=run)


def run(arguments: argparse.Namespace) -> int:
    """Optimize, save, print the summary; 0 when optimal."""
    with progress(f"gait {arguments.gait} at {arguments.speed:g} m/s on {arguments.robot}"):
        result = optimize(arguments.robot, arguments.gait, arguments.speed, samples=arguments.samples,
                          solver=arguments.solver, options=problem_options(arguments),
                          derivatives=arguments.derivatives)
    out = arguments.out or f"{result.robot['name']}_gait{result.gait}_{result.speed:g}.json"
    result.save(out)
    print(f"{result.status}: cost {result.cost:.6g} N² m s, step {result.step_length:.4f} m, half step "
          f"{result.duration:.4f} s, max violation {result.max_violation:.2g}, {result.solver['iterations']} "
          f"iterations, {result.solver['time_s']:.2f} s -> {out}")
    if result.status != "optimal":
        print(f"biped-gaits: {result.message}", file=sys.stderr)
    if arguments.plots:
        from viz.figures import result_figures

        for path in result_figures(result, arguments.plots):
            print(f"figure {path}")
    if arguments.html:
        from viz import export_html

        print(f"page {export_html(result, arguments.html)}")
    return 0 if result.optimal else EXIT_NOT_OPTIMAL
