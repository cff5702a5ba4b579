"""Single support on a flat stance foot (paper section 3.2.1).

The six joints follow quartics in time through the initial, intermediate (t = T/2) and final configurations
and the initial and final joint velocities (eq. (19)); the base follows from the flat stance foot, the
torques and the reaction from eq. (3), the ZMP from eq. (7).
"""

from __future__ import annotations

import numpy as np

from .. import charts, constraints, contact, derivatives, dynamics
from ..biped import Biped
from ..options import GaitOptions
from ..polynomials import quartic, timed_tangents, times_duration_tangent
from .motion import ContactForce, PhaseJacobians, PhaseMotion


def flat_foot(
    robot: Biped,
    stance: str,
    start: tuple[np.ndarray, np.ndarray],
    middle: np.ndarray,
    end: tuple[np.ndarray, np.ndarray],
    duration: float,
    tau: np.ndarray,
    weights: np.ndarray,
    t0: float,
    options: GaitOptions,
    tangents: dict[str, np.ndarray] | None = None,
) -> PhaseMotion:
    """Sample a flat-foot single support.

    Args:
        robot: the biped.
        stance: the stance leg; its toe is at ``(l_d, 0)`` (its ankle at x = 0).
        start: ``(q, v)`` (9,) at the start, from the previous phase.
        middle: joint angles (6,) at ``T/2``, rad.
        end: joint angles (6,) and joint velocities (6,) at the end, rad and rad/s.
        duration: T, s.
        tau: normalized sample times in [0, 1].
        weights: quadrature weights on ``tau`` for ``∫₀¹ dτ``.
        t0: time of the phase start in the half step, s.
        options: constraint settings.
        tangents: to differentiate (see ``derivatives``), the tangents of the inputs: ``start_q``, ``start_v``
            (9, n), ``middle``, ``end_q``, ``end_v`` (6, n), ``duration``, ``t0`` (n,).
            The result then carries ``jacobians``.
    """
    basis = quartic(tau)
    q0, v0 = start
    data = np.vstack([q0[3:], v0[3:] * duration, middle, end[0], end[1] * duration])
    joints = basis.values @ data
    rates = basis.first @ data / duration
    accelerations = basis.second @ data / duration**2
    n = len(tau)
    leg, swing = robot.legs[stance], robot.legs[charts.other(stance)]
    held = [contact.flat_contact(robot, stance)]
    selectors = np.eye(9)[3:]
    q = charts.stance_configuration(robot, stance, 0.0, joints, leg.toe_length)
    swing_frames = (swing.toe_frame, swing.heel_frame)
    held_states = charts.held_motion(robot, held, selectors, q, rates, accelerations, swing_frames,
                                     point_jacobians=tangents is not None)
    v, a, points = held_states.v, held_states.a, held_states.points
    if tangents is None:
        rhs = dynamics.inverse_dynamics_at(robot, q, v, a)
    else:
        records = derivatives.record_motion(robot, q, v, a, [held[0].frame], dynamics=True)
        (stance_record,), dynamics_record = records.frames, records.dynamics
        rhs = dynamics_record.rhs
    result = dynamics.flat_foot_reactions(held_states.jacobian, rhs, leg.toe_length)
    torque, force, cop = result.tau, result.force, result.cop
    if tangents is not None:
        d_duration = tangents["duration"]
        d_data = np.stack([tangents["start_q"][3:],
                           times_duration_tangent(v0[3:], tangents["start_v"][3:], duration, d_duration),
                           tangents["middle"], tangents["end_q"],
                           times_duration_tangent(end[1], tangents["end_v"], duration, d_duration)])
        joint_tangents = timed_tangents(basis, data, d_data, duration, d_duration)
        contacts = derivatives.HeldContacts.of([stance_record], held)
        dq, dv, da = derivatives.constrained_tangents(contacts, selectors, *joint_tangents)
        columns = np.concatenate([np.broadcast_to(selectors.T, (n, 9, 6)), np.swapaxes(contacts.jacobian, -1, -2)],
                                 axis=-1)
        bending = derivatives.force_hessian(robot, held[0].frame, stance_record.chain, force)
        unknowns = derivatives.unknowns_tangent(dynamics_record, (dq, dv, da), columns, bending)
        dtorque, dforce = unknowns[:, :6], unknowns[:, 6:8]
        # cop = x_toe − m_y / f_z with the toe fixed.
        moment = result.moment
        with np.errstate(divide="ignore", invalid="ignore"):  # no normal force: see flat_foot_reactions
            dcop = -(unknowns[:, 8] * force[:, 1, None] - moment[:, None] * unknowns[:, 7]) / force[:, 1, None] ** 2
        d_points = np.einsum("kpcj,kjn->kpcn", held_states.point_jacobians, dq)
    t = t0 + tau * duration
    motion = PhaseMotion(
        kind="flat_foot", stance=stance, t=t, q=q, v=v, a=a, tau=torque,
        contacts=[ContactForce(held[0].body, np.column_stack([cop, np.zeros(n)]), force)],
        duration=duration, weights=weights * duration,
        constraints={
            "actuators": constraints.actuator_limits(robot, torque, v),
            "joint_range": constraints.joint_limits(robot, q),
            "support": constraints.support_force(robot, force, options.min_normal_force),
            "zmp": constraints.centre_of_pressure(cop, -leg.heel_length, leg.toe_length),
        },
        swing_points=points,
    )
    if tangents is not None:
        times = tangents["t0"][None, :] + np.outer(tau, tangents["duration"])
        weights_tangent = np.outer(weights, tangents["duration"])
        motion.jacobians = PhaseJacobians.of(motion, dtorque, weights_tangent, tangents["duration"], dq[-1], dv[-1], {
            "actuators": constraints.actuator_limits_tangent(robot, dtorque, dv),
            "joint_range": constraints.joint_limits_tangent(robot, dq),
            "support": constraints.support_force_tangent(robot, dforce),
            "zmp": constraints.centre_of_pressure_tangent(dcop, -leg.heel_length, leg.toe_length),
        }, times, d_points)
    return motion
