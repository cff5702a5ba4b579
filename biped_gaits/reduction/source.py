"""Where a humanoid to reduce comes from: a URDF path, or the name of a robot that ``example-robot-data`` ships.

A name is looked up in the installed package's ``share/example-robot-data/robots`` (found through its file list):
first as the stem of a URDF anywhere in it (``talos_full_v2_box``, ``g1_29dof_rev_1_0``), then as a robot folder
``NAME_description`` or ``NAME_data`` (case-insensitive), where the URDF named like the robot is taken, else the
one with the shortest name (``talos`` gives ``talos_reduced.urdf``); the choice and the alternatives are printed.
"""

from __future__ import annotations

import importlib.metadata
from dataclasses import dataclass
from pathlib import Path

from ..errors import RobotDescriptionError

ROBOTS_FOLDER = "share/example-robot-data/robots/"
"""Where example-robot-data's robots lie inside its distribution."""


@dataclass(frozen=True)
class Source:
    """A URDF to reduce: its path and, for a name, how it was chosen.

    Attributes:
        path: the URDF file.
        given: what the user gave (a path or a name).
        alternatives: the other URDFs of the robot's folder (empty for a path or an exact stem).
    """

    path: Path
    given: str
    alternatives: tuple[str, ...] = ()


def example_robot_urdfs() -> list[Path]:
    """Every URDF file of the installed ``example-robot-data``.

    Raises:
        RobotDescriptionError: the package is not installed.
    """
    try:
        distribution = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError as error:
        raise RobotDescriptionError("example-robot-data is not installed: pip install example-robot-data, or give "
                                    "the path of a .urdf file") from error
    return [Path(str(distribution.locate_file(file))) for file in distribution.files or []
            if ROBOTS_FOLDER in file.as_posix() and file.name.endswith(".urdf")]


def _folder(path: Path) -> str:
    """The robot folder a URDF of example-robot-data lies in (``talos_data``, ``romeo_description``)."""
    parts = path.as_posix().split(ROBOTS_FOLDER, 1)[1].split("/")
    return parts[0]


def resolve_source(source: str | Path) -> Source:
    """The URDF that ``source`` names: an existing file, or an example-robot-data robot (see the module's text).

    Raises:
        RobotDescriptionError: a ``.urdf`` path that does not exist, or a name that example-robot-data does not
            ship (the message lists its robots).
    """
    text = str(source)
    path = Path(text)
    if path.is_file():
        return Source(path, text)
    if text.endswith(".urdf") or "/" in text:
        raise RobotDescriptionError(f"no URDF file at '{text}': check the path, or give the name of a robot that "
                                    "example-robot-data ships (e.g. talos_full_v2_box, romeo, icub, g1, alexander)")
    urdfs = example_robot_urdfs()
    key = text.lower()
    exact = [p for p in urdfs if p.stem.lower() == key]
    if exact:
        return Source(exact[0], text)
    in_folder = sorted((p for p in urdfs if _folder(p).lower() in (f"{key}_description", f"{key}_data")),
                       key=lambda p: (len(p.stem), p.stem))
    if not in_folder:
        folders = sorted({_folder(p).removesuffix("_description").removesuffix("_data") for p in urdfs})
        raise RobotDescriptionError(f"'{text}' is neither a URDF file nor a robot of example-robot-data; its robots "
                                    f"are {', '.join(folders)} (or give a URDF's name, e.g. talos_full_v2_box)")
    return Source(in_folder[0], text, tuple(p.stem for p in in_folder[1:]))
