"""Inequality constraints of section 3.4.1, each scaled to a natural unit, feasible where ``<= 0``.

Units: torques in units of their limits, joint velocities in units of theirs, joint positions in units of
their range, forces in units of the robot's weight, ZMP offsets in units of the foot length, heights in
units of the clearance height.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..robot.biped import Biped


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


@dataclass(frozen=True)
class SwingWindow:
    """Where the single support's clearance sinusoid starts and ends, per swing point (toe, heel).

    ``start`` and ``end`` (2,) are the single support's first and last instants, s (profile ``"time"``), or
    each swing point's x at lift-off and at touchdown, m (profile ``"position"``); ``start_tangent`` and
    ``end_tangent`` (2, n) are their tangents when differentiating.
    """

    profile: str
    start: np.ndarray
    end: np.ndarray
    start_tangent: np.ndarray | None = None
    end_tangent: np.ndarray | None = None

    def progress(self, t: np.ndarray, points: np.ndarray) -> np.ndarray:
        """How far each swing point is through its window (N, 2): ``(c − c₀) / (c₁ − c₀)``.

        ``c`` is the time ``t`` (N,) or the point's x (``points`` (N, 2, 2): x, z of toe and heel). A point
        whose window is empty or backward (``c₁ ≤ c₀``: a swing point that does not move forward) gets
        progress 0 everywhere, so only ``z ≥ 0`` binds it.
        """
        coordinate = self._coordinate(t, points)
        span = self.end - self.start
        return np.where(span > 0.0, (coordinate - self.start) / np.where(span > 0.0, span, 1.0), 0.0)

    def progress_tangent(self, t: np.ndarray, points: np.ndarray, times: np.ndarray,
                         points_tangent: np.ndarray) -> np.ndarray:
        """Tangent (N, 2, n) of ``progress`` from those of the times (N, n) and of ``points`` (N, 2, 2, n)."""
        assert self.start_tangent is not None and self.end_tangent is not None, "a window without tangents"
        progress = self.progress(t, points)
        d_coordinate = times[:, None, :] if self.profile == "time" else points_tangent[:, :, 0]
        span = self.end - self.start
        d_span = self.end_tangent - self.start_tangent
        moved = d_coordinate - self.start_tangent - progress[:, :, None] * d_span
        return np.where((span > 0.0)[None, :, None], moved / np.where(span > 0.0, span, 1.0)[None, :, None], 0.0)

    def _coordinate(self, t: np.ndarray, points: np.ndarray) -> np.ndarray:
        return np.broadcast_to(t[:, None], (len(t), 2)) if self.profile == "time" else points[:, :, 0]


def clearance(points: np.ndarray, t: np.ndarray, window: SwingWindow, height: float,
              ends: tuple[bool, bool]) -> np.ndarray:
    """Swing-foot points above ``height · sin(π p)``, ``p`` each point's progress through the window: (N', 2).

    ``points`` (N, 2, 2): x, z of the swing toe and heel. ``ends``: whether the first and the last sample are
    at the window's start and end. Those samples are left out: there the sinusoid is 0 and the points are on
    the ground by construction (rows ``0 − z`` that are 0 to rounding whatever the parameters, whose
    linearization ``±1e-17 + 0 · d <= 0`` would be inconsistent). Which samples are left out depends on the
    phase's place in the half step only, not on the parameters.
    """
    inside = clearance_samples(len(t), ends)
    floor = height * np.sin(np.pi * np.clip(window.progress(t, points), 0.0, 1.0))
    return ((floor - points[:, :, 1]) / height)[inside]


def clearance_samples(count: int, ends: tuple[bool, bool]) -> np.ndarray:
    """The samples (indices) of the rows of ``clearance`` out of ``count``: all but the ends on the window's ends."""
    return np.arange(int(ends[0]), count - int(ends[1]))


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


def clearance_tangent(points: np.ndarray, t: np.ndarray, window: SwingWindow, height: float,
                      ends: tuple[bool, bool], points_tangent: np.ndarray, times: np.ndarray) -> np.ndarray:
    """Tangent (N', 2, n) of ``clearance`` from those of ``points`` (N, 2, 2, n) and of the times (N, n)."""
    progress = window.progress(t, points)
    within = ((progress > 0.0) & (progress < 1.0))[:, :, None]
    d_progress = window.progress_tangent(t, points, times, points_tangent)
    slope = height * np.pi * np.cos(np.pi * np.clip(progress, 0.0, 1.0))
    d_floor = slope[:, :, None] * np.where(within, d_progress, 0.0)
    return ((d_floor - points_tangent[:, :, 1]) / height)[clearance_samples(len(t), ends)]
