"""``biped-gaits robots``: the shipped robots and their parameters."""

from __future__ import annotations

import argparse

from ..biped import load_robot, shipped_robots
from .common import Commands


def add(commands: Commands) -> None:
    """Register the command."""
    commands.add_parser("robots", help="list the robots and their parameters").set_defaults(run=run)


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


def run(_: argparse.Namespace) -> int:
    """Print the table."""
    print(robots_table())
    return 0
