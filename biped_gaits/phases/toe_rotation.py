"""Single support with the stance foot rotating about its toe: the under-actuated sub-phase (section 3.2.2).

The path ``q_r(s)`` (stance foot pitch and six joints) is a cubic in ``s ∈ [0, 1]`` (eq. (20)) through the
state at heel-off and the final configuration and path slope. The robot turns freely about the toe, so the
time law ``s(t)`` is imposed by the dynamics: with ``σ = I(s) ṡ`` the angular momentum about the toe
(eq. (21), ``I(s)`` its value per unit ``ṡ``) and ``σ̇ = G(s) = m g (x_G − x_toe)``,

    σ(s)² = σ(0)² + 2 W(s),     W(s) = ∫₀ˢ G I dξ           (eq. (22), ``W = −V``)
    ṡ(s) = σ(s) / I(s)                                       (eq. (23))
    s̈(s) = (G − I′ ṡ²) / I,    I′ = dI/ds                   (first row of eq. (28))

``σ`` comes from Pinocchio's centroidal momentum and ``I′`` from its time variation along the path; the
torques from the joint rows of the dynamics, the toe force from eq. (5). The existence conditions (24) are
constraints: ``I(s) > 0`` (the robot turns forward about the toe as ``s`` grows) and ``σ(0)² + 2W(s) > 0``.
The duration is ``∫₀¹ ds / ṡ``.
"""

from __future__ import annotations

import numpy as np

from .. import charts, constraints, contact, dynamics
from ..biped import Biped
from ..options import GaitOptions
from ..polynomials import cubic
from ..quadrature import cumulative_weights
from .motion import ContactForce, PhaseMotion

MIN_RATE_SQUARED = 1e-8
"""Floor of ``σ(s)²`` (kg² m⁴ s⁻²) and of ``I(s)`` (kg m²) used to keep ``ṡ`` finite where (24) fails; the
constraints report the failure."""


def toe_rotation(
    robot: Biped,
    stance: str,
    start: tuple[np.ndarray, np.ndarray],
    end: tuple[np.ndarray, np.ndarray],
    initial_rate: float,
    s: np.ndarray,
    weights: np.ndarray,
    t0: float,
    swing_start: float,
    options: GaitOptions,
) -> tuple[PhaseMotion, float]:
    """Sample a toe rotation on an ``s`` grid.

    Args:
        robot: the biped.
        stance: the stance leg; its toe stays at ``(l_d, 0)``.
        start: ``(q, v)`` (9,) at heel-off (the stance foot flat and still).
        end: the final path coordinates ``q_r(1)`` (7,) and slope ``dq_r/ds(1)`` (7,): stance foot pitch, then
            the joints.
        initial_rate: ``ṡ(0)``, 1/s.
        s: path-parameter samples in [0, 1].
        weights: quadrature weights on ``s`` for ``∫₀¹ ds``.
        t0: start time in the half step, s.
        swing_start: start time of the single support, s; it ends with this phase (clearance sinusoid).
        options: constraint settings.

    Returns:
        The phase and its duration, s.
    """
    selectors = charts.joint_selectors(robot, stance)
    leg, swing = robot.legs[stance], robot.legs[charts.other(stance)]
    held = [contact.point_contact(robot, stance, "toe")]
    toe = np.array([leg.toe_length, 0.0])
    q0, v0 = start
    data = np.vstack([selectors @ q0, selectors @ v0 / initial_rate, end[0], end[1]])
    basis = cubic(s)
    path, slope, curvature = basis.values @ data, basis.first @ data, basis.second @ data
    n = len(s)
    q, v1, a1 = np.zeros((n, 9)), np.zeros((n, 9)), np.zeros((n, 9))
    inertia, inertia_rate, gravity_moment, heights = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros((n, 2))
    for k in range(n):
        q[k] = charts.stance_configuration(robot, stance, path[k, 0], path[k, 1:], leg.toe_length)
        v1[k], a1[k] = charts.constrained_motion(robot, held, selectors, q[k], slope[k], curvature[k])
        heights[k] = robot.data.oMf[swing.toe_frame].translation[2], robot.data.oMf[swing.heel_frame].translation[2]
        inertia[k] = dynamics.angular_momentum_about(robot, toe, q[k], v1[k])
        inertia_rate[k] = dynamics.angular_momentum_rate_about(robot, toe, q[k], v1[k], a1[k])
        gravity_moment[k] = robot.mass * robot.gravity * (robot.data.com[0][0] - toe[0])
    integral = cumulative_weights(n) @ (gravity_moment * inertia)
    momentum_squared = (inertia[0] * initial_rate) ** 2 + 2.0 * integral
    rate = np.sqrt(np.maximum(momentum_squared, MIN_RATE_SQUARED)) / np.maximum(inertia, MIN_RATE_SQUARED)
    acceleration = (gravity_moment - inertia_rate * rate**2) / np.maximum(inertia, MIN_RATE_SQUARED)
    elapsed = cumulative_weights(n) @ (1.0 / rate)
    duration = float(elapsed[-1])
    v = v1 * rate[:, None]
    a = a1 * rate[:, None] ** 2 + v1 * acceleration[:, None]
    torque, force = np.zeros((n, 6)), np.zeros((n, 2))
    for k in range(n):
        contact.update_kinematics(robot, q[k])
        result = dynamics.toe_dynamics(robot, stance, q[k], v[k], a[k])
        torque[k], force[k] = result.tau, result.force
    t = t0 + elapsed
    momentum_scale = robot.mass * robot.leg_length**2
    phase_constraints = {
        "clearance": constraints.clearance(heights, t, (swing_start, t[-1]), options.clearance),
        "actuators": constraints.actuator_limits(robot, torque, v),
        "joint_range": constraints.joint_limits(robot, q),
        "support": constraints.support_force(robot, force, options.min_normal_force),
        "heel_above_ground": -path[:, 0],
        # Existence of s(t), eq. (24): I(s) > 0 and σ(0)² + 2 W(s) > 0 (in units of m l² and of (m l² / s)²).
        "path_inertia": -inertia / momentum_scale,
        "path_momentum": -momentum_squared / momentum_scale**2,
    }
    phase = PhaseMotion(
        kind="toe_rotation", stance=stance, t=t, q=q, v=v, a=a, tau=torque,
        contacts=[ContactForce(held[0].body, np.tile(toe, (n, 1)), force)],
        duration=duration, weights=weights / rate, constraints=phase_constraints,
    )
    return phase, duration
