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
``log_initial_rate`` ln ṡ(0) of the toe rotation, ṡ(0) in 1/s (4-6)              . . . 1 1 1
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

import math
import weakref
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import UnknownGait
from ..options import GaitOptions
from ..robot.biped import Biped
from . import charts, compiled, constraints, contact, derivatives, transitions
from .phases import PhaseMotion, double_support, flat_foot, toe_rotation
from .phases.toe_rotation import MIN_RATE_SQUARED
from .polynomials import Basis, cubic, quartic
from .quadrature import PhaseGrid
from .transitions import Transition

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
INITIAL_RATE_BOUNDS = (0.5, 400.0)
"""Bounds on ``ṡ(0)``, the toe rotation's initial path rate, 1/s. At the upper one the toe rotation lasts about
2 ms: where the rotation does not pay (table3's gait 4 below 0.7 m/s) the optimum shrinks it onto this bound,
the flat-foot gait with a vanishing toe rotation. (With 40 1/s, 15 ms, that bound held gait 4 at 0.3 m/s at
304 N² m s, twice gait 1's 162: an artefact; with 400 it is 155.) The parameter is ``ln ṡ(0)``: scaled linearly
onto [−1, 1] over three decades, ``ṡ(0)`` itself had made a rotation of 20 1/s a hundredth of the range (rabbit's
gait 4 then stopped at 0.775 m/s where it had reached 2.5 with the bound at 40)."""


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

    def cost_gauss_newton(self) -> np.ndarray:
        """Gauss–Newton matrix (n, n) of ``cost`` (needs a half step built with ``tangents``).

        The criterion (32) on the grid is a sum of squares ``Σ_i |r_i|²`` with ``r_i = sqrt(w_i / d) τ_i`` (the
        quadrature weights ``w_i`` of the phases, s); with ``R`` the Jacobian of the stacked residuals,
        ``2 RᵀR`` is the positive semidefinite part of the criterion's Hessian (``2 Rᵀr`` is
        ``cost_gradient``). N² m s per unit parameter squared.
        """
        assert self.step_tangent is not None, "built without tangents"
        n = len(self.step_tangent)
        out = np.zeros((n, n))
        for phase in self.phases:
            jacobians = phase.jacobians
            assert jacobians is not None
            scale = np.sqrt(np.maximum(phase.weights, 0.0) / self.step)
            # d sqrt(w/d) = (dw / d - w dd / d²) / (2 sqrt(w/d)), zero where a weight vanishes
            d_ratio = jacobians.weights / self.step - np.outer(phase.weights, self.step_tangent) / self.step ** 2
            d_scale = d_ratio / (2.0 * np.where(scale > 0.0, scale, np.inf))[:, None]
            residuals = scale[:, None, None] * jacobians.torque + phase.tau[:, :, None] * d_scale[:, None, :]
            flat = residuals.reshape(-1, n)
            out += 2.0 * flat.T @ flat
        return out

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

    @property
    def regular(self) -> bool:
        """Whether every toe rotation's time law exists (eq. (24)).

        Where it does not, ``ṡ`` is held at a floor, the values that depend on it are flat in the parameters,
        and a stationary point of the violation there is no evidence of infeasibility.
        """
        return all(float(np.max(p.constraints[name])) <= 0.0 for p in self.phases if p.kind == "toe_rotation"
                   for name in ("path_inertia", "path_momentum"))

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


def phase_kinds(gait: int) -> tuple[str, ...]:
    """The kinds of the phases of ``gait``'s half step, in time order."""
    spec = GAITS[check_gait(gait)]
    return ("flat_foot", *(("toe_rotation",) if spec.toe_rotation else ()),
            *(("double_support",) if spec.double_support else ()))


def _block(name: str, pairs: list[tuple[float, float]]) -> Block:
    return Block(name, np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs]))


def _free_coordinates(spec: GaitSpec) -> list[bool]:
    """Which chart coordinates (``charts.COORDINATES``) are free at touchdown."""
    return [spec.toe_rotation, spec.double_support, True, True, True]


def layout(robot: Biped, gait: int, options: GaitOptions) -> Layout:
    """The parameter blocks of a gait with their bounds (see the module's table)."""
    spec = GAITS[check_gait(gait)]
    robot = robot.with_joint_ranges(options.joint_ranges)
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
        lowest, highest = INITIAL_RATE_BOUNDS
        blocks.append(_block("log_initial_rate", [(math.log(lowest), math.log(highest))]))
    if spec.double_support:
        force = robot.friction * robot.mass * robot.gravity
        blocks += [_block("ds_final", [coordinate_bounds[0], knee_range, knee_range, closing_torso]),
                   _block("ds_final_rates", [rate_bounds[0], knee_rate, knee_rate, rate_bounds[4]]),
                   _block("ds_duration", [(options.min_double_support, options.max_phase_duration / 2)]),
                   _block("front_force", [(-force, force)] * 3)]
    return Layout(blocks)


def _touchdown_contacts(robot: Biped, spec: GaitSpec) -> tuple[list[contact.Contact], np.ndarray]:
    """The contacts held at touchdown and the selectors whose rates ``touchdown_rates`` gives (module table).

    Gait 1: the stance foot flat, the joint rates; gait 4: the stance toe, the path slopes ``dq_r/ds``; the
    impactless gaits: both feet (the back one flat or on its toe, the front one flat or on its heel) and the
    rates of the free chart coordinates (per unit ``ṡ`` after a toe rotation).
    """
    if spec.impact and not spec.toe_rotation:
        return [contact.flat_contact(robot, STANCE)], np.eye(9)[3:]
    if spec.impact:
        return [contact.point_contact(robot, STANCE, "toe")], charts.joint_selectors(robot, STANCE)
    back = contact.point_contact(robot, STANCE, "toe") if spec.toe_rotation else contact.flat_contact(robot, STANCE)
    front_side = charts.other(STANCE)
    front = (contact.point_contact(robot, front_side, "heel") if spec.double_support
             else contact.flat_contact(robot, front_side))
    return [back, front], charts.coordinate_selectors(robot, STANCE)[np.array(_free_coordinates(spec))]


def _expand(free: list[bool], values: np.ndarray) -> np.ndarray:
    """Chart coordinates (5,) (or their tangents (5, n)) from the free ones, the others 0."""
    out = np.zeros((len(free), *values.shape[1:]))
    out[np.array(free)] = values
    return out


def _middle_zero(values: np.ndarray) -> np.ndarray:
    """Chart coordinates (5, ...) of the end of a double support from ``ds_final`` (4, ...): front pitch 0."""
    return np.concatenate([values[:1], np.zeros((1, *values.shape[1:])), values[1:]])


def _add_clearance(single_support: list[PhaseMotion], options: GaitOptions) -> None:
    """Add the swing foot's clearance rows to the single support's phases (flat foot, then toe rotation).

    The sinusoid's window is the single support: its start and end times (profile ``"time"``), or each swing
    point's x at lift-off (the first sample) and at touchdown (the last one; profile ``"position"``). The first
    and last samples of the single support are left out (``constraints.clearance``).
    """
    first, last = single_support[0], single_support[-1]
    if options.clearance_profile == "time":
        start, end = np.full(2, first.t[0]), np.full(2, last.t[-1])
    else:
        assert first.swing_points is not None and last.swing_points is not None
        start, end = first.swing_points[0, :, 0], last.swing_points[-1, :, 0]
    tangents: tuple[np.ndarray | None, np.ndarray | None] = (None, None)
    if first.jacobians is not None and last.jacobians is not None:
        if options.clearance_profile == "time":
            tangents = np.tile(first.jacobians.times[0], (2, 1)), np.tile(last.jacobians.times[-1], (2, 1))
        else:
            assert first.jacobians.swing_points is not None and last.jacobians.swing_points is not None
            tangents = first.jacobians.swing_points[0, :, 0], last.jacobians.swing_points[-1, :, 0]
    window = constraints.SwingWindow(options.clearance_profile, start, end, *tangents)
    core = compiled.core()
    for index, phase in enumerate(single_support):
        assert phase.swing_points is not None
        ends = (index == 0, index == len(single_support) - 1)
        phase.rows["clearance"] = constraints.clearance_samples(len(phase.t), ends)
        if core is not None:
            jacobians = phase.jacobians
            values, rows = core.clearance(
                window.profile == "time", start, end, *tangents, options.clearance, int(ends[0]), int(ends[1]),
                phase.t, phase.swing_points.reshape(-1, 2),
                None if jacobians is None or jacobians.swing_points is None
                else jacobians.swing_points.reshape(-1, jacobians.swing_points.shape[-1]),
                None if jacobians is None else jacobians.times)
            count = len(phase.rows["clearance"])
            phase.constraints["clearance"] = values.reshape(count, 2)
            if jacobians is not None:
                jacobians.constraints["clearance"] = rows.reshape(count, 2, -1)
            continue
        phase.constraints["clearance"] = constraints.clearance(phase.swing_points, phase.t, window,
                                                               options.clearance, ends)
        if phase.jacobians is not None:
            assert phase.jacobians.swing_points is not None
            phase.jacobians.constraints["clearance"] = constraints.clearance_tangent(
                phase.swing_points, phase.t, window, options.clearance, ends, phase.jacobians.swing_points,
                phase.jacobians.times)


@dataclass(frozen=True)
class HalfStepModel:
    """What every half step of one gait on one robot with one set of options is built from, whatever its parameters.

    Built once (``half_step_model``) and read by each evaluation: the parameter layout, the contacts and the rows of
    q whose rates the parameters give at each constrained state (touchdown, heel-off, the end of double support).
    Its arrays are read-only.
    """

    spec: GaitSpec
    plan: Layout
    kinds: tuple[str, ...]
    free: list[bool]
    touch_contacts: list[contact.Contact]
    touch_selectors: np.ndarray
    """Rows (k, 9) of ``touchdown_rates`` (``_touchdown_contacts``)."""
    flat_stance: list[contact.Contact]
    joint_rows: np.ndarray
    """The six joints' rows (6, 9) of q: ``heel_off_rates``."""
    path_selectors: np.ndarray
    """The toe rotation's path coordinates (7, 9): the stance foot's pitch, the joints (``charts.joint_selectors``)."""
    ds_contacts: list[contact.Contact]
    """The back toe and the front heel, held at the end of double support."""
    chart_selectors: np.ndarray
    """The chart coordinates' rows (5, 9) (``charts.coordinate_selectors``)."""


_models: dict[int, tuple[weakref.ref, dict[tuple[int, GaitOptions], HalfStepModel]]] = {}
"""The half-step models by robot: its id, with a weak reference that drops the entry when the robot goes."""


def half_step_model(robot: Biped, gait: int, options: GaitOptions) -> HalfStepModel:
    """The ``HalfStepModel`` of ``gait`` on ``robot`` (with ``options.joint_ranges`` applied), built once."""
    robot = robot.with_joint_ranges(options.joint_ranges)
    index = id(robot)
    held = _models.get(index)
    if held is None or held[0]() is not robot:
        held = _models[index] = (weakref.ref(robot, lambda _: _models.pop(index, None)), {})
    key = (check_gait(gait), options)
    if key not in held[1]:
        spec = GAITS[key[0]]
        touch_contacts, touch_selectors = _touchdown_contacts(robot, spec)
        model = HalfStepModel(
            spec, layout(robot, gait, options), phase_kinds(gait), _free_coordinates(spec), touch_contacts,
            touch_selectors, [contact.flat_contact(robot, STANCE)], np.eye(robot.model.nv)[3:],
            charts.joint_selectors(robot, STANCE),
            [contact.point_contact(robot, STANCE, "toe"), contact.point_contact(robot, charts.other(STANCE), "heel")],
            charts.coordinate_selectors(robot, STANCE))
        for array in (model.touch_selectors, model.joint_rows, model.path_selectors, model.chart_selectors):
            array.flags.writeable = False
        held[1][key] = model
    return held[1][key]


def half_step(robot: Biped, gait: int, x: np.ndarray, options: GaitOptions, samples: int | None = None,
              tangents: np.ndarray | None = None, grids: Sequence[PhaseGrid] | None = None) -> HalfStep:
    """Build the half step of ``gait`` from its parameter vector ``x``.

    Args:
        robot: the biped.
        gait: 1..6.
        x: parameters (see the module's table).
        options: constraint settings.
        samples: evenly spaced grid points per phase (default ``options.samples``), when ``grids`` is not given.
        tangents: to differentiate, the tangent of ``x`` (len(x), n), e.g. the identity; the half step then
            carries the Jacobians of its criterion, duration and inequalities (``derivatives``). Each
            quantity ``name`` below has its tangent ``d_name`` (9, n) or (n,).
        grids: one grid per phase in time order (``phase_kinds``): where the phases are evaluated, the nodes of
            the toe rotation's time law and the criterion's quadrature (``PhaseGrid``).
    """
    model = half_step_model(robot, gait, options)
    spec, plan, kinds, free = model.spec, model.plan, model.kinds, model.free
    robot = robot.with_joint_ranges(options.joint_ranges)
    p = plan.unpack(np.asarray(x, dtype=float))
    seed = plan.unpack(tangents) if tangents is not None else None
    grid = dict(zip(kinds, grids or [PhaseGrid.even(samples or options.samples)] * len(kinds), strict=True))
    step, flat_duration = float(p["step"][0]), float(p["duration"][0])
    boundary: dict[str, np.ndarray] = {}
    boundary_jacobians: dict[str, np.ndarray] = {}
    reach, d_reach = [], []
    if seed is not None:
        d_step, d_flat_duration = seed["step"][0], seed["duration"][0]
        zero = np.zeros_like(d_step)

    # Touchdown: the configuration, and the velocity just before (per unit ṡ after a toe rotation).
    touchdown = _expand(free, p["touchdown"])
    q_touch, margin = charts.double_contact_configuration(robot, STANCE, step, touchdown)
    reach.append(margin)
    touch_contacts, touch_selectors = model.touch_contacts, model.touch_selectors
    v_touch = transitions.held_velocity(robot, q_touch, touch_contacts, touch_selectors, p["touchdown_rates"])
    if seed is not None:
        d_touchdown = _expand(free, seed["touchdown"])
        dq_touch = transitions.double_contact_tangent(robot, STANCE, q_touch, d_step, d_touchdown)
        d_reach.append(charts.reach_margin_gradient(robot, STANCE, step, touchdown) @ np.vstack([d_step, d_touchdown]))
        dv_touch = transitions.velocity_tangent(robot, q_touch, v_touch, touch_contacts, touch_selectors, dq_touch,
                                     seed["touchdown_rates"])

    phases: list[PhaseMotion] = []
    records: list[Transition] = []
    flat_stance = model.flat_stance
    if spec.toe_rotation:
        initial_rate = math.exp(float(p["log_initial_rate"][0]))
        heel_off_q = charts.stance_configuration(robot, STANCE, 0.0, p["heel_off"], robot.legs[STANCE].toe_length)
        heel_off_v = transitions.held_velocity(robot, heel_off_q, flat_stance, model.joint_rows, p["heel_off_rates"])
        selectors = model.path_selectors
        toe_tangents = None
        if seed is not None:
            dq_heel_off, dv_heel_off = derivatives.held_state_tangents(
                robot, flat_stance, heel_off_q, heel_off_v, model.joint_rows, seed["heel_off"],
                seed["heel_off_rates"])
            toe_tangents = {"start_q": dq_heel_off, "start_v": dv_heel_off, "end_path": selectors @ dq_touch,
                            "end_slope": selectors @ dv_touch,
                            "initial_rate": initial_rate * seed["log_initial_rate"][0],
                            "t0": d_flat_duration}
        toe, toe_duration = toe_rotation(
            robot, STANCE, (heel_off_q, heel_off_v), (selectors @ q_touch, selectors @ v_touch),
            initial_rate, grid["toe_rotation"], flat_duration, options, toe_tangents)
        single_end = flat_duration + toe_duration
        flat_end = (p["heel_off"], p["heel_off_rates"])
        v_touch = toe.v[-1]  # the path slope times ṡ(1)
        floor = options.min_toe_rotation
        if floor > 0.0:
            boundary["toe_rotation"] = np.array([(floor - toe_duration) / floor])
        if seed is not None:
            assert toe.jacobians is not None
            d_flat_end = seed["heel_off"], seed["heel_off_rates"]
            dv_touch = toe.jacobians.final_v
            d_single_end = d_flat_duration + toe.jacobians.duration
            if floor > 0.0:
                boundary_jacobians["toe_rotation"] = -toe.jacobians.duration[None, :] / floor
    else:
        single_end = flat_duration
        flat_end = (q_touch[3:], v_touch[3:])
        if seed is not None:
            d_flat_end, d_single_end = (dq_touch[3:], dv_touch[3:]), d_flat_duration

    # The end of the half step, and from it (exchanged) its start.
    if spec.double_support:
        ds_chart, ds_rates = _middle_zero(p["ds_final"]), _middle_zero(p["ds_final_rates"])
        q_end, margin = charts.double_contact_configuration(robot, STANCE, step, ds_chart)
        reach.append(margin)
        ds_contacts, chart_selectors = model.ds_contacts, model.chart_selectors
        v_end = transitions.held_velocity(robot, q_end, ds_contacts, chart_selectors, ds_rates)
        v_closing = v_end
        if seed is not None:
            d_ds_chart, d_ds_rates = _middle_zero(seed["ds_final"]), _middle_zero(seed["ds_final_rates"])
            dq_end = transitions.double_contact_tangent(robot, STANCE, q_end, d_step, d_ds_chart)
            d_reach.append(charts.reach_margin_gradient(robot, STANCE, step, ds_chart)
                           @ np.vstack([d_step, d_ds_chart]))
            dv_closing = transitions.velocity_tangent(robot, q_end, v_end, ds_contacts, chart_selectors, dq_end,
                                                      d_ds_rates)
    elif spec.impact:
        q_end, v_end = q_touch, v_touch
        v_closing, record, boundary["impact"], impact_tangents = transitions.flat_impact(
            robot, STANCE, q_touch, v_touch, int(spec.toe_rotation), spec.toe_rotation,
            dq=None if seed is None else dq_touch, dv_minus=None if seed is None else dv_touch)
        if impact_tangents is not None:
            dq_end = dq_touch
            dv_closing, boundary_jacobians["impact"] = impact_tangents
    else:
        q_end, v_end = q_touch, v_touch
        v_closing = v_touch
        if seed is not None:
            dq_end, dv_closing = dq_touch, dv_touch
    start = robot.exchange(q_end, shift=step), robot.exchange(v_closing)
    flat_tangents = None
    if seed is not None:
        start_q = dq_end[robot.exchange_index]
        start_q[0] -= d_step
        flat_tangents = {"start_q": start_q, "start_v": dv_closing[robot.exchange_index], "middle": seed["middle"],
                         "end_q": d_flat_end[0], "end_v": d_flat_end[1], "duration": d_flat_duration, "t0": zero}

    flat_grid = grid["flat_foot"]
    phases.append(flat_foot(robot, STANCE, start, p["middle"], flat_end, flat_duration, flat_grid.points,
                            flat_grid.weights, 0.0, options, flat_tangents))
    if spec.toe_rotation:
        records.append(Transition(0, "impactless", heel_off_v, heel_off_v))
        phases.append(toe)
    if spec.impact:
        records.append(record)
    else:
        records.append(Transition(len(phases) - 1, "impactless", v_touch, v_touch))
    if spec.double_support:
        ds_duration = float(p["ds_duration"][0])
        # The front heel's force is the quadratic through its values at τ = 0, 1/2, 1 (eq. (30)).
        f0, fm, f1 = p["front_force"]
        coefficients = np.array([f0, (-3 * f0 + 4 * fm - f1) / ds_duration,
                                 (2 * f0 - 4 * fm + 2 * f1) / ds_duration**2])
        ds_tangents = None
        if seed is not None:
            ds_tangents = {"start_q": dq_touch, "start_v": dv_touch, "end_chart": d_ds_chart, "end_rates": d_ds_rates,
                           "duration": seed["ds_duration"][0], "front_force": seed["front_force"], "step": d_step,
                           "t0": d_single_end}
        phases.append(double_support(robot, STANCE, step, (q_touch, v_touch), (ds_chart, ds_rates), ds_duration,
                                     coefficients, grid["double_support"].points, grid["double_support"].weights,
                                     single_end, options, ds_tangents))
        records.append(Transition(len(phases) - 1, "impactless", v_end, v_end))
    _add_clearance(phases[: 1 + spec.toe_rotation], options)
    boundary["reach"] = -np.array(reach) / robot.leg_length**2
    if seed is None:
        return HalfStep(int(gait), step, phases, records, boundary)
    boundary_jacobians["reach"] = -np.array(d_reach) / robot.leg_length**2
    return HalfStep(int(gait), step, phases, records, boundary, d_step, boundary_jacobians)


def sampled_half_step(robot: Biped, gait: int, x: np.ndarray, options: GaitOptions, samples: int) -> HalfStep:
    """The half step of the optimizer's grid at ``samples`` evenly spaced instants per phase (a result's samples).

    The motion is the one the optimizer saw whatever ``samples``: the toe rotation keeps the time law of the
    grid's ``options.samples`` nodes (``PhaseGrid``) instead of integrating it on the samples. The criterion is
    Simpson's rule on the samples; the phases carry no constraints (``PhaseMotion.at``).
    """
    grid = PhaseGrid.build(options.samples, quadrature=samples)
    step = half_step(robot, gait, x, options, grids=[grid] * len(phase_kinds(gait)))
    step.phases = [phase.at(grid.quadrature) for phase in step.phases]
    return step


@dataclass(frozen=True)
class HalfStepValues:
    """What the NLP reads of a half step, from the compiled core's one call (``CompiledHalfStep``).

    The same names as ``HalfStep``'s: ``cost`` (N² m s), ``duration`` (s), ``step`` (m), ``regular``, and the
    methods ``inequalities`` and, when evaluated with tangents, ``cost_gradient``, ``cost_gauss_newton``,
    ``duration_gradient``, ``inequality_jacobian`` and ``step_tangent``, each along the tangents' columns.
    """

    cost: float
    duration: float
    step: float
    regular: bool
    values: np.ndarray
    step_tangent: np.ndarray | None = None
    gradient: np.ndarray | None = None
    gauss_newton: np.ndarray | None = None
    duration_tangent: np.ndarray | None = None
    jacobian: np.ndarray | None = None

    def inequalities(self) -> np.ndarray:
        """Every inequality value, phases then boundary, feasible where ``<= 0`` (``HalfStep.inequalities``)."""
        return self.values

    def cost_gradient(self) -> np.ndarray:
        """Gradient of ``cost`` (``HalfStep.cost_gradient``)."""
        return _with_tangents(self.gradient)

    def cost_gauss_newton(self) -> np.ndarray:
        """Gauss–Newton matrix of ``cost`` (``HalfStep.cost_gauss_newton``)."""
        return _with_tangents(self.gauss_newton)

    def duration_gradient(self) -> np.ndarray:
        """Gradient of ``duration``."""
        return _with_tangents(self.duration_tangent)

    def inequality_jacobian(self) -> np.ndarray:
        """Jacobian of ``inequalities`` (``HalfStep.inequality_jacobian``)."""
        return _with_tangents(self.jacobian)


def _with_tangents(derivative: np.ndarray | None) -> np.ndarray:
    """A derivative of ``HalfStepValues``, which exists when it was evaluated with tangents."""
    assert derivative is not None, "evaluated without tangents"
    return derivative


class CompiledHalfStep:
    """``half_step`` in one call of the compiled core (``_core.HalfStep``, ``core/src/gaits.cpp``).

    For one gait on one robot with one set of options and grids: the NLP's values and derivatives, without the
    phases' samples.
    Built once per problem and grid (the layout, the contacts, the selectors, the bases); ``half_step`` is its
    reference, and the tests hold the two equal.
    """

    def __init__(self, robot: Biped, gait: int, options: GaitOptions, grids: Sequence[PhaseGrid]):
        self._problem = robot, gait, options, tuple(grids)  # the core's half step is built at the first call
        self._core: Any = None

    def __getstate__(self) -> dict[str, Any]:
        """Pickled without the core's half step, which the first call after unpickling builds again."""
        return {**self.__dict__, "_core": None}

    def __call__(self, x: np.ndarray, tangents: np.ndarray | None = None) -> HalfStepValues | None:
        """The half step's values at ``x`` (with derivatives along ``tangents``, (n, w)).

        ``None`` where the compiled core is not in use or a held system is singular (``half_step``'s least squares
        then solve it).
        """
        core = compiled.core()
        if core is None:
            return None
        if self._core is None:
            robot, gait, options, grids = self._problem
            self._core = core.HalfStep(robot.with_joint_ranges(options.joint_ranges).model,
                                       core_fields(robot, gait, options, grids))
        values = self._core.evaluate(np.asarray(x, dtype=float), tangents)
        return None if values is None else HalfStepValues(*values)


def core_fields(robot: Biped, gait: int, options: GaitOptions, grids: Sequence[PhaseGrid]) -> dict[str, np.ndarray]:
    """What ``_core.HalfStep`` is built from, field by field (``Fields``, ``core/include/biped_gaits/gaits.hpp``).

    Each name with a 2-D array: a vector or an index list as a column, a number 1 x 1; a tuple's parts are
    ``name.0``, ``name.1``, ... The C++ tests' fixtures write the same fields (``core/tests/write_fixtures.py``).
    """
    model = half_step_model(robot, gait, options)
    robot = robot.with_joint_ranges(options.joint_ranges)
    spec = model.spec
    stance, swing = robot.legs[STANCE], robot.legs[charts.other(STANCE)]
    grid = dict(zip(model.kinds, grids, strict=True))
    starts = np.cumsum([0] + [b.size for b in model.plan.blocks])[:-1]
    blocks = {b.name: np.array([start, b.size]) for b, start in zip(model.plan.blocks, starts, strict=True)}

    def held(contacts: list[contact.Contact]) -> tuple[list[int], list[int]]:
        return [c.frame for c in contacts], [c.rows for c in contacts]

    def chain(frame: int) -> list[int]:
        return robot.revolute_chain(frame)[1].tolist()

    flat_grid = grid["flat_foot"]
    description: dict[str, Any] = dict(
        spec=(spec.toe_rotation, spec.double_support, spec.impact), blocks=blocks, size=model.plan.size,
        free=model.free, stance=compiled.leg_geometry(stance), swing=compiled.leg_geometry(swing),
        toe_length=stance.toe_length, leg_length=robot.leg_length, exchange=robot.exchange_index.tolist(),
        touch_contacts=held(model.touch_contacts), flat_stance=held(model.flat_stance),
        ds_contacts=held(model.ds_contacts), touch_selectors=model.touch_selectors, joint_rows=model.joint_rows,
        path_selectors=model.path_selectors, chart_selectors=model.chart_selectors, limits=compiled.limits(robot),
        min_normal=options.min_normal_force,
        flat_frames=(stance.toe_frame, chain(stance.toe_frame), stance.toe_length,
                     [swing.toe_frame, swing.heel_frame]),
        heel_length=stance.heel_length,
        toe_frames=(stance.toe_frame, chain(stance.toe_frame), np.array([stance.toe_length, 0.0]),
                    [swing.toe_frame, swing.heel_frame], robot.mass * robot.gravity),
        momentum_scale=robot.mass * robot.leg_length**2, rate_floor=MIN_RATE_SQUARED,
        ds_frames=(stance.toe_frame, swing.heel_frame, chain(stance.toe_frame), chain(swing.heel_frame)),
        clearance=options.clearance, clearance_in_time=options.clearance_profile == "time",
        min_toe_rotation=options.min_toe_rotation,
        flat_grid=(_basis(quartic(flat_grid.points)), flat_grid.points, flat_grid.weights))
    if spec.impact:
        leaving = [stance.toe_frame] if spec.toe_rotation else [stance.toe_frame, stance.heel_frame]
        description["impact"] = (swing.toe_frame, chain(swing.toe_frame), leaving, [swing.toe_frame, swing.heel_frame],
                                 robot.mass * transitions.IMPULSE_SPEED_SCALE, swing.toe_length + swing.heel_length,
                                 robot.friction)
    if spec.toe_rotation:
        toe = grid["toe_rotation"]
        description["toe_grid"] = (_basis(cubic(toe.points)), toe.points, toe.weights, toe.law, toe.nodes.tolist())
    if spec.double_support:
        ds = grid["double_support"]
        description["ds_grid"] = (_basis(cubic(ds.points)), ds.points, ds.weights)
    return _flattened(description)


def _flattened(description: dict[str, Any]) -> dict[str, np.ndarray]:
    """The fields of a nested description: a dict's entries and a tuple's parts under ``name.key``, ``name.i``."""
    out: dict[str, np.ndarray] = {}

    def add(name: str, value: Any) -> None:
        if isinstance(value, dict):
            for key, part in value.items():
                add(f"{name}.{key}", part)
        elif isinstance(value, tuple):
            for i, part in enumerate(value):
                add(f"{name}.{i}", part)
        else:
            array = np.asarray(value, dtype=float)
            out[name] = array if array.ndim == 2 else array.reshape(-1, 1)

    for name, value in description.items():
        add(name, value)
    return out


def _basis(basis: Basis) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A polynomial basis as the core reads it: values, first and second derivatives."""
    return basis.values, basis.first, basis.second
