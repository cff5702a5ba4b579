"""A gait as a nonlinear program for ``optim``: scaled variables, criterion, speed equality, inequalities.

The optimizer sees ``y ∈ [−1, 1]ⁿ``, the parameters mapped linearly onto their bounds; the criterion (32) is
divided by a reference cost, and the speed ``d/T = v`` is the equality ``(d − v T) / leg_length = 0``
(DESIGN.md section 3: an equality, not the paper's 1e10 penalty (33)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..errors import InvalidInput
from ..motion import charts
from ..motion.gaits import (
    GAITS,
    STANCE,
    CompiledHalfStep,
    GaitSpec,
    HalfStep,
    HalfStepValues,
    Layout,
    half_step,
    layout,
    phase_kinds,
)
from ..motion.quadrature import PhaseGrid
from ..options import GaitOptions
from ..robot.biped import Biped

if TYPE_CHECKING:
    from ..optim import Problem

FEASIBILITY_TOLERANCE = 1e-6
"""Largest violation (scaled units, see ``motion.constraints``) of a result reported ``optimal``."""


def fastest_bound(robot: Biped, gait: int, options: GaitOptions) -> tuple[float, float, float]:
    """An upper bound on the speed ``gait`` can walk at, m/s, and the longest step (m) and shortest half step (s).

    From the bounds of the parameters (``motion.gaits.layout``: the step, the flat foot's duration) and the
    options' shortest toe rotation and double support.
    """
    blocks = {block.name: block for block in layout(robot, gait, options).blocks}
    step = float(blocks["step"].upper.max())
    spec = GAITS[gait]
    shortest = float(blocks["duration"].lower.min()) + (
        options.min_toe_rotation if spec.toe_rotation else 0.0) + (
        options.min_double_support if spec.double_support else 0.0)
    return step / shortest, step, shortest


def check_reachable_speed(robot: Biped, gait: int, speed: float, options: GaitOptions, option: str = "speed") -> None:
    """Refuse, before any solve, a speed above ``fastest_bound``: no half step of the gait can walk that fast.

    Raises:
        InvalidInput: naming the bound and what it comes from (``option``: the name of the speed in the message).
    """
    fastest, step, shortest = fastest_bound(robot, gait, options)
    if speed > fastest:
        raise InvalidInput(f"{option} {speed:g} m/s: gait {gait} of {robot.name} cannot walk faster than "
                           f"{fastest:.3g} m/s, its longest step ({step:.3g} m) in its shortest half step "
                           f"({shortest:.3g} s); give a slower speed")


class GaitProblem:
    """The half step of one gait at one speed, as functions of the scaled variables ``y``.

    Evaluations are cached on the last ``y``: the objective and the constraints share one half-step evaluation
    per point (``values``), their derivatives one evaluation with tangents (``derivatives``); both are the
    compiled core's one call when it is in use (``CompiledHalfStep``). ``evaluate`` and ``differentiate`` give the
    whole ``HalfStep`` (its phases' samples) for what reads more than the NLP does. The phases are evaluated on
    ``grids``: the ``options.samples`` evenly spaced nodes, and the instants a refinement adds (``use_grids``).
    """

    def __init__(self, robot: Biped, gait: int, speed: float, options: GaitOptions | None = None):
        self.options = options or GaitOptions()
        self.robot, self.gait, self.speed = robot.with_joint_ranges(self.options.joint_ranges), gait, float(speed)
        self.layout: Layout = layout(robot, gait, self.options)
        self.center = 0.5 * (self.layout.upper + self.layout.lower)
        self.half_width = 0.5 * (self.layout.upper - self.layout.lower)
        # (m g l)² · 0.01 s/m: the weight's moment at one leg length, squared, held 10 ms per metre (N² m s);
        # it brings the paper robots' criterion to order 1.
        self.cost_scale = (robot.mass * robot.gravity * robot.leg_length) ** 2 * 0.01
        self.grids: tuple[PhaseGrid, ...] = (PhaseGrid.even(self.options.samples),) * len(phase_kinds(gait))
        self._cache: tuple[bytes, HalfStep] | None = None
        self._derivative_cache: tuple[bytes, HalfStep] | None = None
        self._compiled = CompiledHalfStep(self.robot, gait, self.options, self.grids)
        self._values_cache: tuple[bytes, HalfStep | HalfStepValues] | None = None
        self._derivative_values_cache: tuple[bytes, HalfStep | HalfStepValues] | None = None
        self.differentiate_every_evaluation = False
        """Build every evaluation with tangents: cheaper than a second build when a solver asks for the
        derivatives at nearly every point it evaluates (an SQP whose first trial step is accepted)."""

    def use_grids(self, grids: tuple[PhaseGrid, ...]) -> None:
        """Evaluate the phases on ``grids`` (one per phase, ``phase_kinds`` order) from now on."""
        self.grids = grids
        self._compiled = CompiledHalfStep(self.robot, self.gait, self.options, grids)
        self._cache = self._derivative_cache = self._values_cache = self._derivative_values_cache = None

    def parameters(self, y: np.ndarray) -> np.ndarray:
        """Parameters (SI) from scaled variables."""
        return self.center + self.half_width * np.asarray(y, dtype=float)

    def scaled(self, x: np.ndarray) -> np.ndarray:
        """Scaled variables from parameters."""
        return (np.asarray(x, dtype=float) - self.center) / self.half_width

    def evaluate(self, y: np.ndarray) -> HalfStep:
        """The half step at scaled point ``y`` (cached)."""
        if self.differentiate_every_evaluation:
            return self.differentiate(y)
        key = np.asarray(y, dtype=float).tobytes()
        if self._cache is None or self._cache[0] != key:
            self._cache = (key, half_step(self.robot, self.gait, self.parameters(y), self.options, grids=self.grids))
        return self._cache[1]

    def differentiate(self, y: np.ndarray) -> HalfStep:
        """The half step at ``y`` with the Jacobians with respect to ``y`` (cached)."""
        key = np.asarray(y, dtype=float).tobytes()
        if self._derivative_cache is None or self._derivative_cache[0] != key:
            step = half_step(self.robot, self.gait, self.parameters(y), self.options,
                             tangents=np.diag(self.half_width), grids=self.grids)
            self._derivative_cache = self._cache = (key, step)
        return self._derivative_cache[1]

    def values(self, y: np.ndarray) -> HalfStep | HalfStepValues:
        """What the NLP reads of the half step at ``y`` (cached).

        The compiled core's one call (``CompiledHalfStep``), or ``evaluate``'s half step where the core is not in use
        or cannot solve it.
        """
        if self.differentiate_every_evaluation:
            return self.derivatives(y)
        key = np.asarray(y, dtype=float).tobytes()
        if self._values_cache is None or self._values_cache[0] != key:
            self._values_cache = (key, self._compiled(self.parameters(y)) or self.evaluate(y))
        return self._values_cache[1]

    def derivatives(self, y: np.ndarray) -> HalfStep | HalfStepValues:
        """``values`` with the derivatives with respect to ``y`` (cached; ``differentiate`` where not compiled)."""
        key = np.asarray(y, dtype=float).tobytes()
        if self._derivative_values_cache is None or self._derivative_values_cache[0] != key:
            step = self._compiled(self.parameters(y), np.diag(self.half_width)) or self.differentiate(y)
            self._derivative_values_cache = self._values_cache = (key, step)
        return self._derivative_values_cache[1]

    def objective_gradient(self, y: np.ndarray) -> np.ndarray:
        """Gradient (n,) of ``objective``."""
        return self.derivatives(y).cost_gradient() / self.cost_scale

    def objective_gauss_newton(self, y: np.ndarray) -> np.ndarray:
        """Gauss–Newton matrix (n, n) of ``objective`` (``HalfStep.cost_gauss_newton``)."""
        return self.derivatives(y).cost_gauss_newton() / self.cost_scale

    def equality_jacobian(self, y: np.ndarray) -> np.ndarray:
        """Jacobian (1, n) of ``equalities``."""
        step = self.derivatives(y)
        assert step.step_tangent is not None
        return ((step.step_tangent - self.speed * step.duration_gradient()) / self.robot.leg_length)[None, :]

    def inequality_jacobian(self, y: np.ndarray) -> np.ndarray:
        """Jacobian (m, n) of ``inequalities``."""
        return self.derivatives(y).inequality_jacobian()

    def objective(self, y: np.ndarray) -> float:
        """Criterion (32) in units of ``cost_scale``."""
        return self.values(y).cost / self.cost_scale

    def equalities(self, y: np.ndarray) -> np.ndarray:
        """The speed: ``(d − v T) / leg_length`` (1,)."""
        step = self.values(y)
        return np.array([(step.step - self.speed * step.duration) / self.robot.leg_length])

    def inequalities(self, y: np.ndarray) -> np.ndarray:
        """All sampled and boundary inequalities, feasible where ``<= 0``."""
        return self.values(y).inequalities()

    def nlp(self, exact: bool = True) -> Problem:
        """The program for ``optim``: ``min objective  s.t.  equalities = 0, inequalities ≤ 0, −1 ≤ y ≤ 1``.

        With ``exact``, the derivatives above and the criterion's Gauss–Newton matrix as the known part of the
        Hessian; else none of them (the solver's finite differences).
        """
        from .. import optim  # imported where it is used: the package root and the CLI stay light

        n = self.layout.size
        return optim.Problem(
            objective=self.objective, eq=self.equalities, ineq=self.inequalities, lb=-np.ones(n), ub=np.ones(n),
            gradient=self.objective_gradient if exact else None,
            eq_jacobian=self.equality_jacobian if exact else None,
            ineq_jacobian=self.inequality_jacobian if exact else None,
            hessian=self.objective_gauss_newton if exact else None)

    def initial_guess(self, shape: KinematicShape | None = None) -> np.ndarray:
        """A kinematic start in scaled variables (see ``kinematic_guess``), inside the bounds."""
        return self.scaled(np.clip(kinematic_guess(self, shape), self.layout.lower, self.layout.upper))


def middle_joints(robot: Biped, stance_knee: float, swing_knee: float, swing_thigh: float, torso: float) -> np.ndarray:
    """Joint angles (6,) with the hip above the flat stance ankle and the swing foot flat, lifted by its knee."""
    q = np.zeros(9)
    stance, swing = robot.legs[STANCE], robot.legs[charts.other(STANCE)]
    _, offset = charts.leg_reach(stance, stance_knee)
    q[stance.hip] = -offset - torso - stance.thigh_angle0
    q[stance.knee] = stance_knee
    q[stance.ankle] = -torso - q[stance.hip] - stance_knee
    q[swing.hip] = swing_thigh - torso - swing.thigh_angle0
    q[swing.knee] = swing_knee
    q[swing.ankle] = -torso - q[swing.hip] - swing_knee
    return q[3:]


@dataclass(frozen=True)
class KinematicShape:
    """The free choices of a kinematic start (``kinematic_guess``).

    Attributes:
        step: step length, leg lengths; ``None``: ``0.45 + 0.35 v`` (v in m/s).
        knee: knee bend at touchdown and of the stance knee at mid-stance, rad (at least 0.02 rad above the knee
            range's lower end).
        toe_share: share of the half step in toe rotation (gaits 4-6).
        double_share: share of the half step in double support (gaits 3 and 6).
    """

    step: float | None = None
    knee: float = 0.15
    toe_share: float = 0.2
    double_share: float = 0.15


def kinematic_guess(problem: GaitProblem, shape: KinematicShape | None = None) -> np.ndarray:
    """A start any robot can use: a step growing with speed, slightly bent knees, still boundaries.

    By default (``KinematicShape``) a step ``d = leg · (0.45 + 0.35 v)`` (m, v in m/s) and the half-step
    duration ``d / v``, split into flat foot (65 %), toe rotation (20 %, gaits 4-6) and double support (15 %,
    gaits 3 and 6; the rest is flat foot where a sub-phase is absent). At touchdown the knees bend 0.15 rad,
    the torso leans 0.05 rad forward, a landing heel points 0.15 rad up and a back heel is 0.15 rad up. At
    mid-swing the hip is above the stance ankle and the swing knee bends 0.8 rad; at heel-off the joints are
    half-way between mid-swing and touchdown with the stance foot flat. The toe rotation's path runs straight
    from heel-off to touchdown at the constant rate 1 / duration, which sets the heel-off joint velocities; the
    other boundary velocities and the front heel's force start at zero. Where the toe rotation would have no time
    law (eq. (24)), the step grows by ``LONGER_STEP`` until it has one.
    """
    robot, speed, options = problem.robot, problem.speed, problem.options
    shape = shape or KinematicShape()
    spec = GAITS[problem.gait]
    step = robot.leg_length * (0.45 + 0.35 * speed if shape.step is None else shape.step)
    if not math.isfinite(step):
        raise InvalidInput(f"speed {speed!r} m/s: give a finite positive walking speed")
    torso, knee, foot = 0.05, max(shape.knee, robot.knee_floor + 0.02), 0.15
    chart = np.array([foot if spec.toe_rotation else 0.0, -foot if spec.double_support else 0.0, knee, knee, torso])
    free = np.array([spec.toe_rotation, spec.double_support, True, True, True])

    def pack(step: float, toe: float) -> np.ndarray:
        total = step / speed
        double = max(shape.double_share * total, options.min_double_support + 0.01) if spec.double_support else 0.0
        values: dict[str, np.ndarray] = {
            "step": np.array([step]), "touchdown": chart[free], "duration": np.array([total - toe - double]),
            "middle": middle_joints(robot, knee, 0.8, -0.1, torso),
        }
        for block in problem.layout.blocks:
            if block.name.endswith("rates") or block.name == "front_force":
                values[block.name] = np.zeros(block.size)
        if spec.toe_rotation:
            q_touch, _ = charts.double_contact_configuration(robot, STANCE, step, chart)
            heel_off = 0.5 * (values["middle"] + q_touch[3:])
            stance = robot.legs[STANCE]
            heel_off[stance.ankle - 3] = -torso - heel_off[stance.hip - 3] - heel_off[stance.knee - 3]
            values["heel_off"] = heel_off
            selectors = charts.joint_selectors(robot, STANCE)
            heel_off_q = charts.stance_configuration(robot, STANCE, 0.0, heel_off, stance.toe_length)
            straight = selectors @ q_touch - selectors @ heel_off_q
            values["touchdown_rates"] = straight if spec.impact else _chart_slope(spec, straight)
            values["log_initial_rate"] = np.array([math.log(1.0 / toe)])
            values["heel_off_rates"] = straight[1:] / toe  # the straight path's joint slopes times ṡ(0)
        if spec.double_support:
            values["ds_final"] = np.array([foot, knee, knee, torso])
            values["ds_duration"] = np.array([double])
        return problem.layout.pack(values)

    if not spec.toe_rotation:
        return pack(step, 0.0)
    # A short step can leave the toe rotation without a time law (the robot turns backward about the toe at
    # heel-off, I(0) < 0: table3's gaits 4-6 below 1 m/s); the step then grows until it has one.
    lengths = np.arange(step, MAX_GUESS_STEP * robot.leg_length, LONGER_STEP * robot.leg_length)
    for longer in (float(length) for length in lengths):
        x = pack(longer, shape.toe_share * longer / speed)
        inside = np.clip(x, problem.layout.lower, problem.layout.upper)
        if half_step(robot, problem.gait, inside, options).regular:
            return x
    return pack(step, shape.toe_share * step / speed)


LONGER_STEP = 0.05
"""Increment of a toe-rotation gait's kinematic step in search of a time law, leg lengths."""
MAX_GUESS_STEP = 1.2
"""Longest kinematic step tried, leg lengths."""


def _chart_slope(spec: GaitSpec, straight: np.ndarray) -> np.ndarray:
    """Chart-coordinate slopes of the straight path: back foot pitch, (front foot pitch,) knees, torso."""
    # straight = [foot pitch, hip, knee, ankle (stance), hip, knee, ankle (swing)] differences.
    back_pitch, stance_knee, swing_knee = straight[0], straight[2], straight[5]
    torso = straight[0] - straight[1] - straight[2] - straight[3]
    front = [0.0] if spec.double_support else []
    return np.array([back_pitch, *front, stance_knee, swing_knee, torso])
