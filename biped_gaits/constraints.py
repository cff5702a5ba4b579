"""Inequality constraints of section 3.4.1, each scaled to a natural unit, feasible where ``<= 0``.

Units: torques in units of their limits, joint velocities in units of theirs, joint positions in units of
their range, forces in units of the robot's weight, ZMP offsets in units of the foot length, heights in
units of the clearance height.
"""

from __future__ import annotations

import numpy as np

from .biped import Biped


def actuator_limits(robot: Biped, tau: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``|τ| ≤ τ_max`` and ``|q̇| ≤ q̇_max`` per joint: (N, 24)."""
    torque = tau / robot.torque_limit
    speed = v[:, 3:] / robot.velocity_limit
    return np.hstack([torque - 1.0, -torque - 1.0, speed - 1.0, -speed - 1.0])


def joint_limits(robot: Biped, q: np.ndarray) -> np.ndarray:
    """``lower ≤ q ≤ upper`` per joint (URDF ``<limit lower upper>``): (N, 12)."""
    span = robot.upper - robot.lower
    joints = q[:, 3:]
    return np.hstack([(joints - robot.upper) / span, (robot.lower - joints) / span])


def support_force(robot: Biped, force: np.ndarray, min_normal: float) -> np.ndarray:
    """No take-off (``fz ≥ min_normal``) and no sliding (``|fx| ≤ μ fz``) of a support: (N, 3)."""
    weight = robot.mass * robot.gravity
    fx, fz = force[:, 0], force[:, 1]
    mu = robot.friction
    return np.column_stack([(min_normal - fz) / weight, (fx - mu * fz) / weight, (-fx - mu * fz) / weight])


def centre_of_pressure(cop: np.ndarray, heel_x: float, toe_x: float) -> np.ndarray:
    """The ZMP inside the sole, ``heel ≤ x_cop ≤ toe`` (eq. (8)): (N, 2)."""
    length = toe_x - heel_x
    return np.column_stack([(cop - toe_x) / length, (heel_x - cop) / length])


def clearance(heights: np.ndarray, t: np.ndarray, window: tuple[float, float], height: float,
              ends: tuple[bool, bool]) -> np.ndarray:
    """Swing-foot points above ``height · sin(π (t − t0) / (t1 − t0))`` over the single support: (N', k).

    ``ends``: whether the first and the last sample are at the window's start and end. Those samples are left
    out: there the sinusoid is 0 and the points are on the ground by construction (rows ``0 − z`` that are 0
    to rounding whatever the parameters, whose linearization ``±1e-17 + 0 · d <= 0`` would be inconsistent).
    Which samples are left out depends on the phase's place in the half step only, not on the parameters.
    """
    phase, inside = _window_phase(t, window, ends)
    floor = height * np.sin(np.pi * np.clip(phase[inside], 0.0, 1.0))
    return (floor[:, None] - heights[inside]) / height


def clearance_samples(count: int, ends: tuple[bool, bool]) -> np.ndarray:
    """The samples (indices) of the rows of ``clearance`` out of ``count``: all but the ends on the window's ends."""
    return np.arange(int(ends[0]), count - int(ends[1]))


def _window_phase(t: np.ndarray, window: tuple[float, float], ends: tuple[bool, bool]) -> tuple[np.ndarray, np.ndarray]:
    """``(t − t0) / (t1 − t0)`` and the samples kept (``clearance_samples``)."""
    start, end = window
    inside = np.zeros(len(t), dtype=bool)
    inside[clearance_samples(len(t), ends)] = True
    return (t - start) / (end - start), inside


# Tangents (derivatives with respect to the n gait parameters, a trailing axis of length n) of the above.


def actuator_limits_tangent(robot: Biped, tau: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Tangent (N, 24, n) of ``actuator_limits`` from those of ``tau`` (N, 6, n) and ``v`` (N, 9, n)."""
    torque = tau / robot.torque_limit[:, None]
    speed = v[:, 3:] / robot.velocity_limit[:, None]
    return np.concatenate([torque, -torque, speed, -speed], axis=1)


def joint_limits_tangent(robot: Biped, q: np.ndarray) -> np.ndarray:
    """Tangent (N, 12, n) of ``joint_limits`` from that of ``q`` (N, 9, n)."""
    joints = q[:, 3:] / (robot.upper - robot.lower)[:, None]
    return np.concatenate([joints, -joints], axis=1)


def support_force_tangent(robot: Biped, force: np.ndarray) -> np.ndarray:
    """Tangent (N, 3, n) of ``support_force`` from that of the force (N, 2, n)."""
    fx, fz = force[:, 0], force[:, 1]
    mu = robot.friction
    return np.stack([-fz, fx - mu * fz, -fx - mu * fz], axis=1) / (robot.mass * robot.gravity)


def centre_of_pressure_tangent(cop: np.ndarray, heel_x: float, toe_x: float) -> np.ndarray:
    """Tangent (N, 2, n) of ``centre_of_pressure`` from that of the ZMP (N, n)."""
    return np.stack([cop, -cop], axis=1) / (toe_x - heel_x)


def clearance_tangent(heights: np.ndarray, t: np.ndarray, times: np.ndarray, window: tuple[float, float],
                      window_tangent: np.ndarray, height: float, ends: tuple[bool, bool]) -> np.ndarray:
    """Tangent (N', k, n) of ``clearance`` from those of the heights (N, k, n), times (N, n), window (2, n)."""
    start, end = window
    phase, inside = _window_phase(t, window, ends)
    moved = (times - window_tangent[0] - phase[:, None] * (window_tangent[1] - window_tangent[0])) / (end - start)
    within = ((phase > 0.0) & (phase < 1.0))[:, None]
    floor = height * np.pi * np.cos(np.pi * np.clip(phase, 0.0, 1.0))[:, None] * np.where(within, moved, 0.0)
    return ((floor[:, None, :] - heights) / height)[inside]
