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

import math

import numpy as np

from . import linear
from .biped import Biped, Leg
from .contact import Contact, constraint_drift, constraint_jacobian, update_drifts, update_kinematics

COORDINATES = ("back_pitch", "front_pitch", "back_knee", "front_knee", "torso_pitch")
"""Coordinates of the double-contact chart besides the step length (rad)."""


def other(side: str) -> str:
    """The other leg."""
    return "right" if side == "left" else "left"


OMEGA = np.array([[0.0, 1.0], [-1.0, 0.0]])
"""``Ω (x, z) = (z, −x)``: ``e_y × r`` in the plane, and ``d/dθ rotate(θ, r) = Ω rotate(θ, r)``."""


def rotate(angle: float, vector: np.ndarray) -> np.ndarray:
    """Rotate a planar (x, z) vector by ``angle`` about +y (positive turns +x towards −z)."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([c * vector[0] + s * vector[1], -s * vector[0] + c * vector[1]])


def direction(angle: float) -> np.ndarray:
    """Unit vector of a segment at ``angle`` (0 straight down, positive swings backward)."""
    return np.array([-math.sin(angle), -math.cos(angle)])


def leg_reach(leg: Leg, knee: float) -> tuple[float, float]:
    """Hip-to-ankle distance (m) and its angle from the thigh (rad) for a knee angle (rad)."""
    relative = knee + leg.shank_angle0 - leg.thigh_angle0
    along = leg.thigh + leg.shank * math.cos(relative)
    across = leg.shank * math.sin(relative)
    return math.hypot(along, across), math.atan2(across, along)


def leg_vector(leg: Leg, thigh_angle: float, knee: float) -> np.ndarray:
    """Hip-to-ankle vector (x, z) for an absolute thigh angle and a knee angle (rad)."""
    shank_angle = thigh_angle + knee + leg.shank_angle0 - leg.thigh_angle0
    return leg.thigh * direction(thigh_angle) + leg.shank * direction(shank_angle)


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


def _leg_joints(leg: Leg, base_pitch: float, hip_to_ankle: np.ndarray, knee: float, foot_pitch: float) -> tuple:
    """Hip, knee and ankle angles of a leg whose hip-to-ankle vector and foot pitch are given."""
    gamma = math.atan2(-hip_to_ankle[0], -hip_to_ankle[1])
    _, offset = leg_reach(leg, knee)
    hip = gamma - offset - base_pitch - leg.thigh_angle0
    return hip, knee, foot_pitch - base_pitch - hip - knee


def stance_configuration(biped: Biped, side: str, foot_pitch: float, joints: np.ndarray, toe_x: float) -> np.ndarray:
    """Configuration (9,) of a single support on leg ``side``.

    The stance toe is at ``(toe_x, 0)``, the stance foot at ``foot_pitch`` (0 flat), the joint angles (6,) are
    given in ``biped.joint_names`` order.
    """
    q = np.zeros(biped.model.nq)
    q[3:] = joints
    leg = biped.legs[side]
    base_pitch = foot_pitch - q[leg.joints].sum()
    ankle = np.array([toe_x, 0.0]) - rotate(foot_pitch, leg.toe_from_ankle)
    thigh_angle = base_pitch + q[leg.hip] + leg.thigh_angle0
    hip = ankle - leg_vector(leg, thigh_angle, q[leg.knee])
    q[:2] = hip - rotate(base_pitch, leg.hip_point)
    q[2] = base_pitch
    return q


def double_contact_configuration(
    biped: Biped, back: str, step: float, chart: np.ndarray
) -> tuple[np.ndarray, float]:
    """Configuration with the back toe at its flat-stance place and the front heel ``step`` further on.

    The back foot of leg ``back`` stood flat with its ankle at x = 0 (toe at ``l_d``); the front foot's heel is
    where it will be when the front foot is flat with its ankle at ``x = step``.

    Args:
        biped: the robot.
        back: the back (stance) leg.
        step: step length d, m.
        chart: (5,) ``COORDINATES``: back and front foot pitch, back and front knee, torso pitch (rad).

    Returns:
        ``(q, margin)``: the configuration and the circle-crossing margin ``h²`` (m², > 0 where the legs can
        reach; at ``margin <= 0`` the legs cannot reach and ``q`` places the hip on the line of the ankles).

    """
    back_pitch, front_pitch, back_knee, front_knee, torso_pitch = chart
    rear, fore = biped.legs[back], biped.legs[other(back)]
    back_ankle, front_ankle, c1, c2, r1, r2 = _hip_circles(biped, back, step, chart)
    between = c2 - c1
    distance = math.hypot(*between)
    unit = between / distance
    along = (distance**2 + r1**2 - r2**2) / (2.0 * distance)
    margin = r1**2 - along**2
    height = math.sqrt(max(margin, 0.0))
    base = c1 + along * unit + height * np.array([-unit[1], unit[0]])
    q = np.zeros(biped.model.nq)
    q[:2], q[2] = base, torso_pitch
    legs = ((rear, back_ankle, back_knee, back_pitch), (fore, front_ankle, front_knee, front_pitch))
    for leg, ankle, knee, pitch in legs:
        hip_point = base + rotate(torso_pitch, leg.hip_point)
        q[leg.joints] = _leg_joints(leg, torso_pitch, ankle - hip_point, knee, pitch)
    return q, float(margin)


def _hip_circles(biped: Biped, back: str, step: float, chart: np.ndarray) -> tuple:
    """Ankles (x, z) of the double-contact chart and the circles the hip lies on: centres c1, c2, radii r1, r2."""
    back_pitch, front_pitch, back_knee, front_knee, torso_pitch = chart
    rear, fore = biped.legs[back], biped.legs[other(back)]
    back_ankle = np.array([rear.toe_from_ankle[0], 0.0]) - rotate(back_pitch, rear.toe_from_ankle)
    front_ankle = np.array([step + fore.heel_from_ankle[0], 0.0]) - rotate(front_pitch, fore.heel_from_ankle)
    r1, _ = leg_reach(rear, back_knee)
    r2, _ = leg_reach(fore, front_knee)
    c1 = back_ankle - rotate(torso_pitch, rear.hip_point)
    c2 = front_ankle - rotate(torso_pitch, fore.hip_point)
    return back_ankle, front_ankle, c1, c2, r1, r2


def reach_margin_gradient(biped: Biped, back: str, step: float, chart: np.ndarray) -> np.ndarray:
    """Gradient (6,) of the margin ``h²`` of ``double_contact_configuration`` with respect to (step, chart)."""
    back_pitch, front_pitch, back_knee, front_knee, torso_pitch = chart
    rear, fore = biped.legs[back], biped.legs[other(back)]
    _, _, c1, c2, r1, r2 = _hip_circles(biped, back, step, chart)
    d_c1, d_c2, d_r1, d_r2 = np.zeros((2, 6)), np.zeros((2, 6)), np.zeros(6), np.zeros(6)
    d_c1[:, 1] = -OMEGA @ rotate(back_pitch, rear.toe_from_ankle)
    d_c1[:, 5] = -OMEGA @ rotate(torso_pitch, rear.hip_point)
    d_c2[:, 0] = 1.0, 0.0
    d_c2[:, 2] = -OMEGA @ rotate(front_pitch, fore.heel_from_ankle)
    d_c2[:, 5] = -OMEGA @ rotate(torso_pitch, fore.hip_point)
    d_r1[3], d_r2[4] = _reach_slope(rear, back_knee, r1), _reach_slope(fore, front_knee, r2)
    between = c2 - c1
    distance = math.hypot(*between)
    d_distance = between @ (d_c2 - d_c1) / distance
    along = (distance**2 + r1**2 - r2**2) / (2.0 * distance)
    d_along = (distance * d_distance + r1 * d_r1 - r2 * d_r2) / distance - along * d_distance / distance
    return 2.0 * r1 * d_r1 - 2.0 * along * d_along


def _reach_slope(leg: Leg, knee: float, reach: float) -> float:
    """d(hip-to-ankle distance)/d(knee angle), m/rad (``leg_reach``)."""
    return -leg.thigh * leg.shank * math.sin(knee + leg.shank_angle0 - leg.thigh_angle0) / reach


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


def constrained_motion(
    biped: Biped, contacts: list[Contact], selectors: np.ndarray, q: np.ndarray, rates: np.ndarray,
    accelerations: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Velocity and acceleration (9,) at ``q`` with the contacts held and the selected rates given.

    One factorization of the constraint system serves both; leaves ``biped.data`` with the Jacobians and frame
    placements at ``q`` and the velocities at ``(q, v)``.
    """
    update_kinematics(biped, q)
    system = constraint_jacobian(biped, contacts, below=selectors)
    try:
        inverse = linear.inverse(system)
    except np.linalg.LinAlgError:
        inverse = np.linalg.pinv(system)
    held = system.shape[0] - len(rates)
    v = inverse[:, held:] @ rates
    update_drifts(biped, q, v)
    a = inverse[:, held:] @ accelerations - inverse[:, :held] @ constraint_drift(biped, contacts)
    return v, a


def _solve(system: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Solve the square system, or in least squares where it is singular.

    The system is singular only at a degenerate chart (the legs aligned, ``margin = 0``); the least-squares
    solution keeps the evaluation finite while the ``reach`` constraint reports the problem.
    """
    try:
        return linear.solve(system, rhs)
    except np.linalg.LinAlgError:
        return np.linalg.lstsq(system, rhs, rcond=None)[0]
