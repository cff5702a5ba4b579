"""A gait as a nonlinear program for ``optim``: scaled variables, criterion, speed equality, inequalities.

The optimizer sees ``y ∈ [−1, 1]ⁿ``, the parameters mapped linearly onto their bounds; the criterion (32) is
divided by a reference cost, and the speed ``d/T = v`` is the equality ``(d − v T) / leg_length = 0``
(DESIGN.md section 3: an equality, not the paper's 1e10 penalty (33)).
"""

from __future__ import annotations

import math

import numpy as np

from . import charts
from .biped import Biped
from .gaits import STANCE, HalfStep, Layout, half_step, layout
from .options import GaitOptions


class GaitProblem:
    """The half step of one gait at one speed, as functions of the scaled variables ``y``.

    Evaluations are cached on the last ``y``: the objective, the constraints and their finite differences
    share one half-step evaluation per point.
    """

    def __init__(self, robot: Biped, gait: int, speed: float, options: GaitOptions | None = None):
        self.robot, self.gait, self.speed = robot, gait, float(speed)
        self.options = options or GaitOptions()
        self.layout: Layout = layout(robot, gait, self.options)
        self.center = 0.5 * (self.layout.upper + self.layout.lower)
        self.half_width = 0.5 * (self.layout.upper - self.layout.lower)
        self.cost_scale = (robot.mass * robot.gravity * robot.leg_length) ** 2 * 0.01
        self._cache: tuple[bytes, HalfStep] | None = None

    def parameters(self, y: np.ndarray) -> np.ndarray:
        """Parameters (SI) from scaled variables."""
        return self.center + self.half_width * np.asarray(y, dtype=float)

    def scaled(self, x: np.ndarray) -> np.ndarray:
        """Scaled variables from parameters."""
        return (np.asarray(x, dtype=float) - self.center) / self.half_width

    def evaluate(self, y: np.ndarray) -> HalfStep:
        """The half step at scaled point ``y`` (cached)."""
        key = np.asarray(y, dtype=float).tobytes()
        if self._cache is None or self._cache[0] != key:
            self._cache = (key, half_step(self.robot, self.gait, self.parameters(y), self.options))
        return self._cache[1]

    def objective(self, y: np.ndarray) -> float:
        """Criterion (32) in units of ``cost_scale``."""
        return self.evaluate(y).cost / self.cost_scale

    def equalities(self, y: np.ndarray) -> np.ndarray:
        """The speed: ``(d − v T) / leg_length`` (1,)."""
        step = self.evaluate(y)
        return np.array([(step.step - self.speed * step.duration) / self.robot.leg_length])

    def inequalities(self, y: np.ndarray) -> np.ndarray:
        """All sampled and boundary inequalities, feasible where ``<= 0``."""
        return self.evaluate(y).inequalities()

    def initial_guess(self) -> np.ndarray:
        """A kinematic start in scaled variables (see ``kinematic_guess``)."""
        return self.scaled(np.clip(kinematic_guess(self), self.layout.lower, self.layout.upper))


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


def kinematic_guess(problem: GaitProblem) -> np.ndarray:
    """A start any robot can use: a step growing with speed, slightly bent knees, zero boundary rates.

    Step ``d = leg · (0.45 + 0.35 v)`` (m, v in m/s), the half-step duration ``d / v``, of which 15 % double
    support for gait 3; knees bent 0.15 rad at touchdown, torso 0.05 rad forward; at mid-swing the hip is above
    the stance ankle and the swing knee bends 0.8 rad. Every boundary velocity and the front heel's horizontal
    force start at zero.
    """
    robot, speed = problem.robot, problem.speed
    step = robot.leg_length * (0.45 + 0.35 * speed)
    total = step / speed
    torso, knee = 0.05, 0.15
    values: dict[str, np.ndarray] = {"step": np.array([step])}
    for block in problem.layout.blocks:
        if block.name.endswith("rates") or block.name == "front_force":
            values[block.name] = np.zeros(block.size)
    middle = middle_joints(robot, knee, 0.8, -0.1, torso)
    values["middle"] = middle
    if problem.gait in (1, 2):
        values["final"] = np.array([knee, knee, torso])
        values["duration"] = np.array([total])
    else:
        ds = max(0.15 * total, problem.options.min_double_support + 0.01)
        values["final"] = np.array([-0.15, knee, knee, torso])
        values["duration"] = np.array([total - ds])
        values["ds_final"] = np.array([0.15, knee, knee, torso])
        values["ds_duration"] = np.array([ds])
    if not math.isfinite(step):
        raise ValueError("speed must be finite")
    return problem.layout.pack(values)
