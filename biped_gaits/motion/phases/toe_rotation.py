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

from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin

from ...options import GaitOptions
from ...robot.biped import Biped
from .. import charts, compiled, constraints, contact, derivatives, dynamics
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
    core = compiled.core()
    if core is not None:
        compiled_phase = _compiled_phase(core, robot, stance, start, end, initial_rate, grid, t0, options, tangents)
        if compiled_phase is not None:  # else a singular sample: the reference below solves it in least squares
            return compiled_phase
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
    path_tangents = None
    if tangents is not None:
        d_initial = tangents["initial_rate"]
        d_data = np.stack([selectors @ tangents["start_q"],
                           (selectors @ tangents["start_v"] - np.outer(selectors @ v0, d_initial) / initial_rate)
                           / initial_rate, tangents["end_path"], tangents["end_slope"]])
        path_tangents = tuple(np.einsum("kr,rjn->kjn", b, d_data) for b in (basis.values, basis.first, basis.second))
    frames = ToeFrames(held[0], toe, (swing.toe_frame, swing.heel_frame))
    along = _path(robot, frames, selectors, q, slope, curvature, path_tangents)
    v1, a1, points, lever = along.v1, along.a1, along.points, along.lever
    inertia = dynamics.moment_about(along.momentum, lever)
    inertia_rate = dynamics.moment_about(along.momentum_rate, lever)
    gravity_moment = robot.mass * robot.gravity * lever[:, 0]
    integral = law @ (gravity_moment * inertia)[nodes]
    momentum_squared = (inertia[0] * initial_rate) ** 2 + 2.0 * integral
    rate = np.sqrt(np.maximum(momentum_squared, MIN_RATE_SQUARED)) / np.maximum(inertia, MIN_RATE_SQUARED)
    acceleration = (gravity_moment - inertia_rate * rate**2) / np.maximum(inertia, MIN_RATE_SQUARED)
    elapsed = law @ (1.0 / rate)[nodes]
    duration = float(elapsed[-1])
    v = v1 * rate[:, None]
    a = a1 * rate[:, None] ** 2 + v1 * acceleration[:, None]
    state_tangents = None
    if tangents is not None:
        dq, dv1, da1 = along.dq, along.dv1, along.da1
        time_law = _time_law_tangents(
            (inertia, inertia_rate, gravity_moment, momentum_squared, rate, acceleration, initial_rate),
            (along.d_inertia, along.d_inertia_rate, along.d_gravity, d_initial), grid)
        d_momentum_squared, d_rate, d_acceleration, d_elapsed = time_law
        dv = dv1 * rate[:, None, None] + v1[:, :, None] * d_rate[:, None, :]
        da = (da1 * rate[:, None, None] ** 2 + 2.0 * a1[:, :, None] * (rate[:, None] * d_rate)[:, None, :]
              + dv1 * acceleration[:, None, None] + v1[:, :, None] * d_acceleration[:, None, :])
        state_tangents = (dq, dv, da)
    result = _dynamics(robot, frames, q, v, a, along, state_tangents)
    torque, force, dtorque, dforce = result.tau, result.force, result.dtau, result.dforce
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
        assert path_tangents is not None
        times = tangents["t0"][None, :] + d_elapsed
        phase.jacobians = PhaseJacobians.of(phase, dtorque, -grid.weights[:, None] * d_rate / rate[:, None] ** 2,
                                            d_elapsed[-1], dq[-1], dv[-1], {
            "actuators": constraints.actuator_limits_tangent(robot, dtorque, dv),
            "joint_range": constraints.joint_limits_tangent(robot, dq),
            "support": constraints.support_force_tangent(robot, dforce),
            "heel_above_ground": -path_tangents[0][:, 0],
            "path_inertia": -along.d_inertia / momentum_scale,
            "path_momentum": -d_momentum_squared / momentum_scale**2,
        }, times, along.d_points)
    return phase, duration


class ToeFrames(NamedTuple):
    """The stance toe (its contact and where it is held, (x, z) m) and the swing toe and heel frames."""

    contact: contact.Contact
    point: np.ndarray
    swing: tuple[int, int]


class ToePath(NamedTuple):
    """The path pass at N samples.

    The motion per unit path rate (``v1 = dq/ds``, ``a1`` at ``s̈ = 0``), the swing points (N, 2, 2), the centroidal
    momentum and its rate (N, 6) and the levers com − toe (N, 2), the toe's rows of the held system (N, 2, 9); with
    tangents, theirs (trailing n), those of ``I``, ``I′`` and ``G`` (N, n) and the toe's world rows (N, 2, 9) and
    joint chain (N, J + 1, 2) for the dynamics pass.
    """

    v1: np.ndarray
    a1: np.ndarray
    points: np.ndarray
    momentum: np.ndarray
    momentum_rate: np.ndarray
    lever: np.ndarray
    held_jacobian: np.ndarray
    dq: Any = None
    dv1: Any = None
    da1: Any = None
    d_points: Any = None
    d_inertia: Any = None
    d_inertia_rate: Any = None
    d_gravity: Any = None
    toe_jacobian: Any = None
    toe_chain: Any = None


class ToeDynamics(NamedTuple):
    """The dynamics pass at N samples: the torques (N, 6) and the toe force (N, 2), with tangents theirs."""

    tau: np.ndarray
    force: np.ndarray
    dtau: Any = None
    dforce: Any = None


def _path(robot: Biped, frames: ToeFrames, selectors: np.ndarray, q: np.ndarray, slope: np.ndarray,
          curvature: np.ndarray, path_tangents: tuple[np.ndarray, ...] | None) -> ToePath:
    """The path pass: the reference of the core."""
    held = [frames.contact]
    held_states = charts.held_motion(robot, held, selectors, q, slope, curvature, frames.swing,
                                     point_jacobians=path_tangents is not None)
    v1, a1, points = held_states.v, held_states.a, held_states.points
    if path_tangents is None:
        model, data = robot.model, robot.data
        momentum, rate, lever = np.empty((len(q), 6)), np.empty((len(q), 6)), np.empty((len(q), 2))
        for k in range(len(q)):
            pin.computeCentroidalMomentumTimeVariation(model, data, q[k], v1[k], a1[k])
            momentum[k], rate[k], lever[k] = data.hg.vector, data.dhg.vector, data.com[0][::2] - frames.point
        return ToePath(v1, a1, points, momentum, rate, lever, held_states.jacobian)
    path_records = derivatives.record_motion(robot, q, v1, a1, [frames.contact.frame], momentum_point=frames.point)
    (toe_record,), momentum_record = path_records.frames, path_records.momentum
    toe_contact = derivatives.HeldContacts.of([toe_record], held)
    dq, dv1, da1 = derivatives.constrained_tangents(toe_contact, selectors, *path_tangents)
    d_points = np.einsum("kpcj,kjn->kpcn", held_states.point_jacobians, dq)
    d_inertia, d_inertia_rate, d_gravity = derivatives.momentum_tangents(robot, momentum_record, dq, dv1, da1)
    return ToePath(v1, a1, points, momentum_record.momentum, momentum_record.rate, momentum_record.lever,
                   held_states.jacobian, dq, dv1, da1, d_points, d_inertia, d_inertia_rate, d_gravity,
                   toe_contact.jacobian, toe_record.chain)


def _dynamics(robot: Biped, frames: ToeFrames, q: np.ndarray, v: np.ndarray, a: np.ndarray, along: ToePath,
              state_tangents: tuple[np.ndarray, ...] | None) -> ToeDynamics:
    """The dynamics pass, eqs. (5) and (28): the reference of the core."""
    if state_tangents is None:
        result = dynamics.toe_reactions(along.held_jacobian, dynamics.inverse_dynamics_at(robot, q, v, a))
        return ToeDynamics(result.tau, result.force)
    dynamics_record = derivatives.record_motion(robot, q, v, a, dynamics=True).dynamics
    result = dynamics.toe_reactions(along.held_jacobian, dynamics_record.rhs)
    columns = np.concatenate([np.broadcast_to(np.eye(9)[:, 3:], (len(q), 9, 6)),
                              np.swapaxes(along.toe_jacobian, -1, -2)], axis=-1)
    bending = derivatives.force_hessian(robot, frames.contact.frame, along.toe_chain, result.force)
    unknowns = derivatives.unknowns_tangent(dynamics_record, state_tangents, columns, bending, rows=ACTUATED_ROWS)
    return ToeDynamics(result.tau, result.force, unknowns[:, :6], unknowns[:, 6:])


def _compiled_phase(core: Any, robot: Biped, stance: str, start: tuple[np.ndarray, np.ndarray],
                    end: tuple[np.ndarray, np.ndarray], initial_rate: float, grid: PhaseGrid, t0: float,
                    options: GaitOptions, tangents: dict[str, np.ndarray] | None) -> tuple[PhaseMotion, float] | None:
    """``toe_rotation`` by the compiled core (``core/src/toe_rotation.cpp``); ``None`` where a system is singular."""
    leg, swing = robot.legs[stance], robot.legs[charts.other(stance)]
    held = contact.point_contact(robot, stance, "toe")
    toe = np.array([leg.toe_length, 0.0])
    basis = cubic(grid.points)
    momentum_scale = robot.mass * robot.leg_length**2
    seeds = None if tangents is None else tuple(tangents[name] for name in (
        "start_q", "start_v", "end_path", "end_slope", "initial_rate", "t0"))
    out = core.toe_rotation_phase(
        robot.model, robot.data, compiled.leg_geometry(leg),
        (held.frame, robot.revolute_chain(held.frame)[1].tolist(), toe, [swing.toe_frame, swing.heel_frame],
         robot.mass * robot.gravity),
        charts.joint_selectors(robot, stance), compiled.limits(robot),
        (options.min_normal_force, momentum_scale, MIN_RATE_SQUARED), (basis.values, basis.first, basis.second),
        (grid.points, grid.weights, grid.law, grid.nodes.tolist()),
        (start[0], start[1], end[0], end[1], float(initial_rate), float(t0)), seeds)
    if out is None:
        return None
    n, duration = len(grid.points), float(out["duration"])
    names = ("actuators", "joint_range", "support", "heel_above_ground", "path_inertia", "path_momentum")
    vectors = ("heel_above_ground", "path_inertia", "path_momentum")
    phase = PhaseMotion(
        kind="toe_rotation", stance=stance, t=out["t"].reshape(n), q=out["q"].reshape(n, 9), v=out["v"].reshape(n, 9),
        a=out["a"].reshape(n, 9), tau=out["tau"].reshape(n, 6),
        contacts=[ContactForce(held.body, np.tile(toe, (n, 1)), out["force"].reshape(n, 2))],
        duration=duration, weights=out["weights"].reshape(n),
        constraints={name: out[name].reshape(n) if name in vectors else out[name].reshape(n, -1) for name in names},
        swing_points=out["points"].reshape(n, 2, 2))
    if tangents is not None:
        width = len(tangents["t0"])
        phase.jacobians = PhaseJacobians(
            {name: out[f"d_{name}"].reshape(n, width) if name in vectors else out[f"d_{name}"].reshape(n, -1, width)
             for name in names},
            out["effort"].reshape(width), out["d_duration"].reshape(width), out["final_dq"], out["final_dv"],
            out["dtau"].reshape(n, 6, width), out["d_weights"].reshape(n, width), out["times"].reshape(n, width),
            out["d_points"].reshape(n, 2, 2, width))
    return phase, duration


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
