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
from numpy.typing import ArrayLike

from ..robot.biped import Biped
from .contact import Contact, frame_jacobian, frame_position


@dataclass(frozen=True)
class FlatFootDynamics:
    """A flat stance foot's torques (..., 6), ground force (fx, fz), moment about the toe frame (N m) and ZMP x.

    The leading dimensions are those of the states (none for one state).
    """

    tau: np.ndarray
    force: np.ndarray
    moment: np.ndarray
    cop: np.ndarray


@dataclass(frozen=True)
class ToeDynamics:
    """Torques (..., 6), toe force (fx, fz) and the residual of the under-actuated row (N m) of a toe rotation."""

    tau: np.ndarray
    force: np.ndarray
    residual: np.ndarray


@dataclass(frozen=True)
class DoubleSupportDynamics:
    """Torques (..., 6) and the forces (..., 2) (fx, fz) on the back toe and on the front heel."""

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

    @classmethod
    def of(cls, v_plus: np.ndarray, impulse: np.ndarray, contact_point: np.ndarray, flat: bool) -> Impact:
        """From the solution of eq. (17).

        ``v⁺``, the impulse (its moment last for a flat landing) and the contact frame's world (x, z).
        """
        point = np.array(contact_point, dtype=float)
        moment = float(impulse[2]) if flat else 0.0
        if moment != 0.0:
            point[0] -= moment / impulse[1]
        return cls(v_plus=v_plus, impulse=impulse[:2], moment=moment, point=point)


def inverse_dynamics(biped: Biped, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
    """``M(q) a + h(q, v)`` (9,), armature included (an array of its own: Pinocchio's ``rnea`` returns a copy)."""
    return pin.rnea(biped.model, biped.data, q, v, a)


def inverse_dynamics_at(biped: Biped, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
    """``inverse_dynamics`` at each of N samples (N, 9)."""
    model, data = biped.model, biped.data
    return np.array([pin.rnea(model, data, *state) for state in zip(q, v, a, strict=True)])


def flat_foot_dynamics(biped: Biped, side: str, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> FlatFootDynamics:
    """Flat stance foot of leg ``side`` at one state (``flat_foot_reactions``).

    Reads the Jacobians of ``biped.data``: call ``contact.update_kinematics(biped, q)`` first.
    """
    contact_frame = biped.legs[side].toe_frame
    return flat_foot_reactions(frame_jacobian(biped, contact_frame), inverse_dynamics(biped, q, v, a),
                               float(frame_position(biped, contact_frame)[0]))


def flat_foot_reactions(jacobian: np.ndarray, rhs: np.ndarray, toe_x: float) -> FlatFootDynamics:
    """Flat stance foot: eq. (3), the reaction (5) and the ZMP (7), from ``M a + h`` (..., 9).

    ``jacobian`` (..., 3, 9): the rows ``vx, vz, ωy`` of the stance toe frame, at world ``x = toe_x``; leading
    (sample) dimensions broadcast.
    """
    wrench = np.linalg.solve(np.swapaxes(jacobian[..., :3], -1, -2), rhs[..., :3, None])[..., 0]
    tau = rhs[..., 3:] - _transposed_product(jacobian[..., 3:], wrench)
    # The moment about the toe of a force fz at x_cop on the ground is -(x_cop - x_toe) fz. Without a normal
    # force there is no centre of pressure: ±inf or NaN, which the ZMP rows report (no warning).
    with np.errstate(divide="ignore", invalid="ignore"):
        cop = toe_x - wrench[..., 2] / wrench[..., 1]
    return FlatFootDynamics(tau=tau, force=wrench[..., :2], moment=wrench[..., 2], cop=cop)


def toe_dynamics(biped: Biped, side: str, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> ToeDynamics:
    """Stance foot of leg ``side`` rotating about its toe, at one state (``toe_reactions``)."""
    return toe_reactions(frame_jacobian(biped, biped.legs[side].toe_frame)[:2], inverse_dynamics(biped, q, v, a))


def toe_reactions(jacobian: np.ndarray, rhs: np.ndarray) -> ToeDynamics:
    """Stance foot rotating about its toe, from ``M a + h`` (..., 9) and the toe's (x, z) rows (..., 2, 9).

    The base x, z rows give the toe force (5), the joint rows the torques (28); the base pitch row is left over
    as the residual of eq. (11).
    """
    force = rhs[..., :2].copy()  # the x, z base columns of a point Jacobian are the identity
    tau = rhs[..., 3:] - _transposed_product(jacobian[..., 3:], force)
    residual = rhs[..., 2] - np.sum(jacobian[..., 2] * force, axis=-1)
    return ToeDynamics(tau=tau, force=force, residual=residual)


def double_support_dynamics(
    biped: Biped, back: str, q: np.ndarray, v: np.ndarray, a: np.ndarray, front_fx: float
) -> DoubleSupportDynamics:
    """Back toe of leg ``back`` and front heel of the other leg on the ground (``double_support_reactions``)."""
    front = "right" if back == "left" else "left"
    held = np.stack([frame_jacobian(biped, biped.legs[back].toe_frame)[:2],
                     frame_jacobian(biped, biped.legs[front].heel_frame)[:2]]).reshape(4, -1)
    return double_support_reactions(held, inverse_dynamics(biped, q, v, a), front_fx)


def double_support_reactions(jacobian: np.ndarray, rhs: np.ndarray, front_fx: ArrayLike) -> DoubleSupportDynamics:
    """Back toe and front heel on the ground: eq. (14) and the reactions (16), from ``M a + h`` (..., 9).

    ``jacobian`` (..., 4, 9): the (x, z) rows of the back toe, then of the front heel, whose horizontal force
    ``front_fx`` (...) (N) is given (the paper's R2x, eq. (30)); leading (sample) dimensions broadcast.
    """
    front_fx = np.asarray(front_fx, dtype=float)
    toe, heel = jacobian[..., :2, :], jacobian[..., 2:, :]
    # Unknowns (R1x, R1z, R2z); R2x moves to the right-hand side.
    base = np.concatenate([toe[..., :3], heel[..., 1:2, :3]], axis=-2)
    unknown = np.linalg.solve(np.swapaxes(base, -1, -2),
                              (rhs[..., :3] - heel[..., 0, :3] * front_fx[..., None])[..., None])[..., 0]
    back_force = unknown[..., :2]
    front_force = np.stack([np.broadcast_to(front_fx, unknown.shape[:-1]), unknown[..., 2]], axis=-1)
    tau = (rhs[..., 3:] - _transposed_product(toe[..., 3:], back_force)
           - _transposed_product(heel[..., 3:], front_force))
    return DoubleSupportDynamics(tau=tau, back_force=back_force, front_force=front_force)


def _transposed_product(matrix: np.ndarray, vector: np.ndarray) -> np.ndarray:
    """``matrixᵀ vector`` for (..., r, c) and (..., r): (..., c)."""
    return (np.swapaxes(matrix, -1, -2) @ vector[..., None])[..., 0]


def mass_matrix(biped: Biped, q: np.ndarray) -> np.ndarray:
    """The symmetric (9, 9) inertia matrix, armature included."""
    return symmetric(pin.crba(biped.model, biped.data, q))


def symmetric(upper: np.ndarray) -> np.ndarray:
    """The symmetric matrices (..., k, k) whose upper triangles are given (Pinocchio fills only that of ``M``)."""
    return np.where(_upper_triangle(upper.shape[-1]), upper, np.swapaxes(upper, -1, -2))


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
    return Impact.of(solution[:9], solution[9:], frame_position(biped, landing.frame), landing.flat)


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
    return float(moment_about(momentum.vector, com[::2] - point))


def moment_about(momentum: np.ndarray, lever: np.ndarray) -> np.ndarray:
    """The y moment (...) of centroidal momenta (or rates) (..., 6) about points at ``lever`` = com − point (..., 2).

    ``L_y + ((c − p) × h)_y`` with ``h`` the linear part: ``L_y + (c − p)_z h_x − (c − p)_x h_z``.
    """
    return momentum[..., 4] + lever[..., 1] * momentum[..., 0] - lever[..., 0] * momentum[..., 2]


def gravity_moment_about(biped: Biped, point: np.ndarray, q: np.ndarray) -> float:
    """Moment of gravity about a ground point (x, z): ``m g (x_G − x_p)`` (N m), the right side of eq. (11)."""
    com = pin.centerOfMass(biped.model, biped.data, q)
    return float(biped.mass * biped.gravity * (com[0] - point[0]))
