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

The Pinocchio outputs at a phase's samples are **recorded** in one pass over them (``record_motion``), and
turned into tangents by batched linear algebra over the samples: every function below takes arrays with any
leading (sample) dimensions.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin

from ..robot.biped import Biped
from . import compiled
from . import dynamics as dynamics_module
from .charts import OMEGA
from .contact import PLANAR_SLICE, Contact

LOCAL = pin.ReferenceFrame.LOCAL


class PointMotion:
    """Motion of a frame origin, rows (x, z, pitch) in world axes, and its partial derivatives (..., 3, 9).

    ``acceleration`` is the classical acceleration (the second time derivative of the position and pitch). From
    a frame's record (batched); each quantity is computed when first read: a transition reads only the
    Jacobian or the velocity's rows.
    """

    def __init__(self, record: FrameRecord):
        self.record = record

    @cached_property
    def jacobian(self) -> np.ndarray:
        """The (x, z, pitch) rows of ``J`` (..., 3, 9)."""
        return _rows(self.record.rotation @ self.record.jacobian[..., :2, :], self._pitch)

    @cached_property
    def velocity(self) -> np.ndarray:
        """(..., 3): world (x, z) velocity, m/s, and pitch rate, rad/s."""
        return np.concatenate([self._world_velocity, self._rate[..., None]], axis=-1)

    @cached_property
    def velocity_q(self) -> np.ndarray:
        """``∂velocity/∂q`` (..., 3, 9): ``∂(R x_l)/∂q = R ∂x_l/∂q + Ω x_w ⊗ ∂θ/∂q``."""
        v_dq = self.record.velocity_q
        return _rows(self.record.rotation @ v_dq[..., :2, :] + _outer(self._world_velocity @ OMEGA.T, self._pitch),
                     v_dq[..., 2, :])

    @cached_property
    def acceleration(self) -> np.ndarray:
        """(..., 3): the classical acceleration, world (x, z) m/s², and the pitch's, rad/s²."""
        return np.concatenate([self._world_acceleration, self.record.acceleration[..., 2:]], axis=-1)

    @cached_property
    def acceleration_q(self) -> np.ndarray:
        """``∂acceleration/∂q`` (..., 3, 9)."""
        record = self.record
        v_dq = record.velocity_q
        classical_q = (record.acceleration_q[..., :2, :] + _outer(self._turned, v_dq[..., 2, :])
                       + self._rate[..., None, None] * (OMEGA @ v_dq[..., :2, :]))
        return _rows(record.rotation @ classical_q + _outer(self._world_acceleration @ OMEGA.T, self._pitch),
                     record.acceleration_q[..., 2, :])

    @cached_property
    def acceleration_v(self) -> np.ndarray:
        """``∂acceleration/∂v`` (..., 3, 9)."""
        record = self.record
        classical_v = (record.acceleration_v[..., :2, :] + _outer(self._turned, self._pitch)
                       + self._rate[..., None, None] * (OMEGA @ record.jacobian[..., :2, :]))
        return _rows(record.rotation @ classical_v, record.acceleration_v[..., 2, :])

    @property
    def _pitch(self) -> np.ndarray:
        """The pitch's Jacobian row (..., 9): J's last row."""
        return self.record.jacobian[..., 2, :]

    @property
    def _rate(self) -> np.ndarray:
        return self.record.velocity[..., 2]

    @cached_property
    def _turned(self) -> np.ndarray:
        """``Ω`` times the linear velocity in the frame's axes (..., 2)."""
        return self.record.velocity[..., :2] @ OMEGA.T

    @cached_property
    def _world_velocity(self) -> np.ndarray:
        return (self.record.rotation @ self.record.velocity[..., :2, None])[..., 0]

    @cached_property
    def _world_acceleration(self) -> np.ndarray:
        """``R`` times the classical acceleration in the frame's axes: spatial linear part + ω × v = a + ω Ω v."""
        classical = self.record.acceleration[..., :2] + self._rate[..., None] * self._turned
        return (self.record.rotation @ classical[..., None])[..., 0]


class FrameRecord(NamedTuple):
    """Pinocchio's outputs for a frame at one state.

    Planar rows (x, z, pitch) in the frame's axes (``LOCAL``) of the velocity and acceleration derivatives, of
    the velocity and of the spatial acceleration; the rotation (x, z); the frame's origin (x, z) and the (x, z)
    rows (2, J) of the Jacobian's columns of the revolute joints from the world to the frame (``chain``).
    """

    velocity_q: np.ndarray
    acceleration_q: np.ndarray
    acceleration_v: np.ndarray
    jacobian: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    rotation: np.ndarray
    origin: np.ndarray
    revolute_columns: np.ndarray

    @property
    def chain(self) -> np.ndarray:
        """The origins (x, z) of the revolute joints from the world to the frame, then of the frame (..., J + 1, 2).

        From the Jacobian's columns in world axes, ``∂p/∂q_i = Ω (p − p_i)`` (``force_hessian``): computed on
        the stacked records, not at every sample.
        """
        world = self.rotation @ self.revolute_columns
        joints = self.origin[..., None, :] - np.swapaxes(world, -1, -2) @ OMEGA
        return np.concatenate([joints, self.origin[..., None, :]], axis=-2)


class DynamicsRecord(NamedTuple):
    """``computeRNEADerivatives`` at one state: ``∂(M a + h)/∂q``, ``∂/∂v``, the symmetric ``M`` (9, 9), ``M a + h``."""

    by_q: np.ndarray
    by_v: np.ndarray
    mass: np.ndarray
    rhs: np.ndarray


class MomentumRecord(NamedTuple):
    """``computeCentroidalDynamicsDerivatives`` at one state, for ``momentum_tangents``.

    With the momentum, its rate, the centroidal map, the centre of mass's (x, z) Jacobian and its offset from a
    ground point.
    """

    momentum_q: np.ndarray
    rate_q: np.ndarray
    rate_v: np.ndarray
    rate_a: np.ndarray
    momentum: np.ndarray
    rate: np.ndarray
    centroidal_map: np.ndarray
    com_jacobian: np.ndarray
    lever: np.ndarray


@dataclass(frozen=True)
class MotionRecords:
    """Pinocchio's outputs at N states (``record_motion``): a leading sample axis, none for one state.

    ``frames``: one record per frame asked for; ``dynamics`` and ``momentum`` when asked for.
    """

    frames: list[FrameRecord]
    recorded_dynamics: DynamicsRecord | None
    recorded_momentum: MomentumRecord | None

    @property
    def dynamics(self) -> DynamicsRecord:
        """The dynamics' record (``record_motion(..., dynamics=True)``)."""
        if self.recorded_dynamics is None:
            raise ValueError("the dynamics were not recorded: call record_motion(..., dynamics=True)")
        return self.recorded_dynamics

    @property
    def momentum(self) -> MomentumRecord:
        """The momentum's record (``record_motion(..., momentum_point=point)``)."""
        if self.recorded_momentum is None:
            raise ValueError("the momentum was not recorded: call record_motion(..., momentum_point=point)")
        return self.recorded_momentum


def record_motion(biped: Biped, q: np.ndarray, v: np.ndarray, a: np.ndarray | None = None, frames: Sequence[int] = (),
                  dynamics: bool = False, momentum_point: np.ndarray | None = None) -> MotionRecords:
    """Pinocchio's partial derivatives at the states ``(q, v, a)`` (N, 9), or at one state (9,); ``a = 0`` if omitted.

    One pass over the states: ``computeForwardKinematicsDerivatives`` for the ``frames`` (their velocities and
    spatial accelerations follow from the derivatives, ``V = J v`` and ``A = J a + ½ (∂A/∂v) v``: ``J̇ v`` is
    quadratic in ``v``), ``computeRNEADerivatives`` with ``dynamics`` (its ``rnea`` is ``rhs``), and
    ``computeCentroidalDynamicsDerivatives`` with ``momentum_point`` (a fixed ground point (x, z)).
    """
    single = np.ndim(q) == 1
    q, v = np.atleast_2d(q), np.atleast_2d(v)
    a = np.zeros_like(q) if a is None else np.atleast_2d(a)
    passes = _pinocchio_pass(biped, q, v, a, frames, dynamics, momentum_point)
    partials, placements, by_q, by_v, mass, rhs, momentum_partials, momentum, centroidal_map, com, lever = passes
    records = [_frame_record(biped, frame, partials[i], placements[i], v, a) for i, frame in enumerate(frames)]
    dynamics_record = DynamicsRecord(by_q, by_v, dynamics_module.symmetric(mass), rhs) if dynamics else None
    momentum_record = None
    if momentum_point is not None:
        momentum_q, rate_q, rate_v, rate_a = np.moveaxis(momentum_partials, 1, 0)
        momentum_record = MomentumRecord(momentum_q, rate_q, rate_v, rate_a, momentum[:, 0], momentum[:, 1],
                                         centroidal_map, com, lever)
    result = MotionRecords(records, dynamics_record, momentum_record)
    return _first(result) if single else result


def _pinocchio_pass(biped: Biped, q: np.ndarray, v: np.ndarray, a: np.ndarray, frames: Sequence[int], dynamics: bool,
                    momentum_point: np.ndarray | None) -> tuple[Any, ...]:
    """The loop of ``record_motion`` over the states (N, 9): Pinocchio's outputs, ``None`` where not asked for."""
    model, data = biped.model, biped.data
    n, nv = q.shape
    partials, placements = np.empty((len(frames), n, 4, 3, nv)), np.empty((len(frames), n, 4, 4))
    by_q: Any = None
    by_v = mass = rhs = momentum_partials = momentum = centroidal_map = com = lever = by_q
    if dynamics:
        by_q, by_v, mass, rhs = np.empty((n, nv, nv)), np.empty((n, nv, nv)), np.empty((n, nv, nv)), np.empty((n, nv))
    if momentum_point is not None:
        momentum_partials, momentum = np.empty((n, 4, 6, nv)), np.empty((n, 2, 6))
        centroidal_map, com, lever = np.empty((n, 6, nv)), np.empty((n, 2, nv)), np.empty((n, 2))
    for k in range(n):
        if frames:
            pin.computeForwardKinematicsDerivatives(model, data, q[k], v[k], a[k])
            for i, frame in enumerate(frames):
                for j, partial in enumerate(pin.getFrameAccelerationDerivatives(model, data, frame, LOCAL)):
                    partials[i, k, j] = partial[PLANAR_SLICE]
                placements[i, k] = pin.updateFramePlacement(model, data, frame).homogeneous
        if by_q is not None:
            by_q[k], by_v[k], mass[k] = pin.computeRNEADerivatives(model, data, q[k], v[k], a[k])
            rhs[k] = data.tau
        if momentum_point is not None:
            momentum_partials[k] = pin.computeCentroidalDynamicsDerivatives(model, data, q[k], v[k], a[k])
            momentum[k, 0], momentum[k, 1] = data.hg.vector, data.dhg.vector
            lever[k] = data.com[0][::2] - momentum_point
            centroidal_map[k] = pin.computeCentroidalMap(model, data, q[k])
            com[k] = pin.jacobianCenterOfMass(model, data, q[k])[::2]
    return partials, placements, by_q, by_v, mass, rhs, momentum_partials, momentum, centroidal_map, com, lever


def _frame_record(biped: Biped, frame: int, partials: np.ndarray, placements: np.ndarray, v: np.ndarray,
                  a: np.ndarray) -> FrameRecord:
    """A frame's record at N states from its partial derivatives (N, 4, 3, 9) and placements (N, 4, 4)."""
    v_dq, a_dq, a_dv, a_da = partials[:, 0], partials[:, 1], partials[:, 2], partials[:, 3]
    _, index = biped.revolute_chain(frame)
    velocity = (a_da @ v[..., None])[..., 0]
    acceleration = (a_da @ a[..., None] + 0.5 * (a_dv @ v[..., None]))[..., 0]
    return FrameRecord(v_dq, a_dq, a_dv, a_da, velocity, acceleration, placements[:, 0:3:2, 0:3:2],
                       placements[:, 0:3:2, 3], a_da[:, :2, index])


def _first(records: MotionRecords) -> MotionRecords:
    """The records of the first state, without the sample axis."""
    def first(record: Any) -> Any:
        return None if record is None else type(record)(*(field[0] for field in record))

    return MotionRecords([first(r) for r in records.frames], first(records.recorded_dynamics),
                         first(records.recorded_momentum))


def _outer(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Batched outer product of (..., i) and (..., j)."""
    return a[..., :, None] * b[..., None, :]


def _rows(top: np.ndarray, last: np.ndarray) -> np.ndarray:
    """(..., 2, 9) linear rows and (..., 9) pitch row as (..., 3, 9)."""
    return np.concatenate([top, last[..., None, :]], axis=-2)


def force_hessian(biped: Biped, frame: int, chain: np.ndarray, force: np.ndarray) -> np.ndarray:
    """``∂(Jᵀ f)/∂q`` (..., 9, 9) for a constant world force ``f`` (..., 2) at a frame origin ``p``: ``Σ f_k ∇² p_k``.

    In the plane, for revolute joints i, j (the base pitch included) between the world and the point,
    ``∂p/∂q_i = Ω (p − p_i)`` and ``∂²p/∂q_i ∂q_j = −(p − p_later)``, where ``p_later`` is the origin of the one
    of i, j further from the root; prismatic base coordinates add nothing. ``chain`` (..., J + 1, 2): the
    joints' origins, then the point (``FrameRecord.chain``).
    """
    _, index = biped.revolute_chain(frame)
    lever = ((chain[..., -1:, :] - chain[..., :-1, :]) @ force[..., :, None])[..., 0]
    order = np.arange(len(index))
    hessian = np.zeros((*lever.shape[:-1], biped.model.nv, biped.model.nv))
    hessian[..., index[:, None], index[None, :]] = -lever[..., np.maximum.outer(order, order)]
    return hessian


class HeldContacts:
    """The held contacts' stacked rows (..., m, 9), each computed when first read.

    The Jacobian and the partial derivatives of the velocity and of the classical acceleration.
    """

    def __init__(self, motions: list[tuple[PointMotion, int]]):
        self.motions = motions

    def _stacked(self, name: str) -> np.ndarray:
        return np.concatenate([getattr(m, name)[..., :rows, :] for m, rows in self.motions], axis=-2)

    @cached_property
    def jacobian(self) -> np.ndarray:
        """``J`` (..., m, 9)."""
        return self._stacked("jacobian")

    @cached_property
    def velocity_q(self) -> np.ndarray:
        """``∂(J v)/∂q`` (..., m, 9)."""
        return self._stacked("velocity_q")

    @cached_property
    def acceleration_q(self) -> np.ndarray:
        """``∂(J a + J̇ v)/∂q`` (..., m, 9)."""
        return self._stacked("acceleration_q")

    @cached_property
    def acceleration_v(self) -> np.ndarray:
        """``∂(J a + J̇ v)/∂v`` (..., m, 9)."""
        return self._stacked("acceleration_v")

    @classmethod
    def of(cls, records: list[FrameRecord], contacts: list[Contact]) -> HeldContacts:
        """Stack the rows of ``contacts`` from their frames' records (one record per contact, same order)."""
        return cls([(PointMotion(r), c.rows) for r, c in zip(records, contacts, strict=True)])

    @classmethod
    def at(cls, biped: Biped, contacts: list[Contact], q: np.ndarray, v: np.ndarray,
           a: np.ndarray | None = None) -> HeldContacts:
        """At the state ``(q, v, a)`` (``a = 0`` when omitted)."""
        return cls.of(record_motion(biped, q, v, a, [c.frame for c in contacts]).frames, contacts)


def _inverse(system: np.ndarray) -> np.ndarray:
    try:
        return np.linalg.inv(system)
    except np.linalg.LinAlgError:  # a degenerate chart (``charts._solve``): keep the tangents finite
        return np.linalg.pinv(system)


def constrained_tangents(
    held: HeldContacts, selectors: np.ndarray, coordinates: np.ndarray | None, rates: np.ndarray | None,
    accelerations: np.ndarray | None = None, held_position: np.ndarray | None = None,
    configuration: np.ndarray | None = None,
) -> tuple[np.ndarray, ...]:
    """Tangents of ``q``, ``v`` (and ``a``) (..., 9, n) of constrained states from those of their coordinates.

    Args:
        held: the held contacts at the states.
        selectors: (k, 9) rows, ``k`` + the contact rows = 9.
        coordinates: (..., k, n) tangent of ``S q``.
        rates: (..., k, n) tangent of ``S v``; None for the configuration's alone.
        accelerations: (..., k, n) tangent of ``S a`` (with ``rates``).
        held_position: (..., m, n) tangent of where the held points are (zero when they do not move with the
            parameters).
        configuration: the tangent of ``q`` (..., 9, n) when it is known (then ``coordinates`` is not used).

    Returns:
        ``(dq, dv)``, ``(dq,)`` without ``rates`` or, with ``accelerations``, ``(dq, dv, da)``.
    """
    lead = held.jacobian.shape[:-2]
    inverse = _inverse(np.concatenate([held.jacobian, np.broadcast_to(selectors, (*lead, *selectors.shape))],
                                      axis=-2))
    if configuration is None:
        assert coordinates is not None
        position = (np.zeros((*coordinates.shape[:-2], held.jacobian.shape[-2], coordinates.shape[-1]))
                    if held_position is None else np.broadcast_to(held_position, (*coordinates.shape[:-2],
                                                                                  *held_position.shape[-2:])))
        configuration = inverse @ np.concatenate([position, coordinates], axis=-2)
    dq = configuration
    if rates is None:
        return (dq,)
    dv = inverse @ np.concatenate([-held.velocity_q @ dq, rates], axis=-2)
    if accelerations is None:
        return dq, dv
    da = inverse @ np.concatenate([-(held.acceleration_q @ dq + held.acceleration_v @ dv), accelerations], axis=-2)
    return dq, dv, da


def held_state_tangents(biped: Biped, contacts: list[Contact], q: np.ndarray, v: np.ndarray, selectors: np.ndarray,
                        coordinates: np.ndarray | None = None, rates: np.ndarray | None = None,
                        held_position: np.ndarray | None = None,
                        configuration: np.ndarray | None = None) -> tuple[np.ndarray, ...]:
    """``constrained_tangents`` at one state ``(q, v)`` (9,) with ``contacts`` held (``HeldContacts.at``).

    The compiled core (``compiled``) computes it in one call; ``(dq,)`` without ``rates``, else ``(dq, dv)``.
    """
    core = compiled.core()
    if core is None:
        return constrained_tangents(HeldContacts.at(biped, contacts, q, v), selectors, coordinates, rates,
                                    held_position=held_position, configuration=configuration)
    if configuration is None and held_position is None and coordinates is not None:
        held_position = np.zeros((sum(c.rows for c in contacts), coordinates.shape[-1]))
    return tuple(core.held_state_tangents(biped.model, biped.data, [c.frame for c in contacts],
                                          [c.rows for c in contacts], q, v, selectors, coordinates, rates,
                                          held_position, configuration))


def inverse_dynamics_tangent(record: DynamicsRecord, dq: np.ndarray, dv: np.ndarray, da: np.ndarray) -> np.ndarray:
    """Tangent (..., 9, n) of ``M(q) a + h(q, v)``."""
    return record.by_q @ dq + record.by_v @ dv + record.mass @ da


def mass_product_q(biped: Biped, q: np.ndarray, w: np.ndarray) -> np.ndarray:
    """``∂(M(q) w)/∂q`` (9, 9): the q-derivative of ``rnea(q, 0, w)`` less that of gravity."""
    model, data = biped.model, biped.data
    by_q = np.array(pin.computeRNEADerivatives(model, data, q, np.zeros(model.nv), w)[0])
    return by_q - pin.computeGeneralizedGravityDerivatives(model, data, q)


def unknowns_tangent(dynamics: DynamicsRecord, tangents: tuple[np.ndarray, ...], columns: np.ndarray,
                     bending: np.ndarray, rows: np.ndarray | None = None,
                     given: np.ndarray | None = None) -> np.ndarray:
    """Tangent of the unknowns ``u`` (torques, then contact forces) of ``B(q) u = M a + h − (given forces)``.

    Args:
        dynamics: the record at the states.
        tangents: ``(dq, dv, da)`` (..., 9, n).
        columns: ``B`` (..., 9, k): the columns ``Sᵀ`` of the torques, then ``Jᵀ`` of each unknown force.
        bending: (..., 9, 9) ``∂(Σ Jᵀ f)/∂q`` of every contact force at its value (``force_hessian``).
        rows: the k equations that give the unknowns (all 9 by default; the others are left over, as the
            under-actuated row of a toe rotation).
        given: (..., 9, n) the tangent of the given forces' ``Jᵀ f`` at constant ``q``.
    """
    dq, dv, da = tangents
    # The tangent of M a + h (``inverse_dynamics_tangent``) less ``bending @ dq``: the q-terms in one product.
    rhs = (dynamics.by_q - bending) @ dq + dynamics.by_v @ dv + dynamics.mass @ da
    if given is not None:
        rhs = rhs - given
    if rows is not None:
        columns, rhs = columns[..., rows, :], rhs[..., rows, :]
    return np.linalg.solve(columns, rhs)


def momentum_tangents(biped: Biped, record: MomentumRecord, dq: np.ndarray, dv: np.ndarray,
                      da: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Tangents (..., n) of the angular momentum about a fixed ground point, of its rate and of gravity's moment.

    The quantities of ``dynamics.angular_momentum_about``, ``angular_momentum_rate_about`` and
    ``gravity_moment_about``: ``σ = L_G + ((c − p) × h)_y``, ``σ̇ = L̇_G + ((c − p) × ḣ)_y`` with ``h = m v_G``,
    and ``m g (x_G − x_p)``, from ``computeCentroidalDynamicsDerivatives``, the centroidal map and
    ``jacobianCenterOfMass``.
    """
    com = record.com_jacobian @ dq
    d_momentum = record.momentum_q @ dq + record.centroidal_map @ dv
    d_rate = record.rate_q @ dq + record.rate_v @ dv + record.rate_a @ da
    lever = record.lever[..., :, None]

    def about_point(value: np.ndarray, tangent: np.ndarray) -> np.ndarray:
        return (tangent[..., 4, :] + com[..., 1, :] * value[..., 0, None] + lever[..., 1, :] * tangent[..., 0, :]
                - com[..., 0, :] * value[..., 2, None] - lever[..., 0, :] * tangent[..., 2, :])

    return (about_point(record.momentum, d_momentum), about_point(record.rate, d_rate),
            biped.mass * biped.gravity * com[..., 0, :])
