"""Re-check a result file (docs/result-file.md) with nothing but the robot's URDF and the file.

Independent of how the gait was computed: the equations of motion at every sample with the stated contact
forces, the contact points fixed, the limits and contact conditions on the samples, the periodicity after
exchanging the legs, and the cost from a quadrature of the stated torques. Every recorded number that the file
determines is recomputed too: the cost from the parameters (the optimizer's criterion on its dense grid), the
duration from the samples' instants, the step length from the feet, and the speed as step length / duration.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from ..errors import ResultFileError
from ..motion import contact, dynamics
from ..motion.gaits import GAITS, half_step, layout
from ..options import GaitOptions
from ..robot.biped import Biped
from ..solve.problem import FEASIBILITY_TOLERANCE, GaitProblem
from ..solve.refinement import dense_grid
from ..solve.result import GaitResult, as_result

PHYSICS_TOLERANCES = {
    "equations_of_motion": 1e-8, "contact_velocity": 1e-10, "periodicity_q": 1e-8, "periodicity_v": 1e-8,
    "under_actuation": 1e-8, "toe_centre_of_pressure": 1e-10, "cost_relative_error": 1e-2,
    "cost_recomputed": 1e-9, "duration_error": 1e-9, "step_length_error": 1e-8, "speed_equality": FEASIBILITY_TOLERANCE,
}
"""Largest error of each physical figure of a consistent result, in the units of ``Check``. The first six are
roundoff (observed 1e-13 or less); ``cost_relative_error`` is the file's quadrature of its own samples against
the reported criterion (the quadrature's error: observed 3e-3 with 50 samples per phase, 2e-8 with 210);
``cost_recomputed`` the reported cost against the criterion recomputed from the parameters, relative (roundoff:
observed 1e-15 or less); ``duration_error`` (s) and ``step_length_error`` (m) roundoff; ``speed_equality`` the
optimizer's own tolerance on its speed equality d = v T (``FEASIBILITY_TOLERANCE``, in leg lengths)."""
TOE_FIGURES = ("under_actuation", "toe_centre_of_pressure")
"""The figures of a toe rotation, checked only where a result has one."""
OPTIMAL_FIGURES = ("speed_equality",)
"""The figures checked only on an optimal result: a result that is not optimal may miss its requested speed."""
CONSTRAINT_REFERENCES = {
    "torque": "the torque limit", "joint_velocity": "the velocity limit", "joint_range": "the joint's range",
    "normal_force": "the robot's weight", "friction": "the robot's weight", "zmp": "the foot's length",
    "clearance": "the clearance height", "toe_rotation": "the shortest toe rotation",
}
"""What each constraint's value is a fraction of: the amount by which the limit is exceeded (> 0) or the margin
left (< 0). ``normal_force`` is the minimum normal force minus the vertical force; ``friction`` is |fx| − μ fz;
``toe_rotation`` the floor ``GaitOptions.min_toe_rotation`` minus the rotation's duration (where there is one)."""


@dataclass
class Check:
    """Measured errors of a result (absolute unless named relative)."""

    equations_of_motion: float = 0.0
    """Largest residual of ``M a + h − Sᵀτ − Σ Jᵀf``, relative to the largest torque limit."""
    contact_velocity: float = 0.0
    """Largest velocity of a point in contact, m/s."""
    periodicity_q: float = 0.0
    periodicity_v: float = 0.0
    under_actuation: float = 0.0
    """Toe rotation: largest ``|σ̇ − m g (x_G − x_toe)|`` (rate of the angular momentum about the toe against the
    moment of gravity, the only external force but the toe's reaction), relative to ``m g l``."""
    toe_centre_of_pressure: float = 0.0
    """Toe rotation: largest distance from the point where the ground force acts to the toe, m."""
    cost_relative_error: float = 0.0
    """|quadrature of the stated torques / step length − cost| / cost (Simpson's rule on the file's samples)."""
    cost_recomputed: float | None = None
    """|criterion recomputed from the parameters on the optimizer's dense grid − cost| / cost; None where the
    parameters are of an earlier layout (they cannot be recomputed)."""
    duration_error: float = 0.0
    """|last instant − first instant − duration|, s."""
    step_length_error: float = 0.0
    """|the new stance toe at the end − the stance toe at the start, along x − step length|, m."""
    speed_equality: float = 0.0
    """|step length − speed × duration| / leg length: the speed recorded against the motion's."""
    optimal: bool = False
    """Whether the result says it is optimal (the figures ``OPTIMAL_FIGURES`` are checked only then)."""
    violations: dict[str, float] = field(default_factory=dict)
    """Largest value per constraint on the samples: the excess over its limit as a fraction of
    ``CONSTRAINT_REFERENCES`` (≤ 0: it holds, with that margin)."""
    dense_checked: bool = False
    """Whether the optimizer checked the constraints on a dense grid too (``solver.refinement`` in the file)."""
    grid_only: tuple[str, ...] = ()
    """The constraints the optimizer held on its grid only (``solver.refinement.grid_only`` in the file)."""
    toe_rotation: bool = False
    """Whether the result has a toe rotation (the figures ``TOE_FIGURES`` are checked only then)."""
    where: dict[str, str] = field(default_factory=dict)
    """Per constraint, where its largest value is: the joint or contact, its value against the limit, the phase
    and the instant, e.g. ``left_hip 2.31 rad/s (limit 2.09) in phase 0 (flat_foot) at t = 0.123 s``."""

    @property
    def ok(self) -> bool:
        """True when the physics is consistent: every figure within its ``PHYSICS_TOLERANCES``.

        The constraints are reported apart, by ``exceeded``: between the optimizer's grid points they may be.
        """
        return not self.failures()

    def figures(self) -> dict[str, float]:
        """The physical figures that apply to this result, by name."""
        return {name: getattr(self, name) for name in PHYSICS_TOLERANCES
                if (self.toe_rotation or name not in TOE_FIGURES) and (self.optimal or name not in OPTIMAL_FIGURES)
                and getattr(self, name) is not None}

    def failures(self) -> dict[str, float]:
        """The physical figures above their ``PHYSICS_TOLERANCES``, with their values."""
        return {name: value for name, value in self.figures().items() if not value <= PHYSICS_TOLERANCES[name]}

    def exceeded(self) -> dict[str, float]:
        """The constraints exceeded on the samples by more than the optimizer's ``FEASIBILITY_TOLERANCE``."""
        return {name: value for name, value in self.violations.items() if not value <= FEASIBILITY_TOLERANCE}

    def __str__(self) -> str:
        """Two tables, the physics against its tolerances and each constraint against its limit, and verdicts."""
        lines = [f"{'physics (roundoff)':24} {'largest error':>13} {'tolerance':>10}  verdict"]
        failures = self.failures()
        for name, value in self.figures().items():
            verdict = f"FAILS: {value / PHYSICS_TOLERANCES[name]:.3g} times the tolerance" if name in failures \
                else "passes"
            lines.append(f"{name:24} {value:13.2e} {PHYSICS_TOLERANCES[name]:10.0e}  {verdict}")
        lines.append(f"{'constraint':24} {'over limit':>13}  verdict, relative to the limit")
        for name, value in self.violations.items():
            lines.append(f"{name:24} {100 * value:+12.3g}%  {self._verdict(name, value)}")
            lines += [f"{'':26}at {self.where[name]}"] if name in self.where else []
        exceeded = self.exceeded()
        if exceeded:
            name, worst = max(exceeded.items(), key=lambda item: item[1])
            between = (", all between the optimizer's grid points: the result is optimal, held on its grid"
                       f"{' and dense check' if self.dense_checked else ''}") if self.optimal else ""
            lines.append(f"constraints: {len(exceeded)} of {len(self.violations)} exceeded on these samples, "
                         f"at most {name} by {100 * worst:.3g} % of {CONSTRAINT_REFERENCES.get(name, 'its scale')}"
                         f"{between}")
        else:
            lines.append(f"constraints: all {len(self.violations)} hold on these samples")
        if failures:
            lines.append("inconsistent: " + ", ".join(f"{name} {value:.3g} > {PHYSICS_TOLERANCES[name]:g}"
                                                      for name, value in failures.items()))
        else:
            lines.append("consistent: the physics holds to roundoff")
        return "\n".join(lines)

    def _verdict(self, name: str, value: float) -> str:
        """One constraint's verdict in words.

        It passes with its margin, passes to the tolerance, is above the limit between the grid points of an
        optimal result (which holds it on its grid, and on its dense check unless it is one of its
        ``grid_only``), or fails by how much.
        """
        reference = CONSTRAINT_REFERENCES.get(name, "its scale")
        if value <= 0.0:
            return f"passes, {100 * -value + 0.0:.3g} % of {reference} to spare"  # + 0.0: no "-0" at 0
        if value <= FEASIBILITY_TOLERANCE:
            return f"passes to the optimizer's tolerance {FEASIBILITY_TOLERANCE:g} ({100 * value:.2g} % of {reference})"
        if self.optimal:
            held = ("its grid only (solver.refinement.grid_only)" if name in self.grid_only else
                    "its grid and dense check" if self.dense_checked else
                    "its grid alone (a file of an earlier release: no dense check)")
            return f"above by {100 * value:.3g} % of {reference} between the optimizer's grid points; held on {held}"
        return f"FAILS by {100 * value:.3g} % of {reference}"


def _frame_of_body(robot: Biped, body: str) -> int:
    leg = next(leg for leg in robot.legs.values() if robot.model.frames[leg.foot_frame].name == body)
    return leg.toe_frame


def check_result(result: GaitResult | str | Path, robot: Biped | None = None,
                 options: GaitOptions | None = None) -> Check:
    """Re-check ``result``: a ``GaitResult`` or the path of a result file.

    ``robot`` defaults to the one the file names (``GaitResult.load_biped``).

    ``print(check_result(result))`` shows every figure against its tolerance and every constraint against its
    limit; ``.ok`` says whether the physics is consistent, ``.exceeded()`` which constraints are exceeded.

    Raises:
        TypeError: ``result`` is neither a ``GaitResult`` nor a path.
        ResultFileError: the file cannot be read.
    """
    result = as_result(result, "check_result")
    # SciPy's Simpson's rule on the file's own instants (uneven in a toe rotation), imported by a check and not
    # with the module: no module of the optimize path imports SciPy at its top (issue 30).
    from scipy.integrate import simpson

    options = options or result.gait_options()
    robot = (robot or result.load_biped()).with_joint_ranges(options.joint_ranges)
    refinement = result.solver.get("refinement")
    check = Check(toe_rotation=any(p["kind"] == "toe_rotation" for p in result.phases), optimal=result.optimal,
                  dense_checked=refinement is not None, grid_only=tuple((refinement or {}).get("grid_only", ())))
    scale = float(robot.torque_limit.max())
    effort = 0.0

    def worst(name: str, values: np.ndarray, phase: int, t: np.ndarray) -> tuple[int, int] | None:
        """Keep the largest of ``values`` (N,) or (N, k) of phase ``phase`` (one row: the phase as a whole).

        Returns its sample and column where it is the largest so far (``where`` then names the phase and the
        instant; the caller puts what is limited in front), else None.
        """
        rows = np.asarray(values, dtype=float).reshape(len(values), -1)
        k, column = (int(i) for i in np.unravel_index(int(np.argmax(rows)), rows.shape))
        if not float(rows[k, column]) > check.violations.get(name, -np.inf):
            return None
        check.violations[name] = float(rows[k, column])
        instant = f" at t = {t[k]:.3f} s" if len(rows) == len(t) else ""
        check.where[name] = f"in phase {phase} ({result.phases[phase]['kind']}){instant}"
        return k, column

    def name_it(name: str, text: str) -> None:
        check.where[name] = f"{text} {check.where[name]}"

    single = [i for i, p in enumerate(result.phases) if p["kind"] != "double_support"]
    swing = robot.legs["right" if result.phases[0]["stance_leg"] == "left" else "left"]
    swing_frames = (swing.toe_frame, swing.heel_frame)

    def swing_points(q: np.ndarray) -> np.ndarray:
        pin.framesForwardKinematics(robot.model, robot.data, q)
        return np.array([robot.data.oMf[f].translation[::2] for f in swing_frames])

    # The clearance window: the single support's first and last instants, or each swing point's x there.
    first, last = result.phase_arrays(single[0]), result.phase_arrays(single[-1])
    if options.clearance_profile == "time":
        window = np.full(2, first["t"][0]), np.full(2, last["t"][-1])
    else:
        window = swing_points(first["q"][0])[:, 0], swing_points(last["q"][-1])[:, 0]
    for index, phase in enumerate(result.phases):
        arrays = result.phase_arrays(index)
        t, q, v, a, tau = (arrays[k] for k in ("t", "q", "v", "a", "tau"))
        for k in range(len(t)):
            contact.update_kinematics(robot, q[k])
            residual = pin.rnea(robot.model, robot.data, q[k], v[k], a[k]).copy()
            residual[3:] -= tau[k]
            for c in phase["contacts"]:
                frame = _frame_of_body(robot, c["body"])
                offset = np.asarray(c["point"][k]) - contact.frame_position(robot, frame)
                jacobian = contact.point_jacobian(robot, frame, offset)
                residual -= jacobian.T @ np.asarray(c["force"][k])
                check.contact_velocity = max(check.contact_velocity, float(np.abs(jacobian @ v[k]).max()))
            check.equations_of_motion = max(check.equations_of_motion, float(np.abs(residual).max()) / scale)
            if phase["kind"] == "toe_rotation":
                toe = contact.frame_position(robot, robot.legs[phase["stance_leg"]].toe_frame).copy()
                point = np.asarray(phase["contacts"][0]["point"][k])
                check.toe_centre_of_pressure = max(check.toe_centre_of_pressure, float(np.abs(point - toe).max()))
                rate = dynamics.angular_momentum_rate_about(robot, toe, q[k], v[k], a[k])
                moment = dynamics.gravity_moment_about(robot, toe, q[k])
                balance = abs(rate - moment) / (robot.mass * robot.gravity * robot.leg_length)
                check.under_actuation = max(check.under_actuation, balance)
        weights = simpson(np.eye(len(t)), x=t, axis=0)
        effort += float(weights @ np.einsum("ij,ij->i", tau, tau))
        names = robot.joint_names
        if at := worst("torque", np.abs(tau) / robot.torque_limit - 1.0, index, t):
            name_it("torque", f"{names[at[1]]} {abs(tau[at]):.6g} N m (limit {robot.torque_limit[at[1]]:.4g})")
        if at := worst("joint_velocity", np.abs(v[:, 3:]) / robot.velocity_limit - 1.0, index, t):
            k, j = at
            name_it("joint_velocity", f"{names[j]} {abs(v[k, 3 + j]):.6g} rad/s (limit {robot.velocity_limit[j]:.4g})")
        span = robot.upper - robot.lower
        if at := worst("joint_range", np.maximum(q[:, 3:] - robot.upper, robot.lower - q[:, 3:]) / span, index, t):
            k, j = at
            name_it("joint_range", f"{names[j]} {q[k, 3 + j]:.4g} rad (range {robot.lower[j]:.4g} to "
                                   f"{robot.upper[j]:.4g})")
        weight = robot.mass * robot.gravity
        for c in phase["contacts"]:
            force = np.asarray(c["force"])
            if at := worst("normal_force", (options.min_normal_force - force[:, 1]) / weight, index, t):
                name_it("normal_force", f"{c['body']} {force[at[0], 1]:.4g} N (floor {options.min_normal_force:.4g})")
            if at := worst("friction", (np.abs(force[:, 0]) - robot.friction * force[:, 1]) / weight, index, t):
                fx, fz = force[at[0]]
                name_it("friction", f"{c['body']} |fx| {abs(fx):.4g} N, μ fz {robot.friction * fz:.4g} N")
        if phase["kind"] == "toe_rotation" and options.min_toe_rotation > 0.0:
            if worst("toe_rotation", np.array([1.0 - (t[-1] - t[0]) / options.min_toe_rotation]), index, t):
                name_it("toe_rotation", f"{t[-1] - t[0]:.4g} s (floor {options.min_toe_rotation:.4g})")
        if phase["kind"] == "flat_foot":
            leg = robot.legs[phase["stance_leg"]]
            cop = np.asarray(phase["contacts"][0]["point"])[:, 0]
            length = leg.toe_length + leg.heel_length
            if at := worst("zmp", np.maximum(cop - leg.toe_length, -leg.heel_length - cop) / length, index, t):
                name_it("zmp", f"ZMP at x = {cop[at[0]]:.4g} m (sole {-leg.heel_length:.4g} to {leg.toe_length:.4g} m)")
        if phase["kind"] != "double_support":
            for k in range(len(t)):
                points = swing_points(q[k])
                coordinate = np.full(2, t[k]) if options.clearance_profile == "time" else points[:, 0]
                span = window[1] - window[0]
                fraction = np.clip((coordinate - window[0]) / np.where(span > 0, span, np.inf), 0.0, 1.0)
                floor = options.clearance * np.sin(np.pi * fraction)
                if at := worst("clearance", ((floor - points[:, 1]) / options.clearance)[None, :], index, t[k:k + 1]):
                    end = at[1]
                    name_it("clearance", f"swing {('toe', 'heel')[end]} {1e3 * points[end, 1]:.4g} mm high "
                                         f"(curve {1e3 * floor[end]:.4g} mm)")
    check.cost_relative_error = abs(effort / result.step_length - result.cost) / result.cost
    first = result.phase_arrays(0)
    last = result.phase_arrays(len(result.phases) - 1)
    v_plus = np.asarray(result.transitions[-1]["v_plus"])
    check.periodicity_q = float(np.abs(robot.exchange(last["q"][-1], result.step_length) - first["q"][0]).max())
    check.periodicity_v = float(np.abs(robot.exchange(v_plus) - first["v"][0]).max())
    check.duration_error = abs(float(last["t"][-1] - first["t"][0]) - result.duration)
    check.step_length_error = abs(_feet_apart(robot, result) - result.step_length)
    check.speed_equality = abs(result.step_length - result.speed * result.duration) / robot.leg_length
    recomputed = _recomputed_cost(result, robot, options)
    check.cost_recomputed = None if recomputed is None else abs(recomputed - result.cost) / result.cost
    return check


def _feet_apart(robot: Biped, result: GaitResult) -> float:
    """M along x from the stance toe at the start of the half step to the other toe (the new stance) at its end."""
    stance = result.phases[0]["stance_leg"]
    ends = ((result.phase_arrays(0)["q"][0], robot.legs[stance].toe_frame),
            (result.phase_arrays(len(result.phases) - 1)["q"][-1],
             robot.legs["right" if stance == "left" else "left"].toe_frame))
    x = []
    for q, frame in ends:
        pin.framesForwardKinematics(robot.model, robot.data, q)
        x.append(float(robot.data.oMf[frame].translation[0]))
    return x[1] - x[0]


def _recomputed_cost(result: GaitResult, robot: Biped, options: GaitOptions) -> float | None:
    """N² m s, the criterion recomputed from the file's parameters on the optimizer's dense grid.

    As ``optimize`` reports it; None when the parameters are of another layout than this release's (an earlier
    file).
    """
    names = layout(robot, result.gait, options).names()
    # As ``GaitResult.resampled``: a file without the record predates it, and gaits 4-6 changed their layout since.
    recorded = result.parameter_names or (names if not GAITS[result.gait].toe_rotation else [])
    if recorded != names or len(result.parameters) != len(names):
        return None
    problem = GaitProblem(robot, result.gait, result.speed, options)
    try:
        step = half_step(robot, result.gait, np.asarray(result.parameters, dtype=float), options,
                         grids=[dense_grid(problem)] * len(problem.grids))
    except (ValueError, ArithmeticError) as error:
        raise ResultFileError(f"the parameters of this result give no half step ({error}): the file was edited?") \
            from error
    return float(step.cost)
