"""The maps between phases: velocities with contacts held, the flat-foot impact, and their tangents.

Each value function has its tangent twin (``derivatives``): ``held_velocity`` / ``velocity_tangent``,
``flat_impact`` (with its tangents when given the state's), and ``double_contact_tangent`` for
``charts.double_contact_configuration``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..robot.biped import Biped
from . import charts, compiled, contact, derivatives, dynamics

IMPULSE_SPEED_SCALE = 1.0
"""Impulses are scaled by the robot's momentum at this speed, m/s."""


@dataclass
class Transition:
    """The end of a phase: impact or impactless, velocities before and after, impulses (body, point, value)."""

    after_phase: int
    kind: str
    v_minus: np.ndarray
    v_plus: np.ndarray
    impulses: list[tuple[str, np.ndarray, np.ndarray]] = field(default_factory=list)


def held_velocity(robot: Biped, q: np.ndarray, contacts: list[contact.Contact], selectors: np.ndarray,
                  rates: np.ndarray) -> np.ndarray:
    """Velocity (9,) at ``q`` with ``contacts`` held and ``selectors @ v = rates``."""
    core = compiled.core()
    if core is not None:
        v = core.held_velocity(robot.model, robot.data, [c.frame for c in contacts], [c.rows for c in contacts], q,
                               selectors, rates)
        if v is not None:  # else a singular system: the reference below solves it in least squares
            return np.asarray(v).reshape(robot.model.nv)
    contact.update_kinematics(robot, q)
    return charts.constrained_velocity(robot, contacts, selectors, rates)


def flat_impact(robot: Biped, stance_side: str, q: np.ndarray, v_minus: np.ndarray, after_phase: int,
                back_on_toe: bool, dq: np.ndarray | None = None, dv_minus: np.ndarray | None = None,
                ) -> tuple[np.ndarray, Transition, np.ndarray, tuple[np.ndarray, np.ndarray] | None]:
    """Flat-foot landing with take-off of the stance foot (section 2.3.8): v⁺, the record, its constraints.

    Constraints: the impulse upward and in the friction cone, its centre of pressure in the landing sole, the
    old stance foot's points in contact (toe, and heel when flat) leaving upward, the landing sole's points
    coming down. With the tangents ``dq``, ``dv_minus`` (9, n) of the state before, also the tangents of ``v⁺``
    (9, n) and of the constraint values (k, n), by differentiating ``M (v⁺ − v⁻) = Jᵀ Λ``, ``J v⁺ = 0`` (the core
    gives values and tangents in one call); else ``None``.
    """
    swing, stance = robot.legs[charts.other(stance_side)], robot.legs[stance_side]
    landing = contact.flat_contact(robot, charts.other(stance_side))
    leaving = [stance.toe_frame] if back_on_toe else [stance.toe_frame, stance.heel_frame]
    approaching = [swing.toe_frame, swing.heel_frame]
    core = compiled.core()
    compiled_tangents = None
    if core is None:
        contact.update_kinematics(robot, q)
        result = dynamics.impact(robot, landing, q, v_minus)
        take_off = [-(contact.point_jacobian(robot, f)[1] @ result.v_plus) for f in leaving]
        approach = [contact.point_jacobian(robot, f)[1] @ v_minus for f in approaching]
    else:
        (v_plus, impulse, point, rising, sinking), compiled_tangents = _compiled_impact(
            core, robot, landing, leaving, approaching, q, v_minus, dq, dv_minus)
        result = dynamics.Impact.of(v_plus, impulse, point, landing.flat)
        take_off, approach = list(-rising), list(sinking)
    momentum = robot.mass * IMPULSE_SPEED_SCALE
    ix, iz = result.impulse
    mu = robot.friction
    length = swing.toe_length + swing.heel_length
    values = np.array([
        -iz / momentum, (ix - mu * iz) / momentum, (-ix - mu * iz) / momentum,
        # The impulsive centre of pressure inside the sole, x_toe − M/Iz ∈ [x_heel, x_toe]: 0 ≤ M ≤ L Iz.
        -result.moment / (momentum * length), (result.moment - length * iz) / (momentum * length),
        *take_off, *approach,
    ])
    record = Transition(after_phase, "impact", v_minus, result.v_plus, [(landing.body, result.point, result.impulse)])
    if dq is None or dv_minus is None:
        return result.v_plus, record, values, None
    if compiled_tangents is not None:
        dv_plus, d_impulse, d_rising, d_sinking = compiled_tangents
        width = dq.shape[-1]
        d_take_off = list(-np.reshape(d_rising, (len(leaving), width)))
        d_approach = list(np.reshape(d_sinking, (len(approaching), width)))
    else:
        dv_plus, d_impulse, d_take_off, d_approach = _impact_tangent(robot, landing, leaving, approaching, q, v_minus,
                                                                     record, dq, dv_minus)
    dix, diz, dmoment = d_impulse
    rows = [
        -diz / momentum, (dix - mu * diz) / momentum, (-dix - mu * diz) / momentum,
        -dmoment / (momentum * length), (dmoment - length * diz) / (momentum * length),
        *d_take_off, *d_approach,
    ]
    return result.v_plus, record, values, (dv_plus, np.array(rows))


def _impact_tangent(robot: Biped, landing: contact.Contact, leaving_frames: list[int], approaching: list[int],
                    q: np.ndarray, v_minus: np.ndarray, record: Transition, dq: np.ndarray,
                    dv_minus: np.ndarray) -> tuple[np.ndarray, np.ndarray, list[np.ndarray], list[np.ndarray]]:
    """``dv⁺`` (9, n), the impulse's (3, n) and the leaving and approaching points' vertical velocities' tangents.

    The reference of the core: differentiating ``M (v⁺ − v⁻) = Jᵀ Λ``, ``J v⁺ = 0``.
    """
    v_plus = record.v_plus
    approach = [derivatives.PointMotion(r) for r in derivatives.record_motion(robot, q, v_minus,
                                                                               frames=approaching).frames]
    *leaving_records, landing_record = derivatives.record_motion(robot, q, v_plus,
                                                                 frames=(*leaving_frames, landing.frame)).frames
    leaving = [derivatives.PointMotion(r) for r in leaving_records]
    held = derivatives.HeldContacts.of([landing_record], [landing])
    impulse = record.impulses[0][2]
    mass = dynamics.mass_matrix(robot, q)
    bending = (derivatives.mass_product_q(robot, q, v_plus - v_minus)
               - derivatives.force_hessian(robot, landing.frame, landing_record.chain, impulse))
    kkt = np.block([[mass, -held.jacobian.T], [held.jacobian, np.zeros((3, 3))]])
    solution = np.linalg.solve(kkt, np.vstack([mass @ dv_minus - bending @ dq, -held.velocity_q @ dq]))
    dv_plus = solution[:9]
    return (dv_plus, solution[9:], [-(m.velocity_q[1] @ dq + m.jacobian[1] @ dv_plus) for m in leaving],
            [m.velocity_q[1] @ dq + m.jacobian[1] @ dv_minus for m in approach])


def _compiled_impact(core: Any, robot: Biped, landing: contact.Contact, leaving: list[int], approaching: list[int],
                     q: np.ndarray, v_minus: np.ndarray, dq: np.ndarray | None = None,
                     dv_minus: np.ndarray | None = None) -> tuple[Any, Any]:
    """The impact by the compiled core (``core/src/impact.cpp``).

    Its values (``v⁺``, the impulse (3,), the landing frame's (x, z), the leaving and approaching points' vertical
    velocities) and, with ``dq``, their tangents.
    """
    return core.impact(robot.model, robot.data, landing.frame, robot.revolute_chain(landing.frame)[1].tolist(),
                       leaving, approaching, q, v_minus, dq, dv_minus)


def double_contact_tangent(robot: Biped, back: str, q: np.ndarray, step_tangent: np.ndarray,
                           chart_tangent: np.ndarray) -> np.ndarray:
    """Tangent (9, n) of ``charts.double_contact_configuration``.

    The chart coordinates are given, the back toe fixed and the front heel at ``x = step + const``.
    """
    contacts = [contact.point_contact(robot, back, "toe"), contact.point_contact(robot, charts.other(back), "heel")]
    position = np.zeros((4, len(step_tangent)))
    position[2] = step_tangent
    return derivatives.held_state_tangents(robot, contacts, q, np.zeros(9), charts.coordinate_selectors(robot, back),
                                           chart_tangent, held_position=position)[0]


def velocity_tangent(robot: Biped, q: np.ndarray, v: np.ndarray, contacts: list[contact.Contact],
                     selectors: np.ndarray, dq: np.ndarray, rates: np.ndarray) -> np.ndarray:
    """Tangent (9, n) of ``held_velocity`` from those of ``q`` (9, n) and of the rates (k, n)."""
    return derivatives.held_state_tangents(robot, contacts, q, v, selectors, rates=rates, configuration=dq)[1]
