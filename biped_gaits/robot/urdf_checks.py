"""Validation of a planar-biped URDF before Pinocchio reads it (its tree read by ``urdf_tree``).

Each problem raises one exception whose message names the element and says how to fix it; what can be loaded
anyway (a mesh file that is not there) is a warning.

Not checked, on purpose: the rotation of an ``<inertial>`` origin and the products of inertia. Pinocchio
expresses the tensor in the link frame, and rotations about y alone only ever use its yy element, so they
cannot take a link out of the sagittal plane; a joint origin with roll or yaw does (it tilts every axis below).
"""

from __future__ import annotations

import os
import warnings
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from ..errors import InvalidInertia, NonPlanarJoint, NotABiped, RobotDescriptionError, RobotDescriptionWarning
from . import urdf_tree

PLANAR_TOLERANCE = 1e-9
"""Largest deviation accepted between a joint's axis (and its origin's y axis) and +y."""


def parse_urdf(path: Path) -> urdf_tree.URDF:
    """Parse a URDF file without loading meshes.

    Read by the standard library (``urdf_tree``), so a malformed file gets one message naming its line.

    Raises:
        RobotDescriptionError: not well-formed XML, no ``<robot>`` root element, or an element that cannot be read
            (a number that is not one, a joint without its links).

    """
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as error:
        line, column = error.position
        reason = str(error).split(": line")[0]
        raise RobotDescriptionError(f"{path}: not well-formed XML at line {line}, column {column + 1} ({reason}); "
                                    "fix the file (is it complete?)") from error
    if root.tag != "robot":
        raise RobotDescriptionError(f"{path}: the root element is <{root.tag}>, not <robot>: this is not a URDF")
    try:
        return urdf_tree.read(root)
    except ValueError as error:
        raise RobotDescriptionError(f"{path}: not a readable URDF ({error}); check its elements against the URDF "
                                    "specification") from error


def _moving_below(robot: urdf_tree.Robot, link: str) -> list[urdf_tree.Joint]:
    """The moving joints reached from ``link`` through fixed joints only (the next joints of a chain)."""
    found = []
    for joint in robot.joints:
        if joint.parent != link:
            continue
        found += _moving_below(robot, joint.child) if joint.type == "fixed" else [joint]
    return found


def _chain(robot: urdf_tree.Robot, start: urdf_tree.Joint) -> tuple[list[urdf_tree.Joint], list[urdf_tree.Joint]]:
    """The moving joints from ``start`` down while the chain does not branch, and the joints where it branches."""
    chain = [start]
    while len(below := _moving_below(robot, chain[-1].child)) == 1:
        chain.append(below[0])
    return chain, below


def _describe(chain: list[urdf_tree.Joint], branches: list[urdf_tree.Joint]) -> str:
    """``hip → knee → ankle``, with ``(branches into a, b)`` where the chain branches."""
    text = " → ".join(joint.name for joint in chain)
    return text + (f" (branches into {', '.join(j.name for j in branches)})" if branches else "")


def leg_chains(robot: urdf_tree.Robot, root: str) -> list[list[str]]:
    """The two legs as chains of moving joint names, from the torso ``root`` down.

    Raises:
        NotABiped: the torso does not carry exactly two chains, a chain branches, or a leg has not exactly three
            moving joints; the message starts "this URDF is not a planar biped" and lists the chains found.

    """
    chains = [_chain(robot, start) for start in _moving_below(robot, root)]
    if len(chains) != 2:
        raise NotABiped(
            f"this URDF is not a planar biped: found {len(chains)} moving chain{'s' * (len(chains) != 1)} from "
            f"link '{root}' ({'; '.join(_describe(*c) for c in chains) or 'no moving joint'}); a planar biped is a "
            "torso carrying exactly two legs of three joints (hip, knee, ankle): make every other joint (arms, "
            "head, waist) fixed"
        )
    for chain, branches in chains:
        if branches:
            raise NotABiped(
                f"this URDF is not a planar biped: the leg from joint '{chain[0].name}' branches at link "
                f"'{chain[-1].child}' into joints {', '.join(j.name for j in branches)}; a leg is one chain hip, "
                "knee, ankle: make the extra joints fixed"
            )
        if len(chain) != 3:
            raise NotABiped(
                f"this URDF is not a planar biped: the leg from joint '{chain[0].name}' has {len(chain)} moving "
                f"joints ({', '.join(j.name for j in chain)}); a leg has exactly three (hip, knee, ankle): add the "
                "missing one or make the extra ones fixed"
            )
    return [[joint.name for joint in chain] for chain, _ in chains]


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


def _meshes(robot: urdf_tree.Robot) -> Iterator[tuple[str, str, str]]:
    """(link, "visual" or "collision", filename) of every mesh of the URDF."""
    for link in robot.links:
        for kind, shapes in (("visual", link.visuals), ("collision", link.collisions)):
            for shape in shapes:
                if shape.geometry is not None and shape.geometry.mesh is not None:
                    yield link.name, kind, shape.geometry.mesh.filename


def warn_missing_meshes(urdf: urdf_tree.URDF, path: Path) -> list[str]:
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


def _check_axes(robot: urdf_tree.Robot, root: str) -> None:
    """Check that every moving joint turns about +y of the root link at q = 0.

    A fixed joint may roll or yaw (an arm's or a sensor's mounting): it only matters through the axes of the
    moving joints below it, which are checked with every rotation above them.

    Raises:
        NonPlanarJoint: a moving joint that is not revolute, or whose axis is not +y in the root's frame.
    """
    rotations = {root: np.eye(3)}
    pending = list(robot.joints)
    while pending:
        ready = [joint for joint in pending if joint.parent in rotations]
        if not ready:
            return  # links that the root does not reach: the tree's own check has said so
        for joint in ready:
            pending.remove(joint)
            own = np.eye(3) if joint.origin is None else np.asarray(joint.origin)[:3, :3]
            rotations[joint.child] = rotations[joint.parent] @ own
            if joint.type == "fixed":
                continue
            axis = np.asarray(joint.axis if joint.axis is not None else (1.0, 0.0, 0.0), dtype=float)
            if joint.type not in ("revolute", "continuous"):
                raise NonPlanarJoint(joint.name, axis.tolist(), f"it is a {joint.type} joint with axis {axis.tolist()}")
            turned = rotations[joint.child] @ axis
            if np.linalg.norm(turned - (0.0, 1.0, 0.0)) > PLANAR_TOLERANCE:
                if abs(own[1, 1] - 1.0) > PLANAR_TOLERANCE:
                    detail = "its <origin rpy> has roll or yaw"
                elif np.linalg.norm(axis - (0.0, 1.0, 0.0)) > PLANAR_TOLERANCE:
                    detail = f"it is a {joint.type} joint with axis {axis.tolist()}"
                else:
                    detail = (f"the fixed joints above it turn its axis to {np.round(turned, 6).tolist()} in the "
                              "root's frame")
                raise NonPlanarJoint(joint.name, turned.tolist(), detail)


def check_urdf(path: Path, root: str = "torso") -> urdf_tree.URDF:
    """Check that a URDF describes a planar biped: root link, two legs of three joints, axes, masses, inertias.

    Raises:
        RobotDescriptionError: unreadable file, a joint naming a link that is not there, not one root link, or the
            root link is not ``root`` (checked
            after the tree's shape, so that a robot that is no biped is told so first).
        NotABiped: not a torso with two legs of three moving joints (see ``leg_chains``).
        NonPlanarJoint: a moving joint not about +y of the root (``_check_axes``; fixed joints may roll or yaw).
        InvalidInertia: a link with a non-positive mass or a non-positive-definite inertia (but for a massless
            root or a massless link on a fixed joint, merged with the links fixed to it).

    """
    urdf = parse_urdf(path)
    robot = urdf.robot
    names = {link.name for link in robot.links}
    for joint in robot.joints:
        for end, named in (("child", joint.child), ("parent", joint.parent)):
            if named not in names:
                raise RobotDescriptionError(
                    f"{path}: joint '{joint.name}' names the {end} link '{named}', which the URDF does not have (its "
                    f"links: {', '.join(sorted(names))}): add <link name=\"{named}\">, or correct the joint's "
                    f"<{end} link=...>")
    children = {joint.child for joint in robot.joints}
    roots = [link.name for link in robot.links if link.name not in children]
    if len(roots) != 1:
        raise RobotDescriptionError(
            f"{path}: {len(roots)} root links {roots}: a URDF is one tree, whose root link is the torso"
        )
    leg_chains(robot, roots[0])
    if roots[0] != root:
        raise RobotDescriptionError(
            f"{path}: the root link is '{roots[0]}', expected '{root}': the torso must be the one link that is no "
            f"joint's child. Map the role to your link's name in {path.with_suffix('.toml').name} beside the URDF, "
            f"a table [names] with the line torso = \"{roots[0]}\" (docs/your_own_biped.md)"
        )
    _check_axes(robot, roots[0])
    merged = {joint.child for joint in robot.joints if joint.type == "fixed"} | {roots[0]}
    for link in robot.links:
        inertial = link.inertial
        if inertial is None or (link.name in merged and inertial.mass == 0.0 and not np.any(inertial.inertia)):
            continue  # massless on a fixed joint (a sensor frame) or the root: merged with the links fixed to it
        if not inertial.mass > 0.0:
            raise InvalidInertia(link.name, f"mass {inertial.mass} kg is not positive")
        eigenvalues = np.linalg.eigvalsh(np.asarray(inertial.inertia, dtype=float))
        if not np.all(eigenvalues > 0.0):
            raise InvalidInertia(link.name, f"inertia eigenvalues {eigenvalues.tolist()} kg m² are not all positive")
    return urdf
