"""``biped-gaits robots``: the shipped robots and their parameters."""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from .common import Commands

HEADERS = ("robot", "mass kg", "leg m", "foot h_p/l_d/l_g m", "torque hip/knee/ankle N m",
           "speed hip/knee/ankle rad/s", "armature kg m²")
"""The table's columns; every one but the first is right-aligned."""
LEGEND = """\
leg: the hip-to-sole height with the leg straight and the foot flat.
foot, in the paper's notation (its figure 3): h_p the ankle's height above the sole, l_d the ankle-to-toe and
      l_g the heel-to-ankle horizontal lengths.
torque, speed: the joints' peak limits (URDF <limit effort velocity>); armature: the rotor inertia reflected at
      each joint (the sidecar NAME.toml). The legs are identical: the left one's values are shown."""


def add(commands: Commands) -> None:
    """Register the command."""
    command = commands.add_parser(
        "robots", help="list the robots and their parameters",
        description="List the shipped robots (give one to --robot by name), or the robots given: mass, leg length, "
                    "foot geometry h_p/l_d/l_g, the hip, knee and ankle torque and speed limits, and the rotor "
                    "inertias. Any other planar biped loads from its URDF (--robot PATH.urdf; "
                    "docs/your_own_biped.md); biped-gaits reduce makes one from a humanoid.")
    command.add_argument("robots", nargs="*", metavar="NAME|PATH.urdf",
                         help="shipped robot names or planar biped URDFs (default: every shipped robot)")
    command.set_defaults(run=run)


def aligned(rows: list[tuple[str, ...]]) -> list[str]:
    """The rows as text columns, each as wide as its widest cell: the first left-aligned, the others right."""
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    return ["  ".join([row[0].ljust(widths[0])] + [cell.rjust(w) for cell, w in zip(row[1:], widths[1:], strict=True)])
            for row in rows]


def robots_table(robots: Sequence[str] = ()) -> str:
    """A text table of robots: mass, leg length, foot, limits, armature; then what the columns mean.

    Args:
        robots: shipped names or URDF paths (default: every shipped robot).
    """
    from ..robot.biped import load_robot, shipped_robots

    rows: list[tuple[str, ...]] = [HEADERS]
    for name in robots or shipped_robots():
        robot = load_robot(name)
        leg = robot.legs["left"]
        rows.append((robot.name, f"{robot.mass:.2f}", f"{robot.leg_length:.2f}",
                     f"{leg.ankle_height:.2f}/{leg.toe_length:.2f}/{leg.heel_length:.2f}",
                     "/".join(f"{x:g}" for x in robot.torque_limit[:3]),
                     "/".join(f"{x:g}" for x in robot.velocity_limit[:3]),
                     "/".join(f"{x:g}" for x in robot.armature[:3])))
    header, *body = aligned(rows)
    return "\n".join([header, "-" * len(header), *body, "", LEGEND])


def run(arguments: argparse.Namespace) -> int:
    """Print the table."""
    print(robots_table(arguments.robots))
    return 0
