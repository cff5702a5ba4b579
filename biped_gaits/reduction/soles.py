"""The sole of a humanoid's foot from its geometry: boxes, spheres, cylinders and meshes.

The foot is every link merged into the foot segment (the ankle pitch link and all below it). Its collision shapes
are read, or its visual shapes where it has no collision shape that can be read. Each shape gives the points
that can touch the ground, in the link frame and then at the posture in the root frame: a box its 8 corners, a
sphere its lowest point, a cylinder the lowest point and the front- and back-most points of its two rims, a mesh
its vertices (scaled by ``<mesh scale>``; a Collada file's ``<unit meter>`` and ``<up_axis>`` applied, so a
``Y_UP`` file stands up). The sole is the band of those points within ``SOLE_BAND`` of the lowest: its height is
the lowest point's, the toe the band's front-most point, the heel its back-most one. For a box that is the
middle of its front-bottom and back-bottom edges, as for the hand-written URDFs (``biped.sole_edges``).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..robot.urdf_checks import mesh_path

SOLE_BAND = 0.005
"""Height of the band above the lowest point of the foot whose points form the sole, m."""
UP_AXES = {"X_UP": np.array([[0.0, -1.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]]),
           "Y_UP": np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]]),
           "Z_UP": np.eye(3)}
"""The rotation from a Collada file's axes to Z_UP (x right, z up), by its ``<up_axis>`` (COLLADA 1.4, 5-17)."""


@dataclass(frozen=True)
class Sole:
    """A foot's sole in the sagittal frame (x forward, z up), from the ankle, m.

    Attributes:
        toe_x, heel_x: the toe's and the heel's x (the heel's is usually negative).
        height: the ankle's height above the sole (positive).
        width: the band's lateral extent (display only; 0 when unknown).
        source: where it comes from, e.g. "collision box of leg_left_6_link" or "--sole".
    """

    toe_x: float
    heel_x: float
    height: float
    width: float
    source: str


@dataclass(frozen=True)
class ShapePoints:
    """The ground-touching points (n, 3) of one shape, in the root frame at the posture, m, and what it is."""

    points: np.ndarray
    kind: str
    link: str


def _origin(element: ET.Element | None) -> np.ndarray:
    """The 4×4 transform of an ``<origin xyz rpy>`` (identity when absent)."""
    pose = np.eye(4)
    if element is None:
        return pose
    x, y, z = (float(v) for v in element.get("xyz", "0 0 0").split())
    roll, pitch, yaw = (float(v) for v in element.get("rpy", "0 0 0").split())
    rx = np.array([[1, 0, 0], [0, math.cos(roll), -math.sin(roll)], [0, math.sin(roll), math.cos(roll)]])
    ry = np.array([[math.cos(pitch), 0, math.sin(pitch)], [0, 1, 0], [-math.sin(pitch), 0, math.cos(pitch)]])
    rz = np.array([[math.cos(yaw), -math.sin(yaw), 0], [math.sin(yaw), math.cos(yaw), 0], [0, 0, 1]])
    pose[:3, :3] = rz @ ry @ rx
    pose[:3, 3] = (x, y, z)
    return pose


def collada_axes(path: Path) -> np.ndarray:
    """The 3×3 map from a Collada file's coordinates to metres in Z_UP axes (``<unit meter>``, ``<up_axis>``)."""
    scale, rotation = 1.0, UP_AXES["Z_UP"]
    for _, element in ET.iterparse(path):
        tag = element.tag.rsplit("}", 1)[-1]
        if tag == "unit":
            scale = float(element.get("meter", "1"))
        elif tag == "up_axis":
            rotation = UP_AXES.get((element.text or "").strip(), rotation)
        elif tag == "asset":
            break
    return scale * rotation


def mesh_vertices(path: Path) -> np.ndarray:
    """The vertices (n, 3) of a mesh file (STL, OBJ, Collada, ...) in its own axes, m, Collada's made Z_UP.

    Raises:
        ValueError: trimesh cannot read the file or it has no vertices.
    """
    import trimesh  # here: it takes half a second to import, and only meshes need it

    try:
        mesh = trimesh.load(str(path), force="mesh")
    except Exception as error:  # trimesh raises many types for unreadable files
        raise ValueError(f"trimesh cannot read it ({error})") from error
    vertices = np.asarray(getattr(mesh, "vertices", np.zeros((0, 3))), dtype=float)
    if not len(vertices):
        raise ValueError("it has no vertices")
    if path.suffix.lower() == ".dae":
        vertices = vertices @ collada_axes(path).T
    return vertices


def _local_points(geometry: ET.Element, urdf: Path) -> tuple[np.ndarray, str] | None:
    """The candidate points of a box or mesh in its shape frame, and its kind; None for other geometries."""
    if geometry.tag == "box":
        size = np.array([float(v) for v in geometry.get("size", "0 0 0").split()])
        corners = np.array([[sx, sy, sz] for sx in (-0.5, 0.5) for sy in (-0.5, 0.5) for sz in (-0.5, 0.5)])
        return corners * size, "box"
    if geometry.tag == "mesh":
        found = mesh_path(geometry.get("filename", ""), urdf)
        if found is None:
            return None
        scale = np.array([float(v) for v in geometry.get("scale", "1 1 1").split()])
        try:
            return mesh_vertices(found) * scale, f"mesh {found.name}"
        except ValueError:
            return None
    return None


def _round_points(geometry: ET.Element, pose: np.ndarray) -> tuple[np.ndarray, str] | None:
    """The lowest (and, for a cylinder, front- and back-most rim) points of a sphere or cylinder, root frame."""
    centre, radius = pose[:3, 3], float(geometry.get("radius", "0"))
    down = np.array([0.0, 0.0, -1.0])
    if geometry.tag == "sphere":
        return (centre + radius * down)[None, :], "sphere"
    if geometry.tag != "cylinder":
        return None
    axis = pose[:3, 2]
    rims = [centre + s * 0.5 * float(geometry.get("length", "0")) * axis for s in (-1.0, 1.0)]
    points = []
    for direction in (down, np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])):
        across = direction - (direction @ axis) * axis  # the direction's part in the rim's plane
        if np.linalg.norm(across) > 1e-9:
            across /= np.linalg.norm(across)
            points += [rim + sign * radius * across for rim in rims for sign in (1.0, -1.0)]
    return np.array(points), "cylinder"


def shape_points(links: dict[str, np.ndarray], elements: dict[str, ET.Element], urdf: Path,
                 kind: str) -> list[ShapePoints]:
    """The readable ``kind`` ("collision" or "visual") shapes of the links, placed at the posture.

    Args:
        links: each link's 4×4 placement in the root frame at the posture.
        elements: each link's ``<link>`` element.
        urdf: the URDF's path (mesh files are found from it).
        kind: ``collision`` or ``visual``.
    """
    found = []
    for name, placement in links.items():
        for shape in elements[name].findall(kind):
            geometry = shape.find("geometry")
            if geometry is None or not len(geometry):
                continue
            pose = placement @ _origin(shape.find("origin"))
            local = _local_points(geometry[0], urdf)
            if local is not None:
                points, what = local[0] @ pose[:3, :3].T + pose[:3, 3], local[1]
            elif (round_ := _round_points(geometry[0], pose)) is not None:
                points, what = round_
            else:
                continue
            found.append(ShapePoints(points, what, name))
    return found


def sole_from_points(shapes: list[ShapePoints], ankle: np.ndarray, forward: np.ndarray,
                     kind: str) -> Sole:
    """The sole from the shapes' points, in the frame x = ``forward``, z up, from the ``ankle`` (root frame, m)."""
    lateral = np.cross([0.0, 0.0, 1.0], forward)
    relative = np.vstack([s.points for s in shapes]) - ankle
    x, y, z = relative @ forward, relative @ lateral, relative[:, 2]
    band = z <= z.min() + SOLE_BAND
    owners = np.concatenate([[i] * len(s.points) for i, s in enumerate(shapes)])[band]
    kinds = sorted({shapes[i].kind for i in owners})
    plural = "s" if len(set(owners)) > 1 and kinds in (["box"], ["sphere"], ["cylinder"]) else ""
    source = f"{kind} {', '.join(kinds)}{plural} of {', '.join(sorted({shapes[i].link for i in owners}))}"
    return Sole(toe_x=float(x[band].max()), heel_x=float(x[band].min()), height=float(-z.min()),
                width=float(y[band].max() - y[band].min()), source=source)
