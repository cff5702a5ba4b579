"""Single support on a flat stance foot (paper section 3.2.1).

The six joints follow quartics in time through the initial, intermediate (t = T/2) and final configurations
and the initial and final joint velocities (eq. (19)); the base follows from the flat stance foot, the
torques and the reaction from eq. (3), the ZMP from eq. (7).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from ...options import GaitOptions
from ...robot.biped import Biped, Leg
from .. import charts, compiled, constraints, contact, derivatives, dynamics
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
    core = compiled.core()
    if core is not None:
        motion = _compiled_phase(core, robot, stance, start, middle, end, duration, tau, weights, t0, options,
                                 tangents)
        if motion is not None:  # else a singular sample: the reference below solves it in least squares
            return motion
    basis = quartic(tau)
    q0, v0 = start
    data = np.vstack([q0[3:], v0[3:] * duration, middle, end[0], end[1] * duration])
    joints = basis.values @ data
    rates = basis.first @ data / duration
    accelerations = basis.second @ data / duration**2
    n = len(tau)
    leg, swing = robot.legs[stance], robot.legs[charts.other(stance)]
    q = charts.stance_configuration(robot, stance, 0.0, joints, leg.toe_length)
    joint_tangents = None
    if tangents is not None:
        d_duration = tangents["duration"]
        d_data = np.stack([tangents["start_q"][3:],
                           times_duration_tangent(v0[3:], tangents["start_v"][3:], duration, d_duration),
                           tangents["middle"], tangents["end_q"],
                           times_duration_tangent(end[1], tangents["end_v"], duration, d_duration)])
        joint_tangents = timed_tangents(basis, data, d_data, duration, d_duration)
    samples = _dynamics(robot, leg, swing, q, rates, accelerations, joint_tangents)
    v, a, points, torque, force, cop = samples.v, samples.a, samples.points, samples.tau, samples.force, samples.cop
    t = t0 + tau * duration
    motion = PhaseMotion(
        kind="flat_foot", stance=stance, t=t, q=q, v=v, a=a, tau=torque,
        contacts=[ContactForce(contact.flat_contact(robot, stance).body, np.column_stack([cop, np.zeros(n)]), force)],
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
        dq, dv, dtorque, dforce = samples.dq, samples.dv, samples.dtau, samples.dforce
        times = tangents["t0"][None, :] + np.outer(tau, tangents["duration"])
        weights_tangent = np.outer(weights, tangents["duration"])
        motion.jacobians = PhaseJacobians.of(motion, dtorque, weights_tangent, tangents["duration"], dq[-1], dv[-1], {
            "actuators": constraints.actuator_limits_tangent(robot, dtorque, dv),
            "joint_range": constraints.joint_limits_tangent(robot, dq),
            "support": constraints.support_force_tangent(robot, dforce),
            "zmp": constraints.centre_of_pressure_tangent(samples.dcop, -leg.heel_length, leg.toe_length),
        }, times, samples.d_points)
    return motion


class FlatFootSamples(NamedTuple):
    """The flat-foot dynamics at N samples.

    The held motion, the swing toe and heel (N, 2, 2), the torques (N, 6), the reaction (N, 2), its moment about
    the toe and the ZMP (N,); with tangents, theirs (trailing n).
    """

    v: np.ndarray
    a: np.ndarray
    points: np.ndarray
    tau: np.ndarray
    force: np.ndarray
    moment: np.ndarray
    cop: np.ndarray
    dq: Any = None
    dv: Any = None
    da: Any = None
    dtau: Any = None
    dforce: Any = None
    dcop: Any = None
    d_points: Any = None


def _dynamics(robot: Biped, leg: Leg, swing: Leg, q: np.ndarray, rates: np.ndarray, accelerations: np.ndarray,
              joint_tangents: tuple[np.ndarray, ...] | None) -> FlatFootSamples:
    """The held motion, eq. (3), the reaction (5) and the ZMP (7) at the samples: the reference of the core."""
    held = [contact.flat_contact(robot, leg.side)]
    selectors = np.eye(9)[3:]
    held_states = charts.held_motion(robot, held, selectors, q, rates, accelerations,
                                     (swing.toe_frame, swing.heel_frame), point_jacobians=joint_tangents is not None)
    v, a, points = held_states.v, held_states.a, held_states.points
    if joint_tangents is None:
        result = dynamics.flat_foot_reactions(held_states.jacobian, dynamics.inverse_dynamics_at(robot, q, v, a),
                                              leg.toe_length)
        return FlatFootSamples(v, a, points, result.tau, result.force, result.moment, result.cop)
    records = derivatives.record_motion(robot, q, v, a, [held[0].frame], dynamics=True)
    (stance_record,), dynamics_record = records.frames, records.dynamics
    result = dynamics.flat_foot_reactions(held_states.jacobian, dynamics_record.rhs, leg.toe_length)
    force = result.force
    contacts = derivatives.HeldContacts.of([stance_record], held)
    dq, dv, da = derivatives.constrained_tangents(contacts, selectors, *joint_tangents)
    columns = np.concatenate([np.broadcast_to(selectors.T, (len(q), 9, 6)), np.swapaxes(contacts.jacobian, -1, -2)],
                             axis=-1)
    bending = derivatives.force_hessian(robot, held[0].frame, stance_record.chain, force)
    unknowns = derivatives.unknowns_tangent(dynamics_record, (dq, dv, da), columns, bending)
    # cop = x_toe − m_y / f_z with the toe fixed.
    moment = result.moment
    with np.errstate(divide="ignore", invalid="ignore"):  # no normal force: see flat_foot_reactions
        dcop = -(unknowns[:, 8] * force[:, 1, None] - moment[:, None] * unknowns[:, 7]) / force[:, 1, None] ** 2
    d_points = np.einsum("kpcj,kjn->kpcn", held_states.point_jacobians, dq)
    return FlatFootSamples(v, a, points, result.tau, force, moment, result.cop, dq, dv, da, unknowns[:, :6],
                           unknowns[:, 6:8], dcop, d_points)


def _compiled_phase(core: Any, robot: Biped, stance: str, start: tuple[np.ndarray, np.ndarray], middle: np.ndarray,
                    end: tuple[np.ndarray, np.ndarray], duration: float, tau: np.ndarray, weights: np.ndarray,
                    t0: float, options: GaitOptions, tangents: dict[str, np.ndarray] | None) -> PhaseMotion | None:
    """``flat_foot`` by the compiled core (``core/src/flat_foot.cpp``); ``None`` where a held system is singular."""
    basis = quartic(tau)
    leg, swing = robot.legs[stance], robot.legs[charts.other(stance)]
    seeds = None if tangents is None else tuple(tangents[name] for name in ("start_q", "start_v", "middle", "end_q",
                                                                           "end_v", "duration", "t0"))
    out = core.flat_foot_phase(robot.model, robot.data, compiled.leg_geometry(leg), leg.toe_frame,
                               robot.revolute_chain(leg.toe_frame)[1].tolist(), leg.toe_length, leg.heel_length,
                               [swing.toe_frame, swing.heel_frame], compiled.limits(robot), options.min_normal_force,
                               (basis.values, basis.first, basis.second), tau, weights,
                               (start[0], start[1], middle, end[0], end[1], float(duration), float(t0)), seeds)
    if out is None:
        return None
    n = len(tau)
    cop, force = out["cop"].reshape(n), out["force"].reshape(n, 2)
    v = out["v"].reshape(n, 9)
    motion = PhaseMotion(
        kind="flat_foot", stance=stance, t=out["t"].reshape(n), q=out["q"].reshape(n, 9), v=v,
        a=out["a"].reshape(n, 9), tau=out["tau"].reshape(n, 6),
        contacts=[ContactForce(contact.flat_contact(robot, stance).body, np.column_stack([cop, np.zeros(n)]), force)],
        duration=duration, weights=out["weights"].reshape(n),
        constraints={name: out[name].reshape(n, -1) for name in ("actuators", "joint_range", "support", "zmp")},
        swing_points=out["points"].reshape(n, 2, 2))
    if tangents is not None:
        width = len(tangents["duration"])
        motion.jacobians = PhaseJacobians(
            {name: out[f"d_{name}"].reshape(n, -1, width) for name in ("actuators", "joint_range", "support", "zmp")},
            out["effort"].reshape(width), tangents["duration"], out["final_dq"], out["final_dv"],
            out["dtau"].reshape(n, 6, width),
            out["d_weights"].reshape(n, width), out["times"].reshape(n, width), out["d_points"].reshape(n, 2, 2, width))
    return motion
