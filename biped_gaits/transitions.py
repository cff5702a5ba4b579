"""The maps between phases: velocities with contacts held, the flat-foot impact, and their tangents.

Each value function has its tangent twin (``derivatives``): ``held_velocity`` / ``velocity_tangent``,
``flat_impact`` / ``flat_impact_tangent``, and ``double_contact_tangent`` for
``charts.double_contact_configuration``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import charts, contact, derivatives, dynamics
from .biped import Biped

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
    contact.update_kinematics(robot, q)
    return charts.constrained_velocity(robot, contacts, selectors, rates)


def flat_impact(robot: Biped, stance_side: str, q: np.ndarray, v_minus: np.ndarray, after_phase: int,
                back_on_toe: bool) -> tuple[np.ndarray, Transition, np.ndarray]:
    """Flat-foot landing with take-off of the stance foot (section 2.3.8): v⁺, the record, its constraints.

    Constraints: the impulse upward and in the friction cone, its centre of pressure in the landing sole, the
    old stance foot's points in contact (toe, and heel when flat) leaving upward, the landing sole's points
    coming down.
    """
    swing, stance = robot.legs[charts.other(stance_side)], robot.legs[stance_side]
    landing = contact.flat_contact(robot, charts.other(stance_side))
    contact.update_kinematics(robot, q)
    result = dynamics.impact(robot, landing, q, v_minus)
    momentum = robot.mass * IMPULSE_SPEED_SCALE
    ix, iz = result.impulse
    mu = robot.friction
    length = swing.toe_length + swing.heel_length
    leaving = [stance.toe_frame] if back_on_toe else [stance.toe_frame, stance.heel_frame]
    take_off = [-(contact.point_jacobian(robot, f)[1] @ result.v_plus) for f in leaving]
    approach = [contact.point_jacobian(robot, f)[1] @ v_minus for f in (swing.toe_frame, swing.heel_frame)]
    values = np.array([
        -iz / momentum, (ix - mu * iz) / momentum, (-ix - mu * iz) / momentum,
        # The impulsive centre of pressure inside the sole, x_toe − M/Iz ∈ [x_heel, x_toe]: 0 ≤ M ≤ L Iz.
        -result.moment / (momentum * length), (result.moment - length * iz) / (momentum * length),
        *take_off, *approach,
    ])
    record = Transition(after_phase, "impact", v_minus, result.v_plus, [(landing.body, result.point, result.impulse)])
    return result.v_plus, record, values


def flat_impact_tangent(robot: Biped, stance_side: str, q: np.ndarray, v_minus: np.ndarray, record: Transition,
                        dq: np.ndarray, dv_minus: np.ndarray, back_on_toe: bool) -> tuple[np.ndarray, np.ndarray]:
    """Tangents of ``flat_impact``'s ``v⁺`` (9, n) and constraint values (k, n).

    By differentiating ``M (v⁺ − v⁻) = Jᵀ Λ``, ``J v⁺ = 0``.
    """
    swing, stance = robot.legs[charts.other(stance_side)], robot.legs[stance_side]
    landing = contact.flat_contact(robot, charts.other(stance_side))
    v_plus = record.v_plus
    approach = [derivatives.PointMotion(r) for r in
                derivatives.record_motion(robot, q, v_minus, frames=(swing.toe_frame, swing.heel_frame)).frames]
    leaving_frames = [stance.toe_frame] if back_on_toe else [stance.toe_frame, stance.heel_frame]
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
    dv_plus, (dix, diz, dmoment) = solution[:9], solution[9:]
    momentum, mu, length = robot.mass * IMPULSE_SPEED_SCALE, robot.friction, swing.toe_length + swing.heel_length
    rows = [
        -diz / momentum, (dix - mu * diz) / momentum, (-dix - mu * diz) / momentum,
        -dmoment / (momentum * length), (dmoment - length * diz) / (momentum * length),
        *[-(m.velocity_q[1] @ dq + m.jacobian[1] @ dv_plus) for m in leaving],
        *[m.velocity_q[1] @ dq + m.jacobian[1] @ dv_minus for m in approach],
    ]
    return dv_plus, np.array(rows)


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
