"""The six gaits (Table 1) as compositions of phases, with the parameters of Table 2.

A gait maps its parameter vector to a half step: the sequence of sampled phases, the transitions between
them, and the boundary constraints. The state at the start of each phase is the end state of the previous
one; the start of the half step is the end of the last phase with the legs exchanged and the impact applied
(the periodicity relation (18)), so every half step the parameters describe is periodic by construction.

Single support is a flat-foot phase, followed in gaits 4-6 by a toe rotation; it ends at touchdown, with the
front foot flat (gaits 1, 2, 4, 5) or on its heel (gaits 3, 6, then a double support until it is flat).
Configurations with both feet on the ground use the double-contact chart of ``charts`` (step length, foot
pitches, knees, torso); the touchdown velocity of an impactless gait is given by the rates of the chart
coordinates that are free.

Parameters (SI units, rad, s, N), by block:

==================  ==========================================================  ===========================
block               meaning                                                     size per gait 1 2 3 4 5 6
==================  ==========================================================  ===========================
``step``            step length d (ankle to ankle), m                           1 1 1 1 1 1
``touchdown``       free chart coordinates at touchdown: back foot pitch (4-6),  3 3 4 4 4 5
                    front foot pitch (3, 6), the two knees, the torso
``touchdown_rates`` gait 1: joint rates; gait 4: path slopes dq_r/ds (7);        6 3 4 7 4 5
                    else the rates (per unit ṡ in 5, 6) of the free coordinates
``heel_off``        joint angles at the end of the flat foot (4-6)              . . . 6 6 6
``heel_off_rates``  joint rates there (4-6)                                     . . . 6 6 6
``duration``        flat-foot duration, s                                       1 1 1 1 1 1
``middle``          joint angles at half the flat-foot phase                    6 6 6 6 6 6
``initial_rate``    ṡ(0) of the toe rotation, 1/s (4-6)                         . . . 1 1 1
``ds_final``        back foot pitch, knees, torso at the end of double support  . . 4 . . 4
``ds_final_rates``  their rates                                                 . . 4 . . 4
``ds_duration``     double-support duration, s                                  . . 1 . . 1
``front_force``     front heel horizontal force at τ = 0, 1/2, 1, N             . . 3 . . 3
==================  ==========================================================  ===========================

Totals 17, 14, 28, 32, 29 and 43, as in Table 2 (the paper's "final configuration" of a flat-foot phase
followed by a toe rotation is ``heel_off``; its "final configuration" of the toe rotation is ``step`` and
``touchdown``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import charts, contact, derivatives, dynamics
from .biped import Biped
from .errors import GaitError, UnknownGait
from .options import GaitOptions
from .phases import PhaseMotion, double_support, flat_foot, toe_rotation
from .quadrature import simpson_weights

IMPULSE_SPEED_SCALE = 1.0
"""Impulses are scaled by the robot's momentum at this speed, m/s."""
STANCE = "left"
"""The stance leg at the start of every half step."""
PATH_SLOPE_BOUND = 3.0
"""Bound on the toe rotation's path slopes dq_r/ds, rad."""
FOOT_RATE_BOUND = 10.0
"""Bound on foot pitch rates, rad/s."""
TORSO_RATE_BOUND = 5.0
"""Bound on torso pitch rates, rad/s."""
TORSO_BOUND = 0.6
"""Bound on the torso pitch at touchdown when it is not the start of the half step, rad."""


@dataclass(frozen=True)
class GaitSpec:
    """A row of Table 1."""

    toe_rotation: bool
    double_support: bool
    impact: bool


GAITS = {
    1: GaitSpec(toe_rotation=False, double_support=False, impact=True),
    2: GaitSpec(toe_rotation=False, double_support=False, impact=False),
    3: GaitSpec(toe_rotation=False, double_support=True, impact=False),
    4: GaitSpec(toe_rotation=True, double_support=False, impact=True),
    5: GaitSpec(toe_rotation=True, double_support=False, impact=False),
    6: GaitSpec(toe_rotation=True, double_support=True, impact=False),
}


@dataclass(frozen=True)
class Block:
    """A named slice of the parameter vector with its bounds."""

    name: str
    lower: np.ndarray
    upper: np.ndarray

    @property
    def size(self) -> int:
        """Number of parameters in the block."""
        return len(self.lower)


@dataclass
class Layout:
    """The parameter vector of a gait: its blocks in order."""

    blocks: list[Block]

    @property
    def size(self) -> int:
        """Length of the parameter vector."""
        return sum(b.size for b in self.blocks)

    @property
    def lower(self) -> np.ndarray:
        """Lower bounds (n,)."""
        return np.concatenate([b.lower for b in self.blocks])

    @property
    def upper(self) -> np.ndarray:
        """Upper bounds (n,)."""
        return np.concatenate([b.upper for b in self.blocks])

    def unpack(self, x: np.ndarray) -> dict[str, np.ndarray]:
        """Split a parameter vector into its named blocks (views)."""
        out, start = {}, 0
        for block in self.blocks:
            out[block.name] = x[start : start + block.size]
            start += block.size
        return out

    def pack(self, values: dict[str, np.ndarray]) -> np.ndarray:
        """Join named blocks into a parameter vector."""
        return np.concatenate([np.asarray(values[b.name], dtype=float).reshape(b.size) for b in self.blocks])

    def names(self) -> list[str]:
        """One label per parameter, e.g. ``middle[3]``."""
        return [f"{b.name}[{i}]" for b in self.blocks for i in range(b.size)]


@dataclass
class Transition:
    """The end of a phase: impact or impactless, velocities before and after, impulses (body, point, value)."""

    after_phase: int
    kind: str
    v_minus: np.ndarray
    v_plus: np.ndarray
    impulses: list[tuple[str, np.ndarray, np.ndarray]] = field(default_factory=list)


@dataclass
class HalfStep:
    """A gait's half step: phases, transitions, boundary constraints, and the criterion."""

    gait: int
    step: float
    phases: list[PhaseMotion]
    transitions: list[Transition]
    boundary: dict[str, np.ndarray]
    step_tangent: np.ndarray | None = None
    boundary_jacobians: dict[str, np.ndarray] | None = None

    @property
    def duration(self) -> float:
        """T, s."""
        return float(sum(p.duration for p in self.phases))

    @property
    def cost(self) -> float:
        """The criterion (32): ``(1/d) ∫₀ᵀ τᵀτ dt``, N² m s."""
        return sum(p.effort for p in self.phases) / self.step

    def inequalities(self) -> np.ndarray:
        """Every inequality value, phases then boundary, feasible where ``<= 0``."""
        parts = [np.ravel(c) for p in self.phases for c in p.constraints.values()]
        parts += [np.ravel(c) for c in self.boundary.values()]
        return np.concatenate(parts)

    def cost_gradient(self) -> np.ndarray:
        """Gradient (n,) of ``cost`` (needs a half step built with ``tangents``)."""
        efforts = [p.jacobians.effort for p in self.phases if p.jacobians is not None]
        assert self.step_tangent is not None and len(efforts) == len(self.phases), "built without tangents"
        return np.sum(efforts, axis=0) / self.step - self.cost * self.step_tangent / self.step

    def duration_gradient(self) -> np.ndarray:
        """Gradient (n,) of ``duration``."""
        return np.sum([p.jacobians.duration for p in self.phases if p.jacobians is not None], axis=0)

    def inequality_jacobian(self) -> np.ndarray:
        """Jacobian (m, n) of ``inequalities``."""
        assert self.step_tangent is not None and self.boundary_jacobians is not None, "built without tangents"
        width = len(self.step_tangent)
        parts = [c.reshape(-1, width) for p in self.phases if p.jacobians for c in p.jacobians.constraints.values()]
        parts += [c.reshape(-1, width) for c in self.boundary_jacobians.values()]
        return np.vstack(parts)

    def inequality_names(self) -> list[str]:
        """One label per inequality, in the order of ``inequalities``."""
        names = []
        for i, p in enumerate(self.phases):
            for key, value in p.constraints.items():
                names += [f"phase{i}.{p.kind}.{key}"] * np.size(value)
        for key, value in self.boundary.items():
            names += [f"boundary.{key}"] * np.size(value)
        return names


def check_gait(gait: object) -> int:
    """Return ``gait`` as a gait number of Table 1, or raise ``UnknownGait``."""
    if isinstance(gait, bool) or not isinstance(gait, int | np.integer) or int(gait) not in GAITS:
        raise UnknownGait(gait)
    return int(gait)


def _block(name: str, pairs: list[tuple[float, float]]) -> Block:
    return Block(name, np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs]))


def _free_coordinates(spec: GaitSpec) -> list[bool]:
    """Which chart coordinates (``charts.COORDINATES``) are free at touchdown."""
    return [spec.toe_rotation, spec.double_support, True, True, True]


def layout(robot: Biped, gait: int, options: GaitOptions) -> Layout:
    """The parameter blocks of a gait with their bounds (see the module's table)."""
    spec = GAITS[check_gait(gait)]
    knee = robot.legs[STANCE].knee - 3
    knee_range = (float(robot.lower[knee]), float(robot.upper[knee]))
    knee_rate = (-float(robot.velocity_limit[knee]), float(robot.velocity_limit[knee]))
    closing_torso = options.torso_pitch_range
    joint_rates = list(zip(-robot.velocity_limit, robot.velocity_limit, strict=True))
    joint_range = list(zip(robot.lower, robot.upper, strict=True))
    # Chart coordinates: back foot pitch (heel up), front foot pitch (toe up), knees, torso.
    touchdown_torso = (-TORSO_BOUND, TORSO_BOUND) if spec.double_support else closing_torso
    coordinate_bounds = [(0.0, 0.8), (-0.8, 0.0), knee_range, knee_range, touchdown_torso]
    rate_bounds = [(-FOOT_RATE_BOUND, FOOT_RATE_BOUND)] * 2 + [knee_rate, knee_rate,
                                                              (-TORSO_RATE_BOUND, TORSO_RATE_BOUND)]
    free = _free_coordinates(spec)
    blocks = [_block("step", [(0.05, 1.5 * robot.leg_length)]),
              _block("touchdown", [b for b, f in zip(coordinate_bounds, free, strict=True) if f])]
    if spec.impact and not spec.toe_rotation:
        blocks.append(_block("touchdown_rates", joint_rates))
    elif spec.impact:
        blocks.append(_block("touchdown_rates", [(-PATH_SLOPE_BOUND, PATH_SLOPE_BOUND)] * 7))
    elif spec.toe_rotation:
        blocks.append(_block("touchdown_rates", [(-PATH_SLOPE_BOUND, PATH_SLOPE_BOUND)] * sum(free)))
    else:
        blocks.append(_block("touchdown_rates", [b for b, f in zip(rate_bounds, free, strict=True) if f]))
    if spec.toe_rotation:
        blocks += [_block("heel_off", joint_range), _block("heel_off_rates", joint_rates)]
    blocks += [_block("duration", [(0.05, options.max_phase_duration)]), _block("middle", joint_range)]
    if spec.toe_rotation:
        blocks.append(_block("initial_rate", [(0.5, 40.0)]))
    if spec.double_support:
        force = robot.friction * robot.mass * robot.gravity
        blocks += [_block("ds_final", [coordinate_bounds[0], knee_range, knee_range, closing_torso]),
                   _block("ds_final_rates", [rate_bounds[0], knee_rate, knee_rate, rate_bounds[4]]),
                   _block("ds_duration", [(options.min_double_support, options.max_phase_duration / 2)]),
                   _block("front_force", [(-force, force)] * 3)]
    return Layout(blocks)


def _double_contact_velocity(robot: Biped, q: np.ndarray, back_on_toe: bool, front_on_heel: bool,
                             free: list[bool], rates: np.ndarray) -> np.ndarray:
    """Velocity with both feet held (flat, or the back toe / front heel) and the free chart rates given."""
    back = contact.point_contact(robot, STANCE, "toe") if back_on_toe else contact.flat_contact(robot, STANCE)
    front_side = charts.other(STANCE)
    front = (contact.point_contact(robot, front_side, "heel") if front_on_heel
             else contact.flat_contact(robot, front_side))
    contact.update_kinematics(robot, q)
    selectors = charts.coordinate_selectors(robot, STANCE)[np.array(free)]
    return charts.constrained_velocity(robot, [back, front], selectors, rates)


def _flat_stance_velocity(robot: Biped, q: np.ndarray, joint_rates: np.ndarray) -> np.ndarray:
    """Velocity with the stance foot flat and still and the joint rates (6,) given."""
    contact.update_kinematics(robot, q)
    return charts.constrained_velocity(robot, [contact.flat_contact(robot, STANCE)], np.eye(9)[3:], joint_rates)


def _expand(free: list[bool], values: np.ndarray) -> np.ndarray:
    """Chart coordinates (5,) from the free ones, the others 0."""
    out = np.zeros(len(free))
    out[np.array(free)] = values
    return out


def _flat_impact(robot: Biped, q: np.ndarray, v_minus: np.ndarray, after_phase: int, back_on_toe: bool):
    """Flat-foot landing with take-off of the stance foot (section 2.3.8): v⁺, the record, its constraints.

    Constraints: the impulse upward and in the friction cone, its centre of pressure in the landing sole, the
    old stance foot's points in contact (toe, and heel when flat) leaving upward, the landing sole's points
    coming down.
    """
    swing, stance = robot.legs[charts.other(STANCE)], robot.legs[STANCE]
    landing = contact.flat_contact(robot, charts.other(STANCE))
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


def _flat_impact_tangent(robot: Biped, q: np.ndarray, v_minus: np.ndarray, record: Transition, dq: np.ndarray,
                         dv_minus: np.ndarray, back_on_toe: bool) -> tuple[np.ndarray, np.ndarray]:
    """Tangents of ``_flat_impact``'s ``v⁺`` (9, n) and constraint values (k, n).

    By differentiating ``M (v⁺ − v⁻) = Jᵀ Λ``, ``J v⁺ = 0``.
    """
    swing, stance = robot.legs[charts.other(STANCE)], robot.legs[STANCE]
    landing = contact.flat_contact(robot, charts.other(STANCE))
    v_plus = record.v_plus
    derivatives.kinematics_derivatives(robot, q, v_minus)
    approach = [derivatives.point_motion(robot, f) for f in (swing.toe_frame, swing.heel_frame)]
    derivatives.kinematics_derivatives(robot, q, v_plus)
    leaving = [derivatives.point_motion(robot, f) for f in
               ([stance.toe_frame] if back_on_toe else [stance.toe_frame, stance.heel_frame])]
    held = derivatives.HeldContacts.of(robot, [landing])
    impulse = record.impulses[0][2]
    mass = dynamics.mass_matrix(robot, q)
    bending = (derivatives.mass_product_q(robot, q, v_plus - v_minus)
               - derivatives.force_hessian(robot, landing.frame, impulse))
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


def _double_contact_tangent(robot: Biped, q: np.ndarray, step_tangent: np.ndarray,
                            chart_tangent: np.ndarray) -> np.ndarray:
    """Tangent (9, n) of ``charts.double_contact_configuration``.

    The chart coordinates are given, the back toe fixed and the front heel at ``x = step + const``.
    """
    derivatives.kinematics_derivatives(robot, q, np.zeros(9))
    held = derivatives.HeldContacts.of(robot, [contact.point_contact(robot, STANCE, "toe"),
                                               contact.point_contact(robot, charts.other(STANCE), "heel")])
    position = np.zeros((4, len(step_tangent)))
    position[2] = step_tangent
    return derivatives.constrained_tangents(held, charts.coordinate_selectors(robot, STANCE), chart_tangent,
                                            np.zeros_like(chart_tangent), held_position=position)[0]


def _velocity_tangent(robot: Biped, q: np.ndarray, v: np.ndarray, contacts: list[contact.Contact],
                      selectors: np.ndarray, dq: np.ndarray, rates: np.ndarray) -> np.ndarray:
    """Tangent (9, n) of a velocity with ``contacts`` held and ``selectors @ v`` of tangent ``rates``."""
    derivatives.kinematics_derivatives(robot, q, v)
    held = derivatives.HeldContacts.of(robot, contacts)
    return derivatives.constrained_tangents(held, selectors, None, rates, configuration=dq)[1]


EXACT_GRADIENT_GAITS = frozenset({1, 2})
"""Gaits whose half step can be built with tangents (``half_step(..., tangents=...)``)."""


def half_step(robot: Biped, gait: int, x: np.ndarray, options: GaitOptions, samples: int | None = None,
              tangents: np.ndarray | None = None) -> HalfStep:
    """Build the half step of ``gait`` from its parameter vector ``x``.

    Args:
        robot: the biped.
        gait: 1..6.
        x: parameters (see the module's table).
        options: constraint settings.
        samples: grid points per phase (default ``options.samples``); the output of a result uses more.
        tangents: to differentiate, the tangent of ``x`` (len(x), n), e.g. the identity; the half step then
            carries the Jacobians of its criterion, duration and inequalities (gaits ``EXACT_GRADIENT_GAITS``).
    """
    spec = GAITS[check_gait(gait)]
    p = layout(robot, gait, options).unpack(np.asarray(x, dtype=float))
    n = samples or options.samples
    grid, weights = np.linspace(0.0, 1.0, n), simpson_weights(n)
    step, flat_duration = float(p["step"][0]), float(p["duration"][0])
    free = _free_coordinates(spec)
    boundary: dict[str, np.ndarray] = {}
    reach = []
    if tangents is not None and gait not in EXACT_GRADIENT_GAITS:
        raise GaitError(f"exact derivatives are available for gaits {sorted(EXACT_GRADIENT_GAITS)}, not gait {gait}: "
                        "use finite differences")
    seed = layout(robot, gait, options).unpack(tangents) if tangents is not None else {}

    # Touchdown: the configuration, and the velocity just before (per unit ṡ after a toe rotation).
    touchdown = _expand(free, p["touchdown"])
    q_touch, margin = charts.double_contact_configuration(robot, STANCE, step, touchdown)
    reach.append(margin)
    if seed:
        step_tangent = seed["step"][0]
        chart_tangent = np.zeros((5, len(step_tangent)))
        chart_tangent[np.array(free)] = seed["touchdown"]
        dq_touch = _double_contact_tangent(robot, q_touch, step_tangent, chart_tangent)
        reach_tangents = [charts.reach_margin_gradient(robot, STANCE, step, touchdown)
                          @ np.vstack([step_tangent, chart_tangent])]
    if spec.impact and not spec.toe_rotation:
        v_touch = _flat_stance_velocity(robot, q_touch, p["touchdown_rates"])
        if seed:
            dv_touch = _velocity_tangent(robot, q_touch, v_touch, [contact.flat_contact(robot, STANCE)],
                                         np.eye(9)[3:], dq_touch, seed["touchdown_rates"])
    elif spec.impact:
        contact.update_kinematics(robot, q_touch)
        v_touch = charts.constrained_velocity(robot, [contact.point_contact(robot, STANCE, "toe")],
                                              charts.joint_selectors(robot, STANCE), p["touchdown_rates"])
    else:
        v_touch = _double_contact_velocity(robot, q_touch, spec.toe_rotation, spec.double_support, free,
                                           p["touchdown_rates"])
        if seed:
            feet = [contact.flat_contact(robot, STANCE), contact.flat_contact(robot, charts.other(STANCE))]
            dv_touch = _velocity_tangent(robot, q_touch, v_touch, feet,
                                         charts.coordinate_selectors(robot, STANCE)[np.array(free)], dq_touch,
                                         seed["touchdown_rates"])

    phases: list[PhaseMotion] = []
    transitions: list[Transition] = []
    if spec.toe_rotation:
        heel_off_q = charts.stance_configuration(robot, STANCE, 0.0, p["heel_off"], robot.legs[STANCE].toe_length)
        heel_off_v = _flat_stance_velocity(robot, heel_off_q, p["heel_off_rates"])
        selectors = charts.joint_selectors(robot, STANCE)
        toe, toe_duration = toe_rotation(
            robot, STANCE, (heel_off_q, heel_off_v), (selectors @ q_touch, selectors @ v_touch),
            float(p["initial_rate"][0]), grid, weights, flat_duration, 0.0, options)
        single_end = flat_duration + toe_duration
        flat_end = (p["heel_off"], p["heel_off_rates"])
        v_touch = toe.v[-1]  # the path slope times ṡ(1)
    else:
        single_end = flat_duration
        flat_end = (q_touch[3:], v_touch[3:])

    # The end of the half step, and from it (exchanged) its start.
    if spec.double_support:
        ds_chart = np.concatenate([p["ds_final"][:1], [0.0], p["ds_final"][1:]])
        ds_rates = np.concatenate([p["ds_final_rates"][:1], [0.0], p["ds_final_rates"][1:]])
        q_end, margin = charts.double_contact_configuration(robot, STANCE, step, ds_chart)
        reach.append(margin)
        v_end = _double_contact_velocity(robot, q_end, True, True, [True] * 5, ds_rates)
        v_closing = v_end
    elif spec.impact:
        q_end, v_end = q_touch, v_touch
        v_closing, record, boundary["impact"] = _flat_impact(robot, q_touch, v_touch, int(spec.toe_rotation),
                                                             spec.toe_rotation)
        if seed:
            dq_end = dq_touch
            dv_closing, impact_tangent = _flat_impact_tangent(robot, q_touch, v_touch, record, dq_touch, dv_touch,
                                                              spec.toe_rotation)
    else:
        q_end, v_end = q_touch, v_touch
        v_closing = v_touch
        if seed:
            dq_end, dv_closing = dq_touch, dv_touch
    start = robot.exchange(q_end, shift=step), robot.exchange(v_closing)
    flat_tangents = None
    if seed:
        start_q = dq_end[robot.exchange_index]
        start_q[0] -= step_tangent
        zero = np.zeros_like(step_tangent)
        flat_tangents = {"start_q": start_q, "start_v": dv_closing[robot.exchange_index], "middle": seed["middle"],
                         "end_q": dq_touch[3:], "end_v": dv_touch[3:], "duration": seed["duration"][0], "t0": zero,
                         "window": np.vstack([zero, seed["duration"][0]])}

    phases.append(flat_foot(robot, STANCE, start, p["middle"], flat_end, flat_duration, grid, weights, 0.0,
                            (0.0, single_end), options, flat_tangents))
    if spec.toe_rotation:
        transitions.append(Transition(0, "impactless", heel_off_v, heel_off_v))
        phases.append(toe)
    if spec.impact:
        transitions.append(record)
    else:
        transitions.append(Transition(len(phases) - 1, "impactless", v_touch, v_touch))
    if spec.double_support:
        ds_duration = float(p["ds_duration"][0])
        # The front heel's force is the quadratic through its values at τ = 0, 1/2, 1 (eq. (30)).
        f0, fm, f1 = p["front_force"]
        coefficients = np.array([f0, (-3 * f0 + 4 * fm - f1) / ds_duration,
                                 (2 * f0 - 4 * fm + 2 * f1) / ds_duration**2])
        phases.append(double_support(robot, STANCE, step, (q_touch, v_touch), (ds_chart, ds_rates), ds_duration,
                                     coefficients, grid, weights, single_end, options))
        transitions.append(Transition(len(phases) - 1, "impactless", v_end, v_end))
    boundary["reach"] = -np.array(reach) / robot.leg_length**2
    if not seed:
        return HalfStep(int(gait), step, phases, transitions, boundary)
    boundary_jacobians = {"impact": impact_tangent} if spec.impact else {}
    boundary_jacobians["reach"] = -np.array(reach_tangents) / robot.leg_length**2
    return HalfStep(int(gait), step, phases, transitions, boundary, step_tangent, boundary_jacobians)
