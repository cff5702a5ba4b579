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
import pinocchio as pin

from .. import charts, constraints, contact, derivatives, dynamics
from ..biped import Biped
from ..options import GaitOptions
from ..polynomials import cubic
from ..quadrature import PhaseGrid
from .motion import ContactForce, PhaseJacobians, PhaseMotion

MIN_RATE_SQUARED = 1e-8
"""Floor of ``σ(s)²`` (kg² m⁴ s⁻²) and of ``I(s)`` (kg m²) used to keep ``ṡ`` finite where (24) fails; the
constraints report the failure."""


def toe_rotation(
    robot: Biped,
    stance: str,
    start: tuple[np.ndarray, np.ndarray],
    end: tuple[np.ndarray, np.ndarray],
    initial_rate: float,
    grid: PhaseGrid,
    t0: float,
    options: GaitOptions,
    tangents: dict[str, np.ndarray] | None = None,
) -> tuple[PhaseMotion, float]:
    """Sample a toe rotation on a grid of ``s``.

    The time law is integrated on the grid's nodes (eqs. (22), (23)); at its other instants ``σ²`` and the elapsed
    time are the integrals of the cubic splines through the nodes' ``G I`` and ``1 / ṡ`` (``PhaseGrid.law``), and
    ``ṡ = σ / I``, ``s̈`` from eq. (28) with the instant's own ``I``, ``I′``, ``G``: the same motion at more
    instants, each of which satisfies the under-actuated row of the dynamics exactly.

    Args:
        robot: the biped.
        stance: the stance leg; its toe stays at ``(l_d, 0)``.
        start: ``(q, v)`` (9,) at heel-off (the stance foot flat and still).
        end: the final path coordinates ``q_r(1)`` (7,) and slope ``dq_r/ds(1)`` (7,): stance foot pitch, then
            the joints.
        initial_rate: ``ṡ(0)``, 1/s.
        grid: the instants in ``s``, its nodes and the criterion's quadrature weights for ``∫₀¹ ds``.
        t0: start time in the half step, s.
        options: constraint settings.
        tangents: to differentiate (see ``derivatives``), the tangents of the inputs: ``start_q``, ``start_v``
            (9, n), ``end_path``, ``end_slope`` (7, n), ``initial_rate``, ``t0`` (n,). The phase
            then carries ``jacobians``.

    Returns:
        The phase and its duration, s.
    """
    selectors = charts.joint_selectors(robot, stance)
    leg, swing = robot.legs[stance], robot.legs[charts.other(stance)]
    held = [contact.point_contact(robot, stance, "toe")]
    toe = np.array([leg.toe_length, 0.0])
    q0, v0 = start
    data = np.vstack([selectors @ q0, selectors @ v0 / initial_rate, end[0], end[1]])
    basis = cubic(grid.points)
    path, slope, curvature = basis.values @ data, basis.first @ data, basis.second @ data
    n, law, nodes = len(grid.points), grid.law, grid.nodes
    q = charts.stance_configuration(robot, stance, path[:, 0], path[:, 1:], leg.toe_length)
    swing_frames = (swing.toe_frame, swing.heel_frame)
    held_states = charts.held_motion(robot, held, selectors, q, slope, curvature, swing_frames,
                                     point_jacobians=tangents is not None)
    v1, a1, points = held_states.v, held_states.a, held_states.points
    if tangents is None:
        momentum, momentum_rate, lever = _centroidal_momenta(robot, toe, q, v1, a1)
    else:
        d_initial = tangents["initial_rate"]
        d_data = np.stack([selectors @ tangents["start_q"],
                           (selectors @ tangents["start_v"] - np.outer(selectors @ v0, d_initial) / initial_rate)
                           / initial_rate, tangents["end_path"], tangents["end_slope"]])
        path_tangents = tuple(np.einsum("kr,rjn->kjn", b, d_data) for b in (basis.values, basis.first, basis.second))
        path_records = derivatives.record_motion(robot, q, v1, a1, [held[0].frame], momentum_point=toe)
        (toe_record,), momentum_record = path_records.frames, path_records.momentum
        momentum, momentum_rate, lever = momentum_record.momentum, momentum_record.rate, momentum_record.lever
    inertia = dynamics.moment_about(momentum, lever)
    inertia_rate = dynamics.moment_about(momentum_rate, lever)
    gravity_moment = robot.mass * robot.gravity * lever[:, 0]
    integral = law @ (gravity_moment * inertia)[nodes]
    momentum_squared = (inertia[0] * initial_rate) ** 2 + 2.0 * integral
    rate = np.sqrt(np.maximum(momentum_squared, MIN_RATE_SQUARED)) / np.maximum(inertia, MIN_RATE_SQUARED)
    acceleration = (gravity_moment - inertia_rate * rate**2) / np.maximum(inertia, MIN_RATE_SQUARED)
    elapsed = law @ (1.0 / rate)[nodes]
    duration = float(elapsed[-1])
    v = v1 * rate[:, None]
    a = a1 * rate[:, None] ** 2 + v1 * acceleration[:, None]
    if tangents is None:
        rhs = dynamics.inverse_dynamics_at(robot, q, v, a)
    else:
        dynamics_record = derivatives.record_motion(robot, q, v, a, dynamics=True).dynamics
        rhs = dynamics_record.rhs
    result = dynamics.toe_reactions(held_states.jacobian, rhs)
    torque, force = result.tau, result.force
    if tangents is not None:
        toe_contact = derivatives.HeldContacts.of([toe_record], held)
        dq, dv1, da1 = derivatives.constrained_tangents(toe_contact, selectors, *path_tangents)
        d_points = np.einsum("kpcj,kjn->kpcn", held_states.point_jacobians, dq)
        d_inertia, d_inertia_rate, d_gravity = derivatives.momentum_tangents(robot, momentum_record, dq, dv1, da1)
        time_law = _time_law_tangents(
            (inertia, inertia_rate, gravity_moment, momentum_squared, rate, acceleration, initial_rate),
            (d_inertia, d_inertia_rate, d_gravity, d_initial), grid)
        d_momentum_squared, d_rate, d_acceleration, d_elapsed = time_law
        dv = dv1 * rate[:, None, None] + v1[:, :, None] * d_rate[:, None, :]
        da = (da1 * rate[:, None, None] ** 2 + 2.0 * a1[:, :, None] * (rate[:, None] * d_rate)[:, None, :]
              + dv1 * acceleration[:, None, None] + v1[:, :, None] * d_acceleration[:, None, :])
        toe_jacobian_t = np.swapaxes(toe_contact.jacobian, -1, -2)
        columns = np.concatenate([np.broadcast_to(np.eye(9)[:, 3:], (n, 9, 6)), toe_jacobian_t], axis=-1)
        bending = derivatives.force_hessian(robot, held[0].frame, toe_record.chain, force)
        unknowns = derivatives.unknowns_tangent(dynamics_record, (dq, dv, da), columns, bending, rows=ACTUATED_ROWS)
        dtorque, dforce = unknowns[:, :6], unknowns[:, 6:]
    t = t0 + elapsed
    momentum_scale = robot.mass * robot.leg_length**2
    phase_constraints = {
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
        duration=duration, weights=grid.weights / rate, constraints=phase_constraints, swing_points=points,
    )
    if tangents is not None:
        times = tangents["t0"][None, :] + d_elapsed
        phase.jacobians = PhaseJacobians.of(phase, dtorque, -grid.weights[:, None] * d_rate / rate[:, None] ** 2,
                                            d_elapsed[-1], dq[-1], dv[-1], {
            "actuators": constraints.actuator_limits_tangent(robot, dtorque, dv),
            "joint_range": constraints.joint_limits_tangent(robot, dq),
            "support": constraints.support_force_tangent(robot, dforce),
            "heel_above_ground": -path_tangents[0][:, 0],
            "path_inertia": -d_inertia / momentum_scale,
            "path_momentum": -d_momentum_squared / momentum_scale**2,
        }, times, d_points)
    return phase, duration


def _centroidal_momenta(robot: Biped, toe: np.ndarray, q: np.ndarray, v: np.ndarray,
                        a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Centroidal momenta and their rates (N, 6) at the states ``(q, v, a)``, and the levers (N, 2) com − toe."""
    model, data = robot.model, robot.data
    momentum, rate, lever = np.empty((len(q), 6)), np.empty((len(q), 6)), np.empty((len(q), 2))
    for k in range(len(q)):
        pin.computeCentroidalMomentumTimeVariation(model, data, q[k], v[k], a[k])
        momentum[k], rate[k], lever[k] = data.hg.vector, data.dhg.vector, data.com[0][::2] - toe
    return momentum, rate, lever


ACTUATED_ROWS = np.array([0, 1, 3, 4, 5, 6, 7, 8])
"""The equations that give the toe force and the torques; the base pitch row is the under-actuated one."""


def _time_law_tangents(values: tuple, tangents: tuple, grid: PhaseGrid) -> tuple[np.ndarray, ...]:
    """Tangents (N, n) of ``σ²``, ``ṡ``, ``s̈`` and of the elapsed time, through eqs. (22), (23) and (28).

    ``values``: ``I, I′, G, σ², ṡ, s̈`` on the grid and ``ṡ(0)``; ``tangents``: those of ``I, I′, G`` and of
    ``ṡ(0)``. Where a floor of ``MIN_RATE_SQUARED`` holds the value, its tangent is 0.
    """
    inertia, inertia_rate, gravity_moment, momentum_squared, rate, acceleration, initial_rate = values
    d_inertia, d_inertia_rate, d_gravity, d_initial = tangents
    cumulative, nodes = grid.law, grid.nodes
    d_integral = cumulative @ (d_gravity * inertia[:, None] + gravity_moment[:, None] * d_inertia)[nodes]
    d_momentum_squared = (2.0 * inertia[0] * initial_rate * (d_inertia[0] * initial_rate + inertia[0] * d_initial)
                          + 2.0 * d_integral)
    held_root = momentum_squared > MIN_RATE_SQUARED
    root = np.sqrt(np.maximum(momentum_squared, MIN_RATE_SQUARED))
    d_root = np.where(held_root[:, None], d_momentum_squared / (2.0 * root[:, None]), 0.0)
    floor = np.maximum(inertia, MIN_RATE_SQUARED)
    d_floor = np.where((inertia > MIN_RATE_SQUARED)[:, None], d_inertia, 0.0)
    d_rate = (d_root - rate[:, None] * d_floor) / floor[:, None]
    d_acceleration = ((d_gravity - d_inertia_rate * rate[:, None] ** 2 - 2.0 * (inertia_rate * rate)[:, None] * d_rate)
                      - acceleration[:, None] * d_floor) / floor[:, None]
    d_elapsed = -cumulative @ (d_rate / rate[:, None] ** 2)[nodes]
    return d_momentum_squared, d_rate, d_acceleration, d_elapsed
