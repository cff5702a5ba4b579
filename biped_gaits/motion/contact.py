"""Contacts of a planar biped with the ground: which points are held, their Jacobians and drifts.

A contact holds either a point (a toe or a heel: its x and z, 2 rows) or a whole foot (the foot flat on the
ground: x, z and pitch of a sole frame, 3 rows). Rows are planar: of Pinocchio's 6-D quantities expressed
in ``LOCAL_WORLD_ALIGNED`` we keep ``vx, vz, ωy``.

The functions read kinematic quantities from ``biped.data``: call ``update_kinematics`` first.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
import pinocchio as pin

from ..robot.biped import Biped

PLANAR_ROWS = np.array([0, 2, 4])
"""Rows ``vx, vz, ωy`` of a 6-D spatial quantity."""
PLANAR_SLICE = slice(0, 5, 2)
"""The same rows as a slice: a view, for arrays Pinocchio returns as its own (Jacobians, derivatives)."""
LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


@dataclass(frozen=True)
class Contact:
    """A held contact: ``frame`` (Pinocchio frame id) of link ``body``; ``flat`` holds the foot's pitch too."""

    frame: int
    body: str
    flat: bool

    @property
    def rows(self) -> int:
        """Number of constraint rows: 3 for a flat foot, 2 for a point."""
        return 3 if self.flat else 2


def point_contact(biped: Biped, side: str, point: str) -> Contact:
    """The toe or heel (``point``) of the foot of leg ``side`` held as a point."""
    leg = biped.legs[side]
    frame = leg.toe_frame if point == "toe" else leg.heel_frame
    return Contact(frame, _frame_name(biped.model, leg.foot_frame), flat=False)


def flat_contact(biped: Biped, side: str) -> Contact:
    """The foot of leg ``side`` flat on the ground, held at its toe frame (x, z, pitch)."""
    leg = biped.legs[side]
    return Contact(leg.toe_frame, _frame_name(biped.model, leg.foot_frame), flat=True)


@cache
def _frame_name(model: pin.Model, frame: int) -> str:
    """A frame's name (``model.frames[frame]`` copies the whole frame: a few µs at every sample)."""
    return model.frames[frame].name


ZERO_ACCELERATION = np.zeros(9)
ZERO_ACCELERATION.setflags(write=False)
"""``a = 0`` (9,) for the drifts, shared (read-only)."""


def update_kinematics(biped: Biped, q: np.ndarray, v: np.ndarray | None = None) -> None:
    """Placements, joint Jacobians and (with ``v``) velocities and zero-acceleration drifts of every frame."""
    model, data = biped.model, biped.data
    if v is not None:
        pin.forwardKinematics(model, data, q, v, ZERO_ACCELERATION)
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)


def frame_position(biped: Biped, frame: int) -> np.ndarray:
    """World (x, z) of a frame's origin, m."""
    return biped.data.oMf[frame].translation[::2].copy()


def frame_pitch(biped: Biped, frame: int) -> float:
    """World pitch of a frame (rotation about +y), rad."""
    rotation = biped.data.oMf[frame].rotation
    return float(np.arctan2(rotation[0, 2], rotation[0, 0]))


def frame_jacobian(biped: Biped, frame: int) -> np.ndarray:
    """(3, 9) Jacobian of ``vx, vz, ωy`` of a frame's origin."""
    return pin.getFrameJacobian(biped.model, biped.data, frame, LWA)[PLANAR_SLICE]


def point_jacobian(biped: Biped, frame: int, offset: np.ndarray | None = None) -> np.ndarray:
    """(2, 9) Jacobian of the velocity of a point fixed to the frame's body, ``offset`` (x, z) from its origin."""
    jacobian = frame_jacobian(biped, frame)
    if offset is None:
        return jacobian[:2]
    # v_p = v_o + ω × r with ω = ω_y e_y and r = (r_x, 0, r_z): (r_z ω_y, -r_x ω_y).
    return jacobian[:2] + np.outer([offset[1], -offset[0]], jacobian[2])


def frame_drift(biped: Biped, frame: int) -> np.ndarray:
    """``J̇ v`` of ``vx, vz, ωy``: the classical acceleration of the frame origin when ``a = 0`` (3,)."""
    return pin.getFrameClassicalAcceleration(biped.model, biped.data, frame, LWA).vector[PLANAR_ROWS]


def constraint_jacobian(biped: Biped, contacts: list[Contact], below: np.ndarray | None = None) -> np.ndarray:
    """Stacked (m, 9) Jacobian of the held contacts (3 rows per flat foot, 2 per point), then the rows ``below``."""
    rows = sum(c.rows for c in contacts)
    stacked = np.empty((rows if below is None else rows + len(below), biped.model.nv))
    row = 0
    for c in contacts:
        stacked[row:row + c.rows] = frame_jacobian(biped, c.frame)[: c.rows]
        row += c.rows
    if below is not None:
        stacked[rows:] = below
    return stacked


def constraint_drift(biped: Biped, contacts: list[Contact]) -> np.ndarray:
    """Stacked ``J̇ v`` of the held contacts (needs ``update_kinematics`` with ``v``)."""
    if len(contacts) == 1:
        return frame_drift(biped, contacts[0].frame)[: contacts[0].rows]
    return np.concatenate([frame_drift(biped, c.frame)[: c.rows] for c in contacts])
