"""A URDF's tree read with the standard library: links, joints, inertials and the boxes and meshes of its shapes.

What the checks of a user's URDF and the sole frames need (``urdf_checks``, ``biped``, ``reduction``), with
yourdfpy's attribute names and conventions (an ``origin`` is a 4×4 homogeneous matrix, None when absent; a
joint's ``axis`` defaults to +x, the URDF specification's). Reading a URDF this way takes a millisecond;
yourdfpy imports trimesh and networkx (about a second), so it is kept for playback, which reads meshes.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class Box:
    """A ``<box>``: its edge lengths, m."""

    size: tuple[float, float, float]


@dataclass(frozen=True)
class Mesh:
    """A ``<mesh>``: its file name as written in the URDF."""

    filename: str


@dataclass(frozen=True)
class Geometry:
    """A shape's ``<geometry>``: a box, a mesh, or neither (cylinder, sphere, no geometry)."""

    box: Box | None = None
    mesh: Mesh | None = None


@dataclass(frozen=True)
class Shape:
    """A ``<visual>`` or ``<collision>``: its placement in the link frame (4×4 or None) and its geometry."""

    origin: np.ndarray | None
    geometry: Geometry


@dataclass(frozen=True)
class Inertial:
    """A link's ``<inertial>``: mass (kg, 0 when absent), inertia tensor (3×3, kg m²), placement (4×4 or None)."""

    mass: float
    inertia: np.ndarray
    origin: np.ndarray | None


@dataclass(frozen=True)
class Link:
    """A ``<link>``: name, inertial (None when absent), visual and collision shapes."""

    name: str
    inertial: Inertial | None
    visuals: list[Shape] = field(default_factory=list)
    collisions: list[Shape] = field(default_factory=list)


@dataclass(frozen=True)
class Joint:
    """A ``<joint>``: name, type, parent and child link names, placement (4×4 or None) and axis (3,)."""

    name: str
    type: str
    parent: str
    child: str
    origin: np.ndarray | None
    axis: np.ndarray


@dataclass(frozen=True)
class Robot:
    """A ``<robot>``: its links and joints in file order."""

    name: str
    links: list[Link]
    joints: list[Joint]


@dataclass(frozen=True)
class URDF:
    """A parsed URDF: ``robot``, and its links and joints by name."""

    robot: Robot

    @property
    def link_map(self) -> dict[str, Link]:
        """Links by name."""
        return {link.name: link for link in self.robot.links}

    @property
    def joint_map(self) -> dict[str, Joint]:
        """Joints by name."""
        return {joint.name: joint for joint in self.robot.joints}


def read(root: ET.Element) -> URDF:
    """The tree of a ``<robot>`` element.

    Raises:
        ValueError: a number that is not one, or a joint without ``name``, ``parent`` or ``child``.

    """
    links = [_link(element) for element in root.findall("link")]
    joints = [_joint(element) for element in root.findall("joint")]
    return URDF(Robot(root.get("name", ""), links, joints))


def load(path: Path) -> URDF:
    """Read the URDF file at ``path`` (see ``read``; ``ET.ParseError`` when it is not well-formed XML)."""
    return read(ET.parse(path).getroot())


def _numbers(text: str | None, default: str, count: int) -> np.ndarray:
    values = np.array([float(word) for word in (text if text is not None else default).split()])
    if values.shape != (count,):
        raise ValueError(f"'{text}' has {values.size} numbers, not {count}")
    return values


def _origin(element: ET.Element | None) -> np.ndarray | None:
    """The 4×4 matrix of an ``<origin xyz rpy>``: rotation Rz(yaw) Ry(pitch) Rx(roll), as URDF defines it."""
    if element is None:
        return None
    roll, pitch, yaw = _numbers(element.get("rpy"), "0 0 0", 3)
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    matrix = np.eye(4)
    matrix[:3, :3] = [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                      [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                      [-sp, cp * sr, cp * cr]]
    matrix[:3, 3] = _numbers(element.get("xyz"), "0 0 0", 3)
    return matrix


def _shape(element: ET.Element) -> Shape:
    geometry = element.find("geometry")
    box = None if geometry is None else geometry.find("box")
    mesh = None if geometry is None else geometry.find("mesh")
    size = None if box is None else _numbers(box.get("size"), "0 0 0", 3)
    return Shape(_origin(element.find("origin")), Geometry(
        box=None if size is None else Box((float(size[0]), float(size[1]), float(size[2]))),
        mesh=None if mesh is None else Mesh(mesh.get("filename", ""))))


def _inertial(element: ET.Element | None) -> Inertial | None:
    if element is None:
        return None
    mass = element.find("mass")
    tensor = element.find("inertia")
    value = {key: float(tensor.get(key, "0")) if tensor is not None else 0.0
             for key in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
    inertia = np.array([[value["ixx"], value["ixy"], value["ixz"]],
                        [value["ixy"], value["iyy"], value["iyz"]],
                        [value["ixz"], value["iyz"], value["izz"]]])
    return Inertial(0.0 if mass is None else float(mass.get("value", "0")), inertia,
                    _origin(element.find("origin")))


def _link(element: ET.Element) -> Link:
    return Link(element.get("name", ""), _inertial(element.find("inertial")),
                [_shape(e) for e in element.findall("visual")], [_shape(e) for e in element.findall("collision")])


def _joint(element: ET.Element) -> Joint:
    parent, child, axis = element.find("parent"), element.find("child"), element.find("axis")
    name = element.get("name")
    if not name or parent is None or child is None or not parent.get("link") or not child.get("link"):
        raise ValueError(f"joint '{name or '?'}' lacks a name, a <parent link> or a <child link>")
    return Joint(name, element.get("type", ""), str(parent.get("link")), str(child.get("link")),
                 _origin(element.find("origin")),
                 _numbers(None if axis is None else axis.get("xyz"), "1 0 0", 3))
