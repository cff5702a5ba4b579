"""``biped-gaits optimize``: one gait at one speed, its result file, figures and page."""

from __future__ import annotations

import argparse
import sys
from dataclasses import asdict
from pathlib import Path

from ..errors import InvalidInput
from ..options import DEFAULT_STARTS, NEIGHBOUR_SPEEDS, GaitOptions, option_name
from .common import (
    EXIT_NOT_OPTIMAL,
    Commands,
    HelpFormatter,
    add_problem_options,
    checked_gait,
    checked_speed,
    output_file,
    output_folder,
    problem_options,
    progress,
    robot_stem,
)

SAME_SPEED = 1e-9
"""Largest difference, m/s, between a file's speed and the one asked for the file to count as the same gait."""


def add(commands: Commands) -> None:
    """Register the command and its options."""
    command = commands.add_parser(
        "optimize", help="optimize one gait at one speed and write its result file",
        description="Optimize the cyclic gait GAIT of ROBOT at SPEED; write the result file (its fields: "
                    "docs/result-file.md).",
        formatter_class=HelpFormatter)
    add_problem_options(command, _gait_and_speed)
    command.add_argument("--out", help="result file (default ROBOT_gaitG_SPEED.json)")
    shares = " and ".join(f"{share:g}" for share in NEIGHBOUR_SPEEDS.values())
    command.add_argument("--starts", type=int, metavar="N",
                         help="try the first N starts of biped_gaits.solve.starts.ordered (the knee homotopy, the "
                              "flat-foot embedding, kinematic guesses) and keep the cheapest optimum (default: the "
                              f"first {DEFAULT_STARTS})")
    command.add_argument("--continuations", action="store_true",
                         help=f"also continue from the optima at {shares} times the speed (2 to 7 times the time; "
                              "on robots unlike the paper's they find optima the default starts miss)")
    command.add_argument("--workers", type=int, metavar="N",
                         help="processes the starts run on side by side (default: one per start, up to the cores; "
                              "1: in turn)")
    command.add_argument("--force", action="store_true",
                         help="replace what --out holds: a file that is not a result of this robot, gait, speed "
                              "and constraint options (refused by default), or an optimal result with one that is "
                              "not (kept by default)")
    command.add_argument("--derivatives", choices=("exact", "finite_differences"), default="exact",
                         help="exact: chained from Pinocchio's analytic derivatives; finite_differences: the solver's")
    command.add_argument("--plots", metavar="DIR", help="write a stick diagram and time histories (PNG, SVG) there")
    command.add_argument("--html", metavar="FILE", help="also write a self-contained HTML page of the gait in 3D")
    command.set_defaults(run=run)


def _gait_and_speed(command: argparse.ArgumentParser) -> None:
    """``--gait`` and ``--speed``, listed first after ``--robot``."""
    command.add_argument("--gait", type=int, default=6, help="gait of Table 1 (1..6)")
    command.add_argument("--speed", type=float, default=1.2, help="walking speed d/T, m/s")


def run(arguments: argparse.Namespace) -> int:
    """Check the outputs, optimize, save, print the summary; 0 when optimal."""
    from ..files import result_stem
    from ..solve.forks import checked_workers

    checked_gait(arguments.gait)
    checked_speed(arguments.speed)
    if arguments.starts is not None and arguments.starts < 1:
        raise InvalidInput(f"--starts {arguments.starts}: give at least 1 start")
    options = problem_options(arguments)
    checked_workers(arguments.workers)
    name = robot_stem(arguments.robot)
    out = output_file(arguments.out or f"{result_stem(name, arguments.gait, arguments.speed)}.json", "--out")
    plots = output_folder(arguments.plots, "--plots") if arguments.plots else None
    html = output_file(arguments.html, "--html", ".html") if arguments.html else None
    if not arguments.force:
        _refuse_another_file(out, name, arguments.gait, arguments.speed, options)

    from ..robot.biped import load_robot
    from ..solve.optimize import optimize

    robot = load_robot(arguments.robot)
    with progress(f"gait {arguments.gait} at {arguments.speed:g} m/s on {robot.name}") as show:
        result = optimize(robot, arguments.gait, arguments.speed, output_samples=arguments.samples,
                          solver=arguments.solver, options=options, derivatives=arguments.derivatives,
                          starts=arguments.starts, workers=arguments.workers, progress=show,
                          continuations=arguments.continuations)
    kept = not result.optimal and not arguments.force and _holds_an_optimal_result(out)
    starts = result.solver.get("starts")  # absent from the files of earlier releases
    origin = (f"; from the {result.solver['start']} start of {starts['tried']} ({starts['optimal']} optimal, "
              f"{starts['within_1_percent']} within 1 %)" if starts else "")
    print(f"{result.status}: cost {result.cost:.6g} N² m s, step {result.step_length:.4f} m, half step "
          f"{result.duration:.4f} s, max violation {result.max_violation:.2g}{origin}, "
          f"{result.solver['iterations']} iterations, {result.solver['time_s']:.2f} s"
          + (" (not written)" if kept else f" -> {out}"))
    if not result.optimal:
        print(f"biped-gaits: {result.message}", file=sys.stderr)
    if kept:
        print(f"biped-gaits: kept '{out}': it holds an optimal gait and this one is {result.status}; nothing written "
              "(--force replaces it)", file=sys.stderr)
        return EXIT_NOT_OPTIMAL
    result.save(out)
    if plots:
        from biped_gaits.viz.figures import result_figures

        for path in result_figures(result, plots):
            print(f"figure {path}")
    if html:
        from biped_gaits.viz import export_html

        print(f"page {export_html(result, html)}")
    return 0 if result.optimal else EXIT_NOT_OPTIMAL


def _refuse_another_file(out: Path, robot: str, gait: int, speed: float, options: GaitOptions) -> None:
    """Raise ``InvalidInput`` when ``out`` exists and is not a result file of ``robot``'s ``gait`` at ``speed``.

    What it holds is named: not JSON or another kind of file, the robot, gait and speed of another result, or the
    gait options (the constraints) that differ from ``options``, by their option names. The output samples may
    differ: the optimum is the same.
    """
    if not out.is_file():
        return
    from ..errors import ResultFileError
    from ..solve.result import GaitResult

    again = "give another --out, or --force to replace it"
    try:
        held = GaitResult.load(out)
    except ResultFileError as error:
        raise InvalidInput(f"--out {out} holds something that is not a result file ({error}); {again}") from None
    if (held.robot.get("name"), held.gait) != (robot, gait) or abs(held.speed - speed) > SAME_SPEED:
        raise InvalidInput(f"--out {out} holds the {held.status} gait {held.gait} of {held.robot.get('name')} at "
                           f"{held.speed:g} m/s, not gait {gait} of {robot} at {speed:g} m/s; {again}")
    made, asked = asdict(held.gait_options()), asdict(options)
    differences = [f"{option_name('options.' + key)} {made[key]} there, {asked[key]} here" for key in asked
                   if made.get(key) != asked[key]]
    if differences:
        raise InvalidInput(f"--out {out} holds the {held.status} gait {held.gait} of {robot} at {held.speed:g} m/s "
                           f"made with other options ({'; '.join(differences)}); {again}")


def _holds_an_optimal_result(path: Path) -> bool:
    """Whether ``path`` is a readable result file of an optimal gait."""
    from ..errors import ResultFileError
    from ..solve.result import GaitResult

    try:
        return path.is_file() and GaitResult.load(path).optimal
    except ResultFileError:
        return False
