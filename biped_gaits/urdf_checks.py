"""Validation of a planar-biped URDF before Pinocchio reads it (parsed with yourdfpy).

Each problem raises one exception whose message names the element and says how to fix it.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yourdfpy

from .errors import InvalidInertia, NonPlanarJoint, RobotDescriptionError

PLANAR_TOLERANCE = 1e-9
"""Largest deviation accepted between a joint's axis (and its origin's y axis) and +y."""


def parse_urdf(path: Path) -> yourdfpy.URDF:
    """Parse a URDF file without loading meshes; raise ``RobotDescriptionError`` on malformed XML."""
    try:
        return yourdfpy.URDF.load(str(path), build_scene_graph=False, load_meshes=False)
    except Exception as error:
        raise RobotDescriptionError(f"{path}: not a readable URDF ({error}); check that it is well-formed XML "
                                    "with a <robot> element") from error


def check_urdf(path: Path, root: str = "torso") -> yourdfpy.URDF:
    """Check that a URDF describes a planar biped: root link, joint axes, masses and inertias.

    Raises:
        RobotDescriptionError: unreadable file, or the root link is not ``root``.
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
