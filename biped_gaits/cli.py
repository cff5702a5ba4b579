"""The ``biped-gaits`` command line (DESIGN.md section 5)."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterator, Sequence
from contextlib import contextmanager

from tqdm import tqdm

from .biped import load_robot, shipped_robots
from .errors import BipedGaitsError

EXIT_NOT_OPTIMAL = 1
EXIT_BAD_INPUT = 2

EPILOG = """examples:
  biped-gaits robots                                   the shipped robots and their parameters
  biped-gaits optimize --gait 1 --speed 0.5 --out g1.json --plots plots/
  biped-gaits optimize --robot my_biped.urdf --gait 4 --speed 1.0
  biped-gaits play g1.json                             watch it in the browser (meshcat, Ctrl-C to stop)
  biped-gaits play g1.json --html g1.html              the same as one self-contained HTML page

Gaits (Table 1 of the paper): 1 flat foot + impact, 2 flat foot impactless, 3 flat foot + finite double
support, 4 toe rotation + impact, 5 toe rotation impactless, 6 toe rotation + finite double support.
Exit code 0 when the result is optimal, 1 when it is not, 2 on bad input."""


def robots_table() -> str:
    """A text table of the shipped robots: mass, leg length, foot, limits."""
    header = (f"{'robot':8} {'mass kg':>8} {'leg m':>6} {'foot h_p/l_d/l_g m':>19} "
              f"{'torque hip/knee/ankle N m':>26} {'speed hip/knee/ankle rad/s':>27} {'armature kg m²':>15}")
    rows = [header, "-" * len(header)]
    for name in shipped_robots():
        robot = load_robot(name)
        leg = robot.legs["left"]
        foot = f"{leg.ankle_height:.2f}/{leg.toe_length:.2f}/{leg.heel_length:.2f}"
        torque = "/".join(f"{x:g}" for x in robot.torque_limit[:3])
        speed = "/".join(f"{x:g}" for x in robot.velocity_limit[:3])
        armature = "/".join(f"{x:g}" for x in robot.armature[:3])
        rows.append(f"{name:8} {robot.mass:8.2f} {robot.leg_length:6.2f} {foot:>19} {torque:>26} {speed:>27} "
                    f"{armature:>15}")
    return "\n".join(rows)


def _robots(_: argparse.Namespace) -> int:
    print(robots_table())
    return 0


def _optimize(arguments: argparse.Namespace) -> int:
    from .optimize import optimize  # imported here: `biped-gaits robots` stays fast

    with progress(f"gait {arguments.gait} at {arguments.speed:g} m/s on {arguments.robot}"):
        result = optimize(arguments.robot, arguments.gait, arguments.speed, samples=arguments.samples,
                          solver=arguments.solver)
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


def _play(arguments: argparse.Namespace) -> int:
    import viz

    from .result import GaitResult

    result = GaitResult.load(arguments.result)
    if arguments.html:
        print(f"page {viz.export_html(result, arguments.html)}")
        return 0
    playback = viz.play(result)
    print("biped-gaits: serving on 127.0.0.1; press Ctrl-C to stop", file=sys.stderr)
    try:
        playback.server.wait()
    except KeyboardInterrupt:
        pass
    finally:
        playback.close()
    return 0


@contextmanager
def progress(what: str) -> Iterator[None]:
    """Show a spinner with the elapsed time on stderr while a solve runs."""
    with tqdm(desc=f"optimizing {what}", bar_format="{desc}: {elapsed}", file=sys.stderr, leave=False) as bar:
        yield
        bar.update()


def parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    top = argparse.ArgumentParser(
        prog="biped-gaits", description="Optimal cyclic walking gaits of planar bipeds with feet.",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = top.add_subparsers(dest="command", required=True, metavar="COMMAND")
    robots = commands.add_parser("robots", help="list the robots and their parameters")
    robots.set_defaults(run=_robots)
    run = commands.add_parser(
        "optimize", help="optimize one gait at one speed and write its result file",
        description="Optimize the cyclic gait GAIT of ROBOT at SPEED; write the result file (DESIGN.md section 4).",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    run.add_argument("--robot", default="table3", help="shipped robot name or path of a planar biped .urdf")
    run.add_argument("--gait", type=int, default=1, help="gait of Table 1 (1..6)")
    run.add_argument("--speed", type=float, default=0.5, help="walking speed d/T, m/s")
    run.add_argument("--samples", type=int, default=50, help="evenly spaced output samples per phase")
    run.add_argument("--out", help="result file (default ROBOT_gaitG_SPEED.json)")
    run.add_argument("--plots", metavar="DIR", help="write a stick diagram and time histories (PNG, SVG) there")
    run.add_argument("--solver", choices=("optim", "slsqp"), default="optim",
                     help="this project's SQP, or SciPy's SLSQP for comparison")
    run.add_argument("--html", metavar="FILE", help="also write a self-contained HTML page of the gait in 3D")
    run.set_defaults(run=_optimize)
    play = commands.add_parser(
        "play", help="watch a result in the browser: live meshcat, or a self-contained HTML page",
        description="Show several steps of the gait of RESULT in meshcat (served on 127.0.0.1 until Ctrl-C), "
                    "or write them as one HTML page that needs no server (--html).")
    play.add_argument("result", metavar="RESULT.json", help="a result file (biped-gaits optimize --out)")
    play.add_argument("--html", metavar="FILE", help="write the page to FILE and exit instead of serving")
    play.set_defaults(run=_play)
    return top


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code."""
    arguments = parser().parse_args(argv)
    try:
        return int(arguments.run(arguments))
    except BipedGaitsError as error:
        print(f"biped-gaits: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
