"""Configurations and velocities that satisfy the contacts, from smooth coordinates.

**Stance charts.** In single support the six joint angles and the stance foot's pitch (0 when flat, > 0 when
the heel is up and the foot turns about its toe) give the whole configuration: the base follows from the
stance toe, which stays at ``x = toe_x, z = 0``.

**Double-contact chart.** With both feet on the ground (back foot flat or on its toe, front foot flat or on
its heel) the configuration is given by the step length ``d`` (ankle to ankle once both feet are flat), the
two foot pitches, the two **knee angles** and the torso pitch. Each knee angle fixes its leg's hip-to-ankle
distance, so the hip is the upper intersection of two circles about the ankles. This chart is smooth and
regular wherever the two circles cross, including at a fully stretched knee (DESIGN.md section 3: the
hip-height parametrization with an arccos inverse kinematics has an infinite derivative there and stalls
the solver).

**Velocities and accelerations** of a constrained motion solve one linear system: the held contacts
(``J v = 0``, ``J a = −J̇ v``) stacked with selector rows for the chosen coordinates (their rates are
given). Selector rows are exact linear functions of ``q``, so the system is the derivative of the chart.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

from ..robot.biped import Biped, Leg
from . import compiled
from .contact import LWA, PLANAR_ROWS, PLANAR_SLICE, ZERO_ACCELERATION, Contact, constraint_drift, constraint_jacobian

COORDINATES = ("back_pitch", "front_pitch", "back_knee", "front_knee", "torso_pitch")
"""Coordinates of the double-contact chart besides the step length (rad)."""


def other(side: str) -> str:
    """The other leg."""
    return "right" if side == "left" else "left"


OMEGA = np.array([[0.0, 1.0], [-1.0, 0.0]])
"""``Ω (x, z) = (z, −x)``: ``e_y × r`` in the plane, and ``d/dθ rotate(θ, r) = Ω rotate(θ, r)``."""


Planar = tuple[Any, Any]
"""A planar (x, z) vector as its two components, each a float or an array over samples (``...``)."""


def rotate(angle: ArrayLike, vector: np.ndarray | Planar) -> Planar:
    """Rotate a planar (x, z) vector by ``angle`` about +y (positive turns +x towards −z); broadcasts."""
    c, s = np.cos(angle), np.sin(angle)
    x, z = vector
    return c * x + s * z, -s * x + c * z


def leg_reach(leg: Leg, knee: ArrayLike) -> Planar:
    """Hip-to-ankle distance (m) and its angle from the thigh (rad) for a knee angle (rad); broadcasts."""
    relative = np.asarray(knee) + (leg.shank_angle0 - leg.thigh_angle0)
    along = leg.thigh + leg.shank * np.cos(relative)
    across = leg.shank * np.sin(relative)
    return np.hypot(along, across), np.arctan2(across, along)


def leg_vector(leg: Leg, thigh_angle: ArrayLike, knee: ArrayLike) -> Planar:
    """Hip-to-ankle vector (x, z) for an absolute thigh angle and a knee angle (rad); broadcasts.

    The sum of the thigh and shank segments, each ``length · (−sin a, −cos a)`` at its angle ``a`` (0 straight
    down, positive swings backward).
    """
    shank_angle = np.add(thigh_angle, knee) + (leg.shank_angle0 - leg.thigh_angle0)
    return (-leg.thigh * np.sin(thigh_angle) - leg.shank * np.sin(shank_angle),
            -leg.thigh * np.cos(thigh_angle) - leg.shank * np.cos(shank_angle))


def foot_pitch_selector(biped: Biped, side: str) -> np.ndarray:
    """Row ``s`` with ``s @ q`` the world pitch of the foot of leg ``side`` (base pitch plus the leg's joints)."""
    row = np.zeros(biped.model.nv)
    row[2] = 1.0
    row[biped.legs[side].joints] = 1.0
    return row


def coordinate_selectors(biped: Biped, back: str) -> np.ndarray:
    """(5, 9) rows giving the double-contact chart coordinates ``COORDINATES`` as linear functions of q."""
    rows = np.zeros((5, biped.model.nv))
    rows[0] = foot_pitch_selector(biped, back)
    rows[1] = foot_pitch_selector(biped, other(back))
    rows[2, biped.legs[back].knee] = 1.0
    rows[3, biped.legs[other(back)].knee] = 1.0
    rows[4, 2] = 1.0
    return rows


def joint_selectors(biped: Biped, side: str) -> np.ndarray:
    """(7, 9) rows: the foot pitch of leg ``side`` and the six joints (the paper's q_r, section 2.1)."""
    return np.vstack([foot_pitch_selector(biped, side), np.eye(biped.model.nv)[3:]])


def _leg_joints(leg: Leg, base_pitch: np.ndarray, hip_to_ankle: Planar, knee: np.ndarray,
                foot_pitch: np.ndarray) -> tuple:
    """Hip, knee and ankle angles of a leg whose hip-to-ankle vector and foot pitch are given (broadcasts)."""
    gamma = np.arctan2(-hip_to_ankle[0], -hip_to_ankle[1])
    _, offset = leg_reach(leg, knee)
    hip = gamma - offset - base_pitch - leg.thigh_angle0
    return hip, knee, foot_pitch - base_pitch - hip - knee


def stance_configuration(biped: Biped, side: str, foot_pitch: ArrayLike, joints: np.ndarray,
                         toe_x: float) -> np.ndarray:
    """Configurations (..., 9) of a single support on leg ``side``.

    The stance toe is at ``(toe_x, 0)``, the stance foot at ``foot_pitch`` (...) (0 flat), the joint angles
    (..., 6) are given in ``biped.joint_names`` order; leading (sample) dimensions broadcast.
    """
    joints = np.asarray(joints, dtype=float)
    q = np.empty((*joints.shape[:-1], biped.model.nq))
    q[..., 3:] = joints
    leg = biped.legs[side]
    hip, knee = q[..., leg.hip], q[..., leg.knee]
    base_pitch = foot_pitch - (hip + knee + q[..., leg.ankle])
    toe_x_offset, toe_z_offset = rotate(foot_pitch, leg.toe_from_ankle)
    thigh_x, thigh_z = leg_vector(leg, base_pitch + hip + leg.thigh_angle0, knee)
    hip_x, hip_z = rotate(base_pitch, leg.hip_point)
    q[..., 0] = toe_x - toe_x_offset - thigh_x - hip_x
    q[..., 1] = 0.0 - toe_z_offset - thigh_z - hip_z
    q[..., 2] = base_pitch
    return q


def double_contact_configuration(
    biped: Biped, back: str, step: float, chart: np.ndarray
) -> tuple[np.ndarray, Any]:
    """Configurations with the back toe at its flat-stance place and the front heel ``step`` further on.

    The back foot of leg ``back`` stood flat with its ankle at x = 0 (toe at ``l_d``); the front foot's heel is
    where it will be when the front foot is flat with its ankle at ``x = step``.

    Args:
        biped: the robot.
        back: the back (stance) leg.
        step: step length d, m.
        chart: (..., 5) ``COORDINATES``: back and front foot pitch, back and front knee, torso pitch (rad);
            leading (sample) dimensions broadcast.

    Returns:
        ``(q, margin)``: the configurations (..., 9) and the circle-crossing margins ``h²`` (...) (m², > 0 where
        the legs can reach; at ``margin <= 0`` the legs cannot reach and ``q`` places the hip on the line of the
        ankles).

    """
    chart = np.asarray(chart, dtype=float)
    rear, fore = biped.legs[back], biped.legs[other(back)]
    core = compiled.core()
    if core is not None:
        q, margin = core.double_contact_configuration(compiled.leg_geometry(rear), compiled.leg_geometry(fore),
                                                      biped.model.nq, float(step), chart.reshape(-1, 5))
        return q.reshape(*chart.shape[:-1], biped.model.nq), margin.reshape(chart.shape[:-1])
    back_pitch, front_pitch, back_knee, front_knee, torso_pitch = np.moveaxis(chart, -1, 0)
    back_ankle, front_ankle, c1, c2, r1, r2 = _hip_circles(biped, back, step, chart)
    between_x, between_z = c2[0] - c1[0], c2[1] - c1[1]
    distance = np.hypot(between_x, between_z)
    unit_x, unit_z = between_x / distance, between_z / distance
    along = (distance**2 + r1**2 - r2**2) / (2.0 * distance)
    margin = r1**2 - along**2
    height = np.sqrt(np.maximum(margin, 0.0))
    base = (c1[0] + along * unit_x + height * -unit_z, c1[1] + along * unit_z + height * unit_x)
    q = np.empty((*chart.shape[:-1], biped.model.nq))
    q[..., 0], q[..., 1], q[..., 2] = base[0], base[1], torso_pitch
    legs = ((rear, back_ankle, back_knee, back_pitch), (fore, front_ankle, front_knee, front_pitch))
    for leg, ankle, knee, pitch in legs:
        hip_x, hip_z = rotate(torso_pitch, leg.hip_point)
        hip_to_ankle = ankle[0] - (base[0] + hip_x), ankle[1] - (base[1] + hip_z)
        q[..., leg.hip], q[..., leg.knee], q[..., leg.ankle] = _leg_joints(leg, torso_pitch, hip_to_ankle, knee,
                                                                           pitch)
    return q, margin


def _hip_circles(biped: Biped, back: str, step: float, chart: np.ndarray) -> tuple:
    """Ankles (x, z) of the double-contact chart and the circles the hip lies on: centres c1, c2, radii r1, r2.

    Each point a ``Planar`` pair, each component with the chart's leading dimensions.
    """
    back_pitch, front_pitch, back_knee, front_knee, torso_pitch = np.moveaxis(chart, -1, 0)
    rear, fore = biped.legs[back], biped.legs[other(back)]
    toe_x, toe_z = rotate(back_pitch, rear.toe_from_ankle)
    heel_x, heel_z = rotate(front_pitch, fore.heel_from_ankle)
    back_ankle = (rear.toe_from_ankle[0] - toe_x, 0.0 - toe_z)
    front_ankle = (step + fore.heel_from_ankle[0] - heel_x, 0.0 - heel_z)
    r1, _ = leg_reach(rear, back_knee)
    r2, _ = leg_reach(fore, front_knee)
    rear_hip, fore_hip = rotate(torso_pitch, rear.hip_point), rotate(torso_pitch, fore.hip_point)
    c1 = (back_ankle[0] - rear_hip[0], back_ankle[1] - rear_hip[1])
    c2 = (front_ankle[0] - fore_hip[0], front_ankle[1] - fore_hip[1])
    return back_ankle, front_ankle, c1, c2, r1, r2


def reach_margin_gradient(biped: Biped, back: str, step: float, chart: np.ndarray) -> np.ndarray:
    """Gradient (..., 6) of the margin ``h²`` of ``double_contact_configuration`` with respect to (step, chart)."""
    chart = np.asarray(chart, dtype=float)
    rear, fore = biped.legs[back], biped.legs[other(back)]
    core = compiled.core()
    if core is not None:
        gradient = core.reach_margin_gradient(compiled.leg_geometry(rear), compiled.leg_geometry(fore), float(step),
                                              chart.reshape(-1, 5))
        return gradient.reshape(*chart.shape[:-1], 6)
    back_pitch, front_pitch, back_knee, front_knee, torso_pitch = np.moveaxis(chart, -1, 0)
    _, _, c1, c2, r1, r2 = _hip_circles(biped, back, step, chart)
    between_x, between_z = c2[0] - c1[0], c2[1] - c1[1]
    # ∂(c2 − c1) per variable, of which (step, chart) moves which centre: ∂rotate(θ, r)/∂θ = Ω rotate(θ, r), and
    # the centres move against their ankle-to-hip offsets.
    toe, heel = rotate(back_pitch, rear.toe_from_ankle), rotate(front_pitch, fore.heel_from_ankle)
    rear_hip, fore_hip = rotate(torso_pitch, rear.hip_point), rotate(torso_pitch, fore.hip_point)
    zero = np.zeros(chart.shape[:-1])
    d_between = ((zero + 1.0, zero), (toe[1], -toe[0]), (-heel[1], heel[0]), (zero, zero), (zero, zero),
                 (rear_hip[1] - fore_hip[1], fore_hip[0] - rear_hip[0]))
    d_r1 = (zero, zero, zero, _reach_slope(rear, back_knee, r1), zero, zero)
    d_r2 = (zero, zero, zero, zero, _reach_slope(fore, front_knee, r2), zero)
    distance = np.hypot(between_x, between_z)
    along = (distance**2 + r1**2 - r2**2) / (2.0 * distance)
    gradient = np.empty((*chart.shape[:-1], 6))
    for i, ((dx, dz), dr1, dr2) in enumerate(zip(d_between, d_r1, d_r2, strict=True)):
        d_distance = (between_x * dx + between_z * dz) / distance
        d_along = (distance * d_distance + r1 * dr1 - r2 * dr2) / distance - along * d_distance / distance
        gradient[..., i] = 2.0 * r1 * dr1 - 2.0 * along * d_along
    return gradient


def _reach_slope(leg: Leg, knee: np.ndarray, reach: np.ndarray) -> np.ndarray:
    """d(hip-to-ankle distance)/d(knee angle), m/rad (``leg_reach``)."""
    return -leg.thigh * leg.shank * np.sin(knee + leg.shank_angle0 - leg.thigh_angle0) / reach


def constrained_velocity(
    biped: Biped, contacts: list[Contact], selectors: np.ndarray, rates: np.ndarray
) -> np.ndarray:
    """Velocity (9,) with the contacts held and ``selectors @ v = rates``.

    Reads the Jacobians of ``biped.data``: call ``contact.update_kinematics(biped, q)`` first. The rows of the
    contacts and the selectors must number 9 together.
    """
    system = constraint_jacobian(biped, contacts, below=selectors)
    rhs = np.concatenate([np.zeros(system.shape[0] - len(rates)), rates])
    return _solve(system, rhs)


def constrained_acceleration(
    biped: Biped, contacts: list[Contact], selectors: np.ndarray, accelerations: np.ndarray
) -> np.ndarray:
    """Acceleration (9,) with ``J a + J̇ v = 0`` and ``selectors @ a = accelerations``.

    Needs ``contact.update_kinematics(biped, q, v)`` for the drift ``J̇ v``.
    """
    system = constraint_jacobian(biped, contacts, below=selectors)
    rhs = np.concatenate([-constraint_drift(biped, contacts), accelerations])
    return _solve(system, rhs)


@dataclass(frozen=True)
class HeldMotion:
    """Velocities and accelerations (N, 9) of N samples with the contacts held, and what the pass read on the way.

    ``jacobian`` (N, m, 9): the held contacts' rows (``contact.constraint_jacobian``); ``points`` (N, F, 2): the
    world (x, z) of the frames asked for, m; ``point_jacobians`` (N, F, 2, 9): their (x, z) Jacobians, when asked.
    """

    v: np.ndarray
    a: np.ndarray
    jacobian: np.ndarray
    points: np.ndarray
    recorded_point_jacobians: np.ndarray | None

    @property
    def point_jacobians(self) -> np.ndarray:
        """The (x, z) Jacobians (N, F, 2, 9) of the frames asked for (``held_motion(..., point_jacobians=True)``)."""
        if self.recorded_point_jacobians is None:
            raise ValueError("the points' Jacobians were not recorded: call held_motion(..., point_jacobians=True)")
        return self.recorded_point_jacobians


def held_motion(
    biped: Biped, contacts: list[Contact], selectors: np.ndarray, q: np.ndarray, rates: np.ndarray,
    accelerations: np.ndarray, points: tuple[int, ...] = (), point_jacobians: bool = False,
) -> HeldMotion:
    """Velocities and accelerations at the samples ``q`` (N, 9) with the contacts held and the selected rates given.

    Two passes of Pinocchio over the samples: the Jacobians at ``q`` (and the frames ``points``), then the drifts
    ``J̇ v`` at ``(q, v)``; each pass's constraint systems are solved at once. Leaves ``biped.data`` at the last
    sample.
    """
    # The rows of ``contact.constraint_jacobian`` and ``constraint_drift``, written in place: calling them per
    # sample (after ``update_kinematics``) made a gait-6 evaluation 7 % slower (6.8 → 7.3 ms).
    model, data = biped.model, biped.data
    n, rows = len(q), sum(c.rows for c in contacts)
    firsts = np.cumsum([0] + [c.rows for c in contacts])[:-1].tolist()
    held = [(c.frame, row, row + c.rows) for row, c in zip(firsts, contacts, strict=True)]
    system = np.empty((n, model.nv, model.nv))
    system[:, rows:] = selectors
    positions = np.empty((n, len(points), 2))
    position_jacobians = np.empty((n, len(points), 2, model.nv)) if point_jacobians else None
    for k in range(n):
        pin.computeJointJacobians(model, data, q[k])
        for frame, first, last in held:
            system[k, first:last] = pin.getFrameJacobian(model, data, frame, LWA)[PLANAR_SLICE][: last - first]
        if points:
            pin.updateFramePlacements(model, data)
            for i, frame in enumerate(points):
                positions[k, i] = data.oMf[frame].translation[::2]
                if position_jacobians is not None:
                    position_jacobians[k, i] = pin.getFrameJacobian(model, data, frame, LWA)[0:3:2]
    v = _solve_all(system, np.concatenate([np.zeros((n, rows)), rates], axis=1))
    drift = np.empty((n, rows))
    for k in range(n):
        pin.forwardKinematics(model, data, q[k], v[k], ZERO_ACCELERATION)
        for frame, first, last in held:
            drift[k, first:last] = pin.getFrameClassicalAcceleration(model, data, frame, LWA).vector[PLANAR_ROWS][
                : last - first]
    a = _solve_all(system, np.concatenate([-drift, accelerations], axis=1))
    return HeldMotion(v, a, system[:, :rows].copy(), positions, position_jacobians)


def _solve_all(systems: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Solve the square systems (N, k, k) for the right-hand sides (N, k); the singular ones in least squares."""
    try:
        return np.linalg.solve(systems, rhs[..., None])[..., 0]
    except np.linalg.LinAlgError:
        return np.array([_solve(system, b) for system, b in zip(systems, rhs, strict=True)])


def _solve(system: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Solve the square system, or in least squares where it is singular.

    The system is singular only at a degenerate chart (the legs aligned, ``margin = 0``); the least-squares
    solution keeps the evaluation finite while the ``reach`` constraint reports the problem.
    """
    try:
        return np.linalg.solve(system, rhs)
    except np.linalg.LinAlgError:
        return np.linalg.lstsq(system, rhs, rcond=None)[0]
