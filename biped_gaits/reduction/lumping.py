"""Locking a humanoid at its posture and merging its links into the seven segments of the planar biped.

Every joint but the six kept ones is locked at the posture; every link is merged into the segment of the nearest
kept joint above it, or into the torso where there is none (the pelvis, the upper body, the hip yaw and roll
links). Links on fixed joints and massless links are merged the same way (Pinocchio lumps them into the link
above). A segment's mass is the sum of its links' masses, its mass centre the (x, z) of their common mass centre
in the sagittal frame (the lateral coordinate is dropped), its inertia the one about the lateral axis at that
centre (parallel-axis theorem: ``Σ (I_yy,i + m_i ((x_i − x)² + (z_i − z)²))``).

The planar biped stands with straight legs at q = 0: a segment that is not straight below its joint at the
posture (the thigh from hip to knee, the shank from knee to ankle) is turned straight, its mass centre with it,
and its joint angles are offset by the same angle (``Leg`` angles of ``biped``: 0 straight down, positive
swinging backward). The foot keeps its posture orientation: its sole is flat at q = 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..robot.planar_urdf import Body


@dataclass(frozen=True)
class Frame:
    """The sagittal frame in the root link's: ``forward`` (x), ``lateral`` (y, = z × forward), z up."""

    forward: np.ndarray
    lateral: np.ndarray

    def plane(self, vector: np.ndarray) -> np.ndarray:
        """The (x, z) of a root-frame vector (m) in the sagittal plane."""
        return np.array([float(vector @ self.forward), float(vector[2])])


def segment_of(model: pin.Model, kept: dict[int, str]) -> list[str]:
    """For every joint of ``model``, the segment it is merged into: its nearest kept ancestor's, else the torso."""
    names = ["torso"] * model.njoints
    for joint in range(1, model.njoints):
        names[joint] = kept.get(joint, names[model.parents[joint]])
    return names


def lumped(model: pin.Model, data: pin.Data, segments: list[str]) -> dict[str, pin.Inertia]:
    """The root-frame spatial inertia of each segment at the posture (``data`` after forward kinematics)."""
    total: dict[str, pin.Inertia] = {}
    for joint in range(1, model.njoints):
        inertia = data.oMi[joint].act(model.inertias[joint])
        name = segments[joint]
        total[name] = total[name] + inertia if name in total else inertia
    return total


def angle(vector: np.ndarray) -> float:
    """The angle of a planar (x, z) direction: 0 straight down, positive swinging backward (rad)."""
    return math.atan2(-float(vector[0]), -float(vector[1]))


def rotated(vector: np.ndarray, turn: float) -> np.ndarray:
    """A planar (x, z) vector turned by ``turn`` about the lateral axis (the ``angle`` convention), m."""
    c, s = math.cos(turn), math.sin(turn)
    return np.array([c * vector[0] + s * vector[1], -s * vector[0] + c * vector[1]])


def planar_body(inertia: pin.Inertia, origin: np.ndarray, frame: Frame, straighten: float = 0.0) -> Body:
    """A segment in the sagittal plane, its mass centre from ``origin`` (root frame, m), turned by −``straighten``.

    Args:
        inertia: the segment's root-frame spatial inertia.
        origin: its proximal joint (the hips' midpoint for the torso), root frame, m.
        frame: the sagittal frame.
        straighten: the segment's angle at the posture (rad): the planar segment stands straight.
    """
    com = rotated(frame.plane(inertia.lever - origin), -straighten)
    about_lateral = float(frame.lateral @ np.asarray(inertia.inertia) @ frame.lateral)
    return Body(mass=float(inertia.mass), com_x=float(com[0]), com_z=float(com[1]), inertia=about_lateral)
