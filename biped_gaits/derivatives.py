"""Forward-mode derivatives of the constrained motion and the contact dynamics, from Pinocchio's analytic ones.

A **tangent** is the Jacobian of a quantity with respect to the n gait parameters: an array ``(dim, n)``. The
functions here turn tangents of the chosen coordinates into tangents of ``q``, ``v``, ``a``, of the joint
torques and of the contact forces, by the implicit-function theorem on the relations that define them:

* a constrained state (``charts``): ``S q = c`` with the held points fixed, ``S v = ċ`` with ``J v = 0``,
  ``S a = c̈`` with the held points' classical acceleration ``J a + J̇ v = 0``;
* the contact dynamics (``dynamics``): ``M a + h = Sᵀ τ + Σ Jᵀ λ``;
* the impact map: ``M (v⁺ − v⁻) = Jᵀ Λ``, ``J v⁺ = 0``.

Pinocchio provides the partial derivatives: ``computeForwardKinematicsDerivatives`` with
``getFrameAccelerationDerivatives`` for the held points (taken in ``LOCAL`` and turned to world axes here:
Pinocchio's ``LOCAL_WORLD_ALIGNED`` derivatives with respect to ``q`` are not those of the world-axis velocity of
a moving point), ``computeRNEADerivatives`` for ``M a + h``, ``computeGeneralizedGravityDerivatives``. The
derivative of ``Jᵀ λ`` at constant world force is the planar kinematic Hessian of the point
(``force_hessian``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .biped import Biped
from .charts import OMEGA
from .contact import PLANAR_ROWS, Contact

LOCAL = pin.ReferenceFrame.LOCAL


@dataclass(frozen=True)
class PointMotion:
    """Motion of a frame origin, rows (x, z, pitch) in world axes, and its partial derivatives (3, 9).

    ``acceleration`` is the classical acceleration (the second time derivative of the position and pitch).
    """

    jacobian: np.ndarray
    velocity: np.ndarray
    velocity_q: np.ndarray
    acceleration: np.ndarray
    acceleration_q: np.ndarray
    acceleration_v: np.ndarray


def kinematics_derivatives(biped: Biped, q: np.ndarray, v: np.ndarray, a: np.ndarray | None = None) -> None:
    """Pinocchio's forward-kinematics derivatives at ``(q, v, a)`` (``a = 0`` when omitted) and frame placements."""
    model, data = biped.model, biped.data
    pin.computeForwardKinematicsDerivatives(model, data, q, v, np.zeros(model.nv) if a is None else a)
    pin.updateFramePlacements(model, data)


def point_motion(biped: Biped, frame: int) -> PointMotion:
    """Motion of a frame origin and its derivatives; needs ``kinematics_derivatives`` first."""
    model, data = biped.model, biped.data
    v_dq, a_dq, a_dv, a_da = (d[PLANAR_ROWS] for d in pin.getFrameAccelerationDerivatives(model, data, frame, LOCAL))
    velocity = pin.getFrameVelocity(model, data, frame, LOCAL).vector[PLANAR_ROWS]
    spatial = pin.getFrameAcceleration(model, data, frame, LOCAL).vector[PLANAR_ROWS]
    rotation = data.oMf[frame].rotation[np.ix_([0, 2], [0, 2])]
    linear, rate, pitch = velocity[:2], velocity[2], a_da[2]
    # Classical acceleration in the frame's axes: spatial linear part + ω × v = a + ω Ω v.
    turned = OMEGA @ linear
    classical = spatial[:2] + rate * turned
    classical_q = a_dq[:2] + np.outer(turned, v_dq[2]) + rate * OMEGA @ v_dq[:2]
    classical_v = a_dv[:2] + np.outer(turned, pitch) + rate * OMEGA @ a_da[:2]
    # World axes: x_w = R x_l, ∂(R x_l)/∂q = R ∂x_l/∂q + Ω x_w ⊗ ∂θ/∂q (the pitch's Jacobian is J's last row).
    world_velocity, world_acceleration = rotation @ linear, rotation @ classical
    return PointMotion(
        jacobian=np.vstack([rotation @ a_da[:2], pitch]),
        velocity=np.append(world_velocity, rate),
        velocity_q=np.vstack([rotation @ v_dq[:2] + np.outer(OMEGA @ world_velocity, pitch), v_dq[2]]),
        acceleration=np.append(world_acceleration, spatial[2]),
        acceleration_q=np.vstack([rotation @ classical_q + np.outer(OMEGA @ world_acceleration, pitch), a_dq[2]]),
        acceleration_v=np.vstack([rotation @ classical_v, a_dv[2]]),
    )


def force_hessian(biped: Biped, frame: int, force: np.ndarray) -> np.ndarray:
    """``∂(Jᵀ f)/∂q`` (9, 9) for a constant world force ``f`` (fx, fz) at a frame origin ``p``: ``Σ f_k ∇² p_k``.

    In the plane, for revolute joints i, j (the base pitch included) between the world and the point,
    ``∂p/∂q_i = Ω (p − p_i)`` and ``∂²p/∂q_i ∂q_j = −(p − p_later)``, where ``p_later`` is the origin of the one
    of i, j further from the root; prismatic base coordinates add nothing. Needs frame placements.
    """
    data = biped.data
    joints, index = biped.revolute_chain(frame)
    point = data.oMf[frame].translation
    lever = np.array([force @ (point - data.oMi[j].translation)[[0, 2]] for j in joints])
    order = np.arange(len(joints))
    hessian = np.zeros((biped.model.nv, biped.model.nv))
    hessian[np.ix_(index, index)] = -lever[np.maximum.outer(order, order)]
    return hessian


@dataclass(frozen=True)
class HeldContacts:
    """The held contacts' stacked rows at one state (m, 9), from ``point_motion``.

    The Jacobian and the partial derivatives of the velocity and of the classical acceleration.
    """

    jacobian: np.ndarray
    velocity_q: np.ndarray
    acceleration_q: np.ndarray
    acceleration_v: np.ndarray

    @classmethod
    def of(cls, biped: Biped, contacts: list[Contact]) -> HeldContacts:
        """Stack the rows of ``contacts``; needs ``kinematics_derivatives`` first."""
        motions = [(point_motion(biped, c.frame), c.rows) for c in contacts]
        return cls(*(np.vstack([getattr(m, name)[:rows] for m, rows in motions])
                     for name in ("jacobian", "velocity_q", "acceleration_q", "acceleration_v")))


def constrained_tangents(
    held: HeldContacts, selectors: np.ndarray, coordinates: np.ndarray | None, rates: np.ndarray,
    accelerations: np.ndarray | None = None, held_position: np.ndarray | None = None,
    configuration: np.ndarray | None = None,
) -> tuple[np.ndarray, ...]:
    """Tangents of ``q``, ``v`` (and ``a``) (9, n) of a constrained state from those of its selected coordinates.

    Args:
        held: the held contacts at the state.
        selectors: (k, 9) rows, ``k`` + the contact rows = 9.
        coordinates: (k, n) tangent of ``S q``.
        rates: (k, n) tangent of ``S v``.
        accelerations: (k, n) tangent of ``S a``.
        held_position: (m, n) tangent of where the held points are (zero when they do not move with the
            parameters).
        configuration: the tangent of ``q`` (9, n) when it is known (then ``coordinates`` is not used).

    Returns:
        ``(dq, dv)`` or, with ``accelerations``, ``(dq, dv, da)``.
    """
    system = np.vstack([held.jacobian, selectors])
    try:
        inverse = np.linalg.inv(system)
    except np.linalg.LinAlgError:  # a degenerate chart (``charts._solve``): keep the tangents finite
        inverse = np.linalg.pinv(system)
    if configuration is None:
        assert coordinates is not None
        position = np.zeros((held.jacobian.shape[0], coordinates.shape[1])) if held_position is None else held_position
        configuration = inverse @ np.vstack([position, coordinates])
    dq = configuration
    dv = inverse @ np.vstack([-held.velocity_q @ dq, rates])
    if accelerations is None:
        return dq, dv
    da = inverse @ np.vstack([-(held.acceleration_q @ dq + held.acceleration_v @ dv), accelerations])
    return dq, dv, da


def symmetric(upper: np.ndarray) -> np.ndarray:
    """The symmetric matrix whose upper triangle is given (Pinocchio fills only the upper triangle of ``M``)."""
    return np.triu(upper) + np.triu(upper, 1).T


def inverse_dynamics_tangent(biped: Biped, q: np.ndarray, v: np.ndarray, a: np.ndarray, dq: np.ndarray,
                             dv: np.ndarray, da: np.ndarray) -> np.ndarray:
    """Tangent (9, n) of ``M(q) a + h(q, v)`` (``computeRNEADerivatives``, armature included)."""
    by_q, by_v, mass = pin.computeRNEADerivatives(biped.model, biped.data, q, v, a)
    return by_q @ dq + by_v @ dv + symmetric(mass) @ da


def mass_product_q(biped: Biped, q: np.ndarray, w: np.ndarray) -> np.ndarray:
    """``∂(M(q) w)/∂q`` (9, 9): the q-derivative of ``rnea(q, 0, w)`` less that of gravity."""
    model, data = biped.model, biped.data
    by_q = np.array(pin.computeRNEADerivatives(model, data, q, np.zeros(model.nv), w)[0])
    return by_q - pin.computeGeneralizedGravityDerivatives(model, data, q)


def sample_tangents(biped: Biped, contacts: list[Contact], selectors: np.ndarray,
                    state: tuple[np.ndarray, np.ndarray, np.ndarray], coordinates: tuple[np.ndarray, ...],
                    held_position: np.ndarray | None = None) -> tuple[HeldContacts, tuple[np.ndarray, ...]]:
    """The held contacts at a sampled state ``(q, v, a)`` and the tangents ``(dq, dv, da)`` of the state.

    ``coordinates``: the tangents of ``S q``, ``S v``, ``S a`` (``constrained_tangents``).
    """
    kinematics_derivatives(biped, *state)
    held = HeldContacts.of(biped, contacts)
    coordinate, rate, acceleration = coordinates
    return held, constrained_tangents(held, selectors, coordinate, rate, acceleration, held_position=held_position)


def unknowns_tangent(biped: Biped, state: tuple[np.ndarray, ...], tangents: tuple[np.ndarray, ...],
                     columns: np.ndarray, forces: list[tuple[int, np.ndarray]], rows: np.ndarray | None = None,
                     given: np.ndarray | None = None) -> np.ndarray:
    """Tangent of the unknowns ``u`` (torques, then contact forces) of ``B(q) u = M a + h − (given forces)``.

    Args:
        biped: the robot, its data at the state (frame placements).
        state: ``(q, v, a)``.
        tangents: their tangents ``(dq, dv, da)`` (9, n).
        columns: ``B`` (9, k): the columns ``Sᵀ`` of the torques, then ``Jᵀ`` of each unknown force component.
        forces: every contact force (frame, world force (fx, fz)) at its value; their ``∂(Jᵀ f)/∂q`` moves to
            the right-hand side.
        rows: the k equations that give the unknowns (all 9 by default; the others are left over, as the
            under-actuated row of a toe rotation).
        given: (9, n) the tangent of the given forces' ``Jᵀ f`` at constant ``q``.
    """
    rhs = inverse_dynamics_tangent(biped, *state, *tangents)
    bending = sum((force_hessian(biped, frame, force) for frame, force in forces), np.zeros((9, 9)))
    rhs = rhs - bending @ tangents[0] - (0.0 if given is None else given)
    selected = slice(None) if rows is None else rows
    return np.linalg.solve(columns[selected], rhs[selected])


def momentum_tangents(biped: Biped, point: np.ndarray, q: np.ndarray, v: np.ndarray, a: np.ndarray,
                      dq: np.ndarray, dv: np.ndarray, da: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Tangents (n,) of the angular momentum about a fixed ground point, of its rate and of gravity's moment.

    The quantities of ``dynamics.angular_momentum_about``, ``angular_momentum_rate_about`` and
    ``gravity_moment_about``: ``σ = L_G + ((c − p) × h)_y``, ``σ̇ = L̇_G + ((c − p) × ḣ)_y`` with ``h = m v_G``,
    and ``m g (x_G − x_p)``, from ``computeCentroidalDynamicsDerivatives``, the centroidal map and
    ``jacobianCenterOfMass``.
    """
    model, data = biped.model, biped.data
    h_q, rate_q, rate_v, rate_a = pin.computeCentroidalDynamicsDerivatives(model, data, q, v, a)
    momentum, rate = data.hg.vector.copy(), data.dhg.vector.copy()
    lever = data.com[0][[0, 2]] - point
    centroidal_map = pin.computeCentroidalMap(model, data, q)
    com = pin.jacobianCenterOfMass(model, data, q)[[0, 2]] @ dq
    d_momentum = h_q @ dq + centroidal_map @ dv
    d_rate = rate_q @ dq + rate_v @ dv + rate_a @ da

    def about_point(value: np.ndarray, tangent: np.ndarray) -> np.ndarray:
        return (tangent[4] + com[1] * value[0] + lever[1] * tangent[0] - com[0] * value[2] - lever[0] * tangent[2])

    return about_point(momentum, d_momentum), about_point(rate, d_rate), biped.mass * biped.gravity * com[0]
