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


def clearance(heights: np.ndarray, t: np.ndarray, window: tuple[float, float], height: float) -> np.ndarray:
    """Swing-foot points above ``height · sin(π (t − t0) / (t1 − t0))`` over the single support: (N, k).

    At the ends of the window the sinusoid is 0 and the points are on the ground by construction; those rows
    are kept (they read 0 − z ≤ 0) so that every sample has the same shape.
    """
    start, end = window
    phase = np.clip((t - start) / (end - start), 0.0, 1.0)
    floor = height * np.sin(np.pi * phase)
    return (floor[:, None] - heights) / height
