"""``biped-gaits reduce``: any humanoid to a sagittal biped (``biped_gaits.reduction``)."""

from __future__ import annotations

import argparse
import math
import textwrap
from collections.abc import Sequence

from ..errors import InvalidInput
from .common import Commands, output_folder

DESCRIPTION = (
    "Reduce a humanoid to a planar 7-link biped: find its two legs, their hip, knee and ankle pitch joints, the "
    "direction it faces and its soles; lock every other joint at the posture and merge it into the torso or a "
    "segment; write NAME_sagittal.urdf and .toml into the folder, and say what was found. Every automatic "
    "choice can be overridden. The result loads as any URDF: --robot DIR/NAME_sagittal.urdf.")
HELP_WIDTH = 78
"""Columns of the description in ``reduce --help`` (kept raw for its examples, so wrapped here), as argparse's
own on an 80-column terminal."""
EPILOG = """examples:
  biped-gaits reduce romeo --out robots/
  biped-gaits reduce talos_full_v2_box --out robots/           one URDF of a robot folder, by its name
  biped-gaits reduce my_humanoid.urdf --out robots/ --forward -x --sole -0.05:0.15:0.08
  biped-gaits optimize --robot robots/romeo_sagittal.urdf --gait 1 --speed 0.4 --html romeo.html"""


def add_arguments(command: argparse.ArgumentParser) -> None:
    """The arguments of ``reduce``."""
    command.add_argument("source", metavar="SOURCE",
                         help="a URDF file, or a robot of example-robot-data by name (romeo, icub, g1, alexander, "
                              "talos_full_v2_box, ...)")
    command.add_argument("--out", required=True, metavar="DIR", help="the folder to write NAME.urdf and NAME.toml in")
    command.add_argument("--name", help="the planar robot's name (default: the URDF's robot name + _sagittal)")
    command.add_argument("--legs", metavar="LEFT,RIGHT",
                         help="the feet: a link or joint at the end of each leg (default: the two lowest joints)")
    command.add_argument("--joints", metavar="LH,LK,LA,RH,RK,RA",
                         help="the left hip, knee, ankle and right hip, knee, ankle joints (default: each leg's first "
                              "three joints about the lateral axis)")
    command.add_argument("--sole", metavar="HEEL_X:TOE_X:HEIGHT",
                         help="the sole from the ankle, m: heel and toe along forward, the ankle's height above the "
                              "sole (default: from the foot's collision, else visual geometry)")
    command.add_argument("--forward", choices=("+x", "-x", "+y", "-y"),
                         help="the root link's axis that points forward (default: found from the knees and feet)")
    command.add_argument("--posture", nargs="+", default=[], metavar="JOINT=RAD",
                         help="angles at which the other joints are locked (default: the URDF's zeros)")


def add(commands: Commands) -> None:
    """Register the command."""
    command = commands.add_parser("reduce", help="reduce a humanoid to a sagittal biped",
                                  description=textwrap.fill(DESCRIPTION, HELP_WIDTH), epilog=EPILOG,
                                  formatter_class=argparse.RawDescriptionHelpFormatter)  # the examples' own lines
    add_arguments(command)
    command.set_defaults(run=run)


def _names(text: str | None) -> list[str] | None:
    return None if text is None else [word.strip() for word in text.split(",")]


def _sole(text: str | None) -> tuple[float, float, float] | None:
    if text is None:
        return None
    try:
        heel, toe, height = (float(word) for word in text.split(":"))
    except ValueError:
        raise InvalidInput(f"--sole {text}: write HEEL_X:TOE_X:HEIGHT in m, e.g. -0.05:0.15:0.08") from None
    return heel, toe, height


def _posture(words: Sequence[str]) -> dict[str, float]:
    posture = {}
    for word in words:
        joint, equals, value = word.partition("=")
        try:
            angle = float(value)
            if not joint or not equals or not math.isfinite(angle):
                raise ValueError
        except ValueError:
            raise InvalidInput(f"--posture {word}: write JOINT=RAD, e.g. torso_2_joint=0.1") from None
        posture[joint.strip()] = angle
    return posture


def run(arguments: argparse.Namespace) -> int:
    """Reduce, write, and print what was found."""
    from ..reduction.files import summary
    from ..reduction.pipeline import reduce

    output_folder(arguments.out, "--out")
    reduction = reduce(arguments.source, arguments.out, name=arguments.name, legs=_names(arguments.legs),
                       joints=_names(arguments.joints), sole=_sole(arguments.sole), forward=arguments.forward,
                       posture=_posture(arguments.posture))
    print(summary(reduction))
    print("wrote " + ", ".join(str(path) for path in reduction.files))
    return 0

