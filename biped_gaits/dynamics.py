"""Joint torques and ground reactions of each contact mode of a half step, and the impact map.

Every mode solves the same equations of motion (paper eqs. (2), (3), (13)),

    M(q) a + h(q, v) = Sᵀ τ + Σ Jᵢᵀ λᵢ,        Sᵀ = [0₃ₓ₆; I₆],

for a motion ``(q, v, a)`` that already satisfies the contact. ``M a + h`` comes from Pinocchio's ``rnea``
(armature included). The three base rows hold no torque: they fix the contact forces, the six joint rows
then give τ.

* flat foot (3 unknowns: force and moment at the toe frame) — eq. (3) with the ZMP of eqs. (6)–(8);
* toe rotation (2 unknowns for 3 base rows) — the surplus row is the under-actuation, eq. (11): the rate of
  the angular momentum about the toe equals the moment of gravity about it;
* double support on the back toe and the front heel with the front heel's horizontal force given
  (3 unknowns) — eqs. (13)–(16).

Forces are from the ground on the robot, in world axes, N; moments about +y, N m.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
import pinocchio as pin

from . import linear
from .biped import Biped
from .contact import Contact, frame_jacobian, frame_position


@dataclass(frozen=True)
class FlatFootDynamics:
    """A flat stance foot's torques (6,), ground force (fx, fz), moment about the toe frame (N m) and ZMP x."""

    tau: np.ndarray
    force: np.ndarray
    moment: float
    cop: float


@dataclass(frozen=True)
class ToeDynamics:
    """Torques (6,), toe force (fx, fz) and the residual of the under-actuated row (N m) of a toe rotation."""

    tau: np.ndarray
    force: np.ndarray
    residual: float


@dataclass(frozen=True)
class DoubleSupportDynamics:
    """Torques (6,) and the forces (fx, fz) on the back toe and on the front heel."""

    tau: np.ndarray
    back_force: np.ndarray
    front_force: np.ndarray


@dataclass(frozen=True)
class Impact:
    """Velocity after an inelastic impact (9,) and the impulse on the landing foot (N s).

    ``impulse`` is (Ix, Iz); ``moment`` the impulsive moment about the contact frame (0 for a point);
    ``point`` (x, z) where the impulse acts: the impulsive centre of pressure of a flat landing (the contact
    frame when there is no impulse), or the landing point.
    """

    v_plus: np.ndarray
    impulse: np.ndarray
    moment: float
    point: np.ndarray


def inverse_dynamics(biped: Biped, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
    """``M(q) a + h(q, v)`` (9,), armature included (an array of its own: Pinocchio's ``rnea`` returns a copy)."""
    return pin.rnea(biped.model, biped.data, q, v, a)


def flat_foot_dynamics(biped: Biped, side: str, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> FlatFootDynamics:
    """Flat stance foot of leg ``side``: eq. (3), the reaction (5) and the ZMP (7).

    Reads the Jacobians of ``biped.data``: call ``contact.update_kinematics(biped, q)`` first.
    """
    contact_frame = biped.legs[side].toe_frame
    rhs = inverse_dynamics(biped, q, v, a)
    jacobian = frame_jacobian(biped, contact_frame)
    wrench = linear.solve(jacobian[:, :3].T, rhs[:3])
    tau = rhs[3:] - jacobian[:, 3:].T @ wrench
    toe = frame_position(biped, contact_frame)
    # The moment about the toe of a force fz at x_cop on the ground is -(x_cop - x_toe) fz.
    cop = toe[0] - wrench[2] / wrench[1]
    return FlatFootDynamics(tau=tau, force=wrench[:2], moment=float(wrench[2]), cop=float(cop))


def toe_dynamics(biped: Biped, side: str, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> ToeDynamics:
    """Stance foot of leg ``side`` rotating about its toe.

    The base x, z rows give the toe force (5), the joint rows the torques (28); the base pitch row is left over
    as the residual of eq. (11).
    """
    contact_frame = biped.legs[side].toe_frame
    rhs = inverse_dynamics(biped, q, v, a)
    jacobian = frame_jacobian(biped, contact_frame)[:2]
    force = rhs[:2].copy()  # the x, z base columns of a point Jacobian are the identity
    tau = rhs[3:] - jacobian[:, 3:].T @ force
    residual = rhs[2] - jacobian[:, 2] @ force
    return ToeDynamics(tau=tau, force=force, residual=float(residual))


def double_support_dynamics(
    biped: Biped, back: str, q: np.ndarray, v: np.ndarray, a: np.ndarray, front_fx: float
) -> DoubleSupportDynamics:
    """Back toe of leg ``back`` and front heel of the other leg on the ground: eq. (14) and the reactions (16).

    The front heel's horizontal force ``front_fx`` (N) is given (the paper's R2x, eq. (30)).
    """
    front = "right" if back == "left" else "left"
    rhs = inverse_dynamics(biped, q, v, a)
    toe = frame_jacobian(biped, biped.legs[back].toe_frame)[:2]
    heel = frame_jacobian(biped, biped.legs[front].heel_frame)[:2]
    # Unknowns (R1x, R1z, R2z); R2x moves to the right-hand side.
    base = np.empty((3, 3))
    base[:, :2], base[:, 2] = toe[:, :3].T, heel[1, :3]
    unknown = linear.solve(base, rhs[:3] - heel[0, :3] * front_fx)
    back_force, front_force = unknown[:2], np.array([front_fx, unknown[2]])
    tau = rhs[3:] - toe[:, 3:].T @ back_force - heel[:, 3:].T @ front_force
    return DoubleSupportDynamics(tau=tau, back_force=back_force, front_force=front_force)


def mass_matrix(biped: Biped, q: np.ndarray) -> np.ndarray:
    """The symmetric (9, 9) inertia matrix, armature included."""
    return symmetric(pin.crba(biped.model, biped.data, q))


def symmetric(upper: np.ndarray) -> np.ndarray:
    """The symmetric matrix whose upper triangle is given (Pinocchio fills only the upper triangle of ``M``)."""
    return np.where(_upper_triangle(len(upper)), upper, upper.T)


@cache
def _upper_triangle(size: int) -> np.ndarray:
    """Boolean mask (size, size) of the upper triangle, diagonal included."""
    return np.triu(np.ones((size, size), dtype=bool))


def impact(biped: Biped, landing: Contact, q: np.ndarray, v_minus: np.ndarray) -> Impact:
    """Inelastic impact of the ``landing`` contact, the other foot taking off (section 2.3.8, eq. (17)).

    Solves ``M (v⁺ − v⁻) = Jᵀ Λ``, ``J v⁺ = 0``. Reads the Jacobians of ``biped.data``: call
    ``contact.update_kinematics(biped, q)`` first.
    """
    mass = mass_matrix(biped, q)
    jacobian = frame_jacobian(biped, landing.frame)[: landing.rows]
    rows = landing.rows
    kkt = np.block([[mass, -jacobian.T], [jacobian, np.zeros((rows, rows))]])
    solution = np.linalg.solve(kkt, np.concatenate([mass @ v_minus, np.zeros(rows)]))
    v_plus, impulse = solution[:9], solution[9:]
    point = frame_position(biped, landing.frame).copy()
    moment = float(impulse[2]) if landing.flat else 0.0
    if moment != 0.0:
        point[0] -= moment / impulse[1]
    return Impact(v_plus=v_plus, impulse=impulse[:2], moment=moment, point=point)


def angular_momentum_about(biped: Biped, point: np.ndarray, q: np.ndarray, v: np.ndarray) -> float:
    """Angular momentum about a fixed world point (x, z), about +y (kg m²/s): the paper's σ, eq. (10).

    From Pinocchio's centroidal momentum ``h_G``: ``σ = L_G + ((c − p) × m v_G)_y``. Armature adds nothing:
    the rotors turn with the joints, not with a rigid rotation of the whole robot.
    """
    return _about(pin.computeCentroidalMomentum(biped.model, biped.data, q, v), biped.data.com[0], point)


def angular_momentum_rate_about(biped: Biped, point: np.ndarray, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> float:
    """Time derivative of ``angular_momentum_about`` a fixed point (N m): ``L̇_G + ((c − p) × m a_G)_y``."""
    return _about(pin.computeCentroidalMomentumTimeVariation(biped.model, biped.data, q, v, a), biped.data.com[0],
                  point)


def _about(momentum: pin.Force, com: np.ndarray, point: np.ndarray) -> float:
    """The y moment about a ground ``point`` (x, z) of a centroidal momentum (or rate) at the centre of mass."""
    linear_x, _, linear_z, _, angular_y, _ = momentum.vector.tolist()
    com_x, _, com_z = com.tolist()
    return angular_y + (com_z - point[1]) * linear_x - (com_x - point[0]) * linear_z


def gravity_moment_about(biped: Biped, point: np.ndarray, q: np.ndarray) -> float:
    """Moment of gravity about a ground point (x, z): ``m g (x_G − x_p)`` (N m), the right side of eq. (11)."""
    com = pin.centerOfMass(biped.model, biped.data, q)
    return float(biped.mass * biped.gravity * (com[0] - point[0]))
