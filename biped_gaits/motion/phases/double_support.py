"""Finite double support: back foot on its toe, front foot on its heel (paper section 3.2.3).

The five double-contact chart coordinates (back and front foot pitch, the two knees, the torso pitch; see
``charts``) follow cubics in time from the state at touchdown to the final state; the hip follows from the
two contacts. The paper puts the cubics on joints 0, 1, 2, 3, 6 and solves the front heel's closure for
joints 4, 5 (an arccos); the chart used here reaches the same configurations smoothly, with the same number
of parameters. The front heel's horizontal force is a quadratic in time (eq. (30)); the torques and the other
reactions follow from eqs. (14), (16).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from ...options import GaitOptions
from ...robot.biped import Biped
from .. import charts, compiled, constraints, contact, derivatives, dynamics
from ..polynomials import cubic, quadratic_in_time, timed_tangents, times_duration_tangent
from .motion import ContactForce, PhaseJacobians, PhaseMotion


def double_support(
    robot: Biped,
    back: str,
    step: float,
    start: tuple[np.ndarray, np.ndarray],
    end: tuple[np.ndarray, np.ndarray],
    duration: float,
    front_force: np.ndarray,
    tau: np.ndarray,
    weights: np.ndarray,
    t0: float,
    options: GaitOptions,
    tangents: dict[str, np.ndarray] | None = None,
) -> PhaseMotion:
    """Sample a double support.

    Args:
        robot: the biped.
        back: the back leg (the stance leg of the single support before).
        step: step length d, m.
        start: ``(q, v)`` (9,) at touchdown, from the previous phase.
        end: chart coordinates (5,) and their rates (5,) at the end (front foot flat: pitch and rate 0).
        duration: s.
        front_force: coefficients (3,) of the front heel's horizontal force, N, N/s, N/s².
        tau: normalized sample times in [0, 1].
        weights: quadrature weights on ``tau``.
        t0: start time in the half step, s.
        options: constraint settings.
        tangents: to differentiate (see ``derivatives``), the tangents of the inputs: ``start_q``, ``start_v``
            (9, n), ``end_chart``, ``end_rates`` (5, n), ``duration``, ``step``, ``t0`` (n,) and
            ``front_force`` (3, n), that of the front heel's force at τ = 0, 1/2, 1. The result then carries
            ``jacobians``.
    """
    core = compiled.core()
    if core is not None:
        motion = _compiled_phase(core, robot, back, step, start, end, duration, front_force, tau, weights, t0, options,
                                 tangents)
        if motion is not None:  # else a singular sample: the reference below solves it in least squares
            return motion
    basis = cubic(tau)
    selectors = charts.coordinate_selectors(robot, back)
    q0, v0 = start
    data = np.vstack([selectors @ q0, selectors @ v0 * duration, end[0], end[1] * duration])
    coordinates = basis.values @ data
    rates = basis.first @ data / duration
    accelerations = basis.second @ data / duration**2
    fx_front = quadratic_in_time(tau, duration, front_force)
    n = len(tau)
    held = [contact.point_contact(robot, back, "toe"), contact.point_contact(robot, charts.other(back), "heel")]
    q, margin = charts.double_contact_configuration(robot, back, step, coordinates)
    given = None
    if tangents is not None:
        width, d_duration = len(tangents["duration"]), tangents["duration"]
        d_data = np.stack([selectors @ tangents["start_q"],
                           times_duration_tangent(selectors @ v0, selectors @ tangents["start_v"], duration,
                                                  d_duration),
                           tangents["end_chart"],
                           times_duration_tangent(end[1], tangents["end_rates"], duration, d_duration)])
        chart_tangents = timed_tangents(basis, data, d_data, duration, d_duration)
        # The front heel is at x = step + const: it moves with the step length.
        heel_moves = np.zeros((4, width))
        heel_moves[2] = tangents["step"]
        # fx(τ) = f0 (1 − 3τ + 2τ²) + f½ (4τ − 4τ²) + f1 (2τ² − τ) whatever the duration (eq. (30)).
        lagrange = np.column_stack([1 - 3 * tau + 2 * tau**2, 4 * tau - 4 * tau**2, 2 * tau**2 - tau])
        given = DoubleSupportTangents(chart_tangents, heel_moves, lagrange @ tangents["front_force"])
        reach_gradient = charts.reach_margin_gradient(robot, back, step, coordinates)
        d_margin = (reach_gradient[:, :1] * tangents["step"]
                    + np.einsum("kc,kcn->kn", reach_gradient[:, 1:], chart_tangents[0]))
    samples = _dynamics(robot, held, selectors, q, rates, accelerations, fx_front, given)
    v, a, torque, back_force, heel_force = samples.v, samples.a, samples.tau, samples.back_force, samples.front_force
    rear, fore = robot.legs[back], robot.legs[charts.other(back)]
    toe_point = np.tile([rear.toe_length, 0.0], (n, 1))
    heel_point = np.tile([step - fore.heel_length, 0.0], (n, 1))
    leg_scale = robot.leg_length**2
    motion = PhaseMotion(
        kind="double_support", stance=back, t=t0 + tau * duration, q=q, v=v, a=a, tau=torque,
        contacts=[ContactForce(held[0].body, toe_point, back_force),
                  ContactForce(held[1].body, heel_point, heel_force)],
        duration=duration, weights=weights * duration,
        constraints={
            "actuators": constraints.actuator_limits(robot, torque, v),
            "joint_range": constraints.joint_limits(robot, q),
            "back_support": constraints.support_force(robot, back_force, options.min_normal_force),
            "front_support": constraints.support_force(robot, heel_force, options.min_normal_force),
            # The back heel and the front toe stay above the ground: back pitch ≥ 0, front pitch ≤ 0.
            "feet_above_ground": np.column_stack([-coordinates[:, 0], coordinates[:, 1]]),
            "reach": -margin / leg_scale,
        },
    )
    if tangents is not None:
        coordinate_tangent = chart_tangents[0]
        d_weights = np.outer(weights, d_duration)
        dq, dv, dtorque = samples.dq, samples.dv, samples.dtau
        motion.jacobians = PhaseJacobians.of(motion, dtorque, d_weights, d_duration, dq[-1], dv[-1], {
            "actuators": constraints.actuator_limits_tangent(robot, dtorque, dv),
            "joint_range": constraints.joint_limits_tangent(robot, dq),
            "back_support": constraints.support_force_tangent(robot, samples.d_back),
            "front_support": constraints.support_force_tangent(robot, samples.d_front),
            "feet_above_ground": np.stack([-coordinate_tangent[:, 0], coordinate_tangent[:, 1]], axis=1),
            "reach": -d_margin / leg_scale,
        }, tangents["t0"][None, :] + np.outer(tau, d_duration))
    return motion


class DoubleSupportTangents(NamedTuple):
    """What the dynamics' tangents need (trailing n).

    The chart coordinates', their rates' and accelerations' (N, 5, n) each; where the held points move, (4, n);
    the front heel's horizontal force's, (N, n).
    """

    charts: tuple[np.ndarray, ...]
    heel_moves: np.ndarray
    front_fx: np.ndarray


class DoubleSupportSamples(NamedTuple):
    """The double-support dynamics at N samples.

    The held motion, the torques (N, 6), the back toe's and the front heel's forces (N, 2); with tangents,
    theirs (trailing n).
    """

    v: np.ndarray
    a: np.ndarray
    tau: np.ndarray
    back_force: np.ndarray
    front_force: np.ndarray
    dq: Any = None
    dv: Any = None
    da: Any = None
    dtau: Any = None
    d_back: Any = None
    d_front: Any = None


def _dynamics(robot: Biped, held: list[contact.Contact], selectors: np.ndarray, q: np.ndarray, rates: np.ndarray,
              accelerations: np.ndarray, fx_front: np.ndarray,
              given: DoubleSupportTangents | None) -> DoubleSupportSamples:
    """The held motion, eq. (14) and the reactions (16) at the samples: the reference of the core."""
    held_states = charts.held_motion(robot, held, selectors, q, rates, accelerations)
    v, a = held_states.v, held_states.a
    if given is None:
        result = dynamics.double_support_reactions(held_states.jacobian, dynamics.inverse_dynamics_at(robot, q, v, a),
                                                   fx_front)
        return DoubleSupportSamples(v, a, result.tau, result.back_force, result.front_force)
    records = derivatives.record_motion(robot, q, v, a, [c.frame for c in held], dynamics=True)
    (toe_record, heel_record), dynamics_record = records.frames, records.dynamics
    result = dynamics.double_support_reactions(held_states.jacobian, dynamics_record.rhs, fx_front)
    contacts = derivatives.HeldContacts.of([toe_record, heel_record], held)
    chart, chart_rates, chart_accelerations = given.charts
    dq, dv, da = derivatives.constrained_tangents(contacts, selectors, chart, chart_rates, chart_accelerations,
                                                  held_position=given.heel_moves)
    jacobian_t = np.swapaxes(contacts.jacobian, -1, -2)
    columns = np.concatenate([np.broadcast_to(np.eye(9)[:, 3:], (len(q), 9, 6)), jacobian_t[..., :2],
                              jacobian_t[..., 3:]], axis=-1)
    bending = (derivatives.force_hessian(robot, held[0].frame, toe_record.chain, result.back_force)
               + derivatives.force_hessian(robot, held[1].frame, heel_record.chain, result.front_force))
    unknowns = derivatives.unknowns_tangent(dynamics_record, (dq, dv, da), columns, bending,
                                            given=jacobian_t[..., 2:3] * given.front_fx[:, None, :])
    return DoubleSupportSamples(v, a, result.tau, result.back_force, result.front_force, dq, dv, da, unknowns[:, :6],
                                unknowns[:, 6:8], np.stack([given.front_fx, unknowns[:, 8]], axis=1))


def _compiled_phase(core: Any, robot: Biped, back: str, step: float, start: tuple[np.ndarray, np.ndarray],
                    end: tuple[np.ndarray, np.ndarray], duration: float, front_force: np.ndarray, tau: np.ndarray,
                    weights: np.ndarray, t0: float, options: GaitOptions,
                    tangents: dict[str, np.ndarray] | None) -> PhaseMotion | None:
    """``double_support`` by the compiled core (``core/src/double_support.cpp``); ``None`` where singular."""
    basis = cubic(tau)
    rear, fore = robot.legs[back], robot.legs[charts.other(back)]
    held = [contact.point_contact(robot, back, "toe"), contact.point_contact(robot, charts.other(back), "heel")]
    toe, heel = held[0].frame, held[1].frame
    seeds = None if tangents is None else tuple(tangents[name] for name in (
        "start_q", "start_v", "end_chart", "end_rates", "duration", "t0", "step", "front_force"))
    out = core.double_support_phase(
        robot.model, robot.data, (compiled.leg_geometry(rear), compiled.leg_geometry(fore)),
        (toe, heel, robot.revolute_chain(toe)[1].tolist(), robot.revolute_chain(heel)[1].tolist()),
        charts.coordinate_selectors(robot, back), compiled.limits(robot), options.min_normal_force,
        robot.leg_length**2, (basis.values, basis.first, basis.second), tau, weights,
        (start[0], start[1], end[0], end[1], float(duration), float(t0), float(step), np.asarray(front_force, float)),
        seeds)
    if out is None:
        return None
    n = len(tau)
    names = ("actuators", "joint_range", "back_support", "front_support", "feet_above_ground", "reach")
    motion = PhaseMotion(
        kind="double_support", stance=back, t=out["t"].reshape(n), q=out["q"].reshape(n, 9),
        v=out["v"].reshape(n, 9), a=out["a"].reshape(n, 9), tau=out["tau"].reshape(n, 6),
        contacts=[ContactForce(held[0].body, np.tile([rear.toe_length, 0.0], (n, 1)), out["back_force"].reshape(n, 2)),
                  ContactForce(held[1].body, np.tile([step - fore.heel_length, 0.0], (n, 1)),
                               out["front_force"].reshape(n, 2))],
        duration=duration, weights=out["weights"].reshape(n),
        constraints={name: out[name].reshape(n, -1) if name != "reach" else out[name].reshape(n) for name in names})
    if tangents is not None:
        width = len(tangents["duration"])
        motion.jacobians = PhaseJacobians(
            {name: out[f"d_{name}"].reshape(n, -1, width) if name != "reach" else out["d_reach"].reshape(n, width)
             for name in names},
            out["effort"].reshape(width), tangents["duration"], out["final_dq"], out["final_dv"],
            out["dtau"].reshape(n, 6, width),
            out["d_weights"].reshape(n, width), out["times"].reshape(n, width))
    return motion
