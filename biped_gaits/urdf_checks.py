"""Validation of a planar-biped URDF before Pinocchio reads it (parsed with yourdfpy).

Each problem raises one exception whose message names the element and says how to fix it; what can be loaded
anyway (a mesh file that is not there) is a warning.

Not checked, on purpose: the rotation of an ``<inertial>`` origin and the products of inertia. Pinocchio
expresses the tensor in the link frame, and rotations about y alone only ever use its yy element, so they
cannot take a link out of the sagittal plane; a joint origin with roll or yaw does (it tilts every axis below).
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import yourdfpy

from .errors import InvalidInertia, NonPlanarJoint, NotABiped, RobotDescriptionError, RobotDescriptionWarning

PLANAR_TOLERANCE = 1e-9
"""Largest deviation accepted between a joint's axis (and its origin's y axis) and +y."""


def parse_urdf(path: Path) -> yourdfpy.URDF:
    """Parse a URDF file without loading meshes; raise ``RobotDescriptionError`` on malformed XML."""
    try:
        return yourdfpy.URDF.load(str(path), build_scene_graph=False, load_meshes=False)
    except Exception as error:
        raise RobotDescriptionError(f"{path}: not a readable URDF ({error}); check that it is well-formed XML "
                                    "with a <robot> element") from error


def _moving_below(robot: yourdfpy.Robot, link: str) -> list[yourdfpy.Joint]:
    """The moving joints reached from ``link`` through fixed joints only (the next joints of a chain)."""
    found = []
    for joint in robot.joints:
        if joint.parent != link:
            continue
        found += _moving_below(robot, joint.child) if joint.type == "fixed" else [joint]
    return found


def leg_chains(robot: yourdfpy.Robot, root: str) -> list[list[str]]:
    """The two legs as chains of moving joint names, from the torso down.

    Raises:
        NotABiped: the torso does not carry exactly two chains, a chain branches, or a leg has not exactly three
            moving joints.

    """
    starts = _moving_below(robot, root)
    if len(starts) != 2:
        raise NotABiped(
            f"the torso '{root}' carries {len(starts)} moving chains ({', '.join(j.name for j in starts) or 'none'}); "
            "a planar biped has exactly two legs: make every other joint (arms, head, waist) fixed"
        )
    chains = []
    for start in starts:
        chain = [start]
        while below := _moving_below(robot, chain[-1].child):
            if len(below) > 1:
                raise NotABiped(
                    f"the leg from joint '{start.name}' branches at link '{chain[-1].child}' into joints "
                    f"{', '.join(j.name for j in below)}; a leg is one chain hip, knee, ankle: make the extra "
                    "joints fixed"
                )
            chain.append(below[0])
        if len(chain) != 3:
            raise NotABiped(
                f"the leg from joint '{start.name}' has {len(chain)} moving joints "
                f"({', '.join(j.name for j in chain)}); a leg has exactly three (hip, knee, ankle): add the missing "
                "one or make the extra ones fixed"
            )
        chains.append([joint.name for joint in chain])
    return chains


def mesh_path(filename: str, urdf_path: Path) -> Path | None:
    """Where a URDF mesh reference points: ``package://``, ``file://``, absolute or relative to the URDF.

    A ``package://NAME/...`` is looked for in the URDF's ancestor directories called ``NAME`` and under each
    directory of ``ROS_PACKAGE_PATH``. None when the file cannot be found.
    """
    if filename.startswith("package://"):
        package, _, rest = filename[len("package://"):].lstrip("/").partition("/")
        roots = [d for d in urdf_path.resolve().parents if d.name == package]
        roots += [Path(d) / package for d in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if d]
        candidates = [root / rest for root in roots]
    else:
        name = filename.removeprefix("file://")
        candidates = [Path(name) if Path(name).is_absolute() else urdf_path.parent / name]
    return next((c for c in candidates if c.is_file()), None)


def _meshes(robot: yourdfpy.Robot) -> Iterator[tuple[str, str, str]]:
    """(link, "visual" or "collision", filename) of every mesh of the URDF."""
    for link in robot.links:
        for kind, shapes in (("visual", link.visuals), ("collision", link.collisions)):
            for shape in shapes:
                if shape.geometry is not None and shape.geometry.mesh is not None:
                    yield link.name, kind, shape.geometry.mesh.filename


def warn_missing_meshes(urdf: yourdfpy.URDF, path: Path) -> list[str]:
    """Warn once per mesh file that cannot be found (the model is loaded without it); return those files."""
    missing = []
    for link, kind, filename in _meshes(urdf.robot):
        if mesh_path(filename, path) is None:
            missing.append(filename)
            warnings.warn(
                f"{path.name}: the {kind} mesh '{filename}' of link '{link}' cannot be found (looked beside the URDF, "
                "in its ancestor directories for package://, and on ROS_PACKAGE_PATH); loading without it: the "
                "dynamics and the gaits do not use meshes. Fix the path to show it", RobotDescriptionWarning,
                stacklevel=3)
    return missing


def check_urdf(path: Path, root: str = "torso") -> yourdfpy.URDF:
    """Check that a URDF describes a planar biped: root link, two legs of three joints, axes, masses, inertias.

    Raises:
        RobotDescriptionError: unreadable file, or the root link is not ``root``.
        NotABiped: not a torso with two legs of three moving joints (see ``leg_chains``).
        NonPlanarJoint: a moving joint not about +y, or a joint origin with roll or yaw.
        InvalidInertia: a link with a non-positive mass or a non-positive-definite inertia.

    """
    urdf = parse_urdf(path)
    robot = urdf.robot
    children = {joint.child for joint in robot.joints}
    roots = [link.name for link in robot.links if link.name not in children]
    if roots != [root]:
        raise RobotDescriptionError(
            f"{path}: the root link is {roots}, expected '{root}': the torso must be the one link that is no "
            "joint's child (or map the role 'torso' to your root link's name)"
        )
    leg_chains(robot, root)
    for joint in robot.joints:
        rotation = np.eye(3) if joint.origin is None else np.asarray(joint.origin)[:3, :3]
        if abs(rotation[1, 1] - 1.0) > PLANAR_TOLERANCE:
            raise NonPlanarJoint(joint.name, rotation[:, 1].tolist(), "its <origin rpy> has roll or yaw")
        if joint.type == "fixed":
            continue
        axis = np.asarray(joint.axis if joint.axis is not None else (1.0, 0.0, 0.0), dtype=float)
        if joint.type not in ("revolute", "continuous") or np.linalg.norm(axis - (0.0, 1.0, 0.0)) > PLANAR_TOLERANCE:
            raise NonPlanarJoint(joint.name, axis.tolist(), f"it is a {joint.type} joint with axis {axis.tolist()}")
    for link in robot.links:
        inertial = link.inertial
        if inertial is None:
            continue
        if inertial.mass is None or not inertial.mass > 0.0:
            raise InvalidInertia(link.name, f"mass {inertial.mass} kg is not positive")
        eigenvalues = np.linalg.eigvalsh(np.asarray(inertial.inertia, dtype=float))
        if not np.all(eigenvalues > 0.0):
            raise InvalidInertia(link.name, f"inertia eigenvalues {eigenvalues.tolist()} kg m² are not all positive")
    return urdf
