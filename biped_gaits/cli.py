"""The ``biped-gaits`` command line (DESIGN.md section 5)."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from .biped import load_robot, shipped_robots
from .errors import BipedGaitsError

EXIT_NOT_OPTIMAL = 1
EXIT_BAD_INPUT = 2

EPILOG = """examples:
  biped-gaits robots                                   the shipped robots and their parameters
  biped-gaits optimize --gait 1 --speed 0.5 --out g1.json --plots plots/
  biped-gaits optimize --robot my_biped.urdf --gait 4 --speed 1.0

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


def parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    top = argparse.ArgumentParser(
        prog="biped-gaits", description="Optimal cyclic walking gaits of planar bipeds with feet.",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = top.add_subparsers(dest="command", required=True, metavar="COMMAND")
    robots = commands.add_parser("robots", help="list the robots and their parameters")
    robots.set_defaults(run=_robots)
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
