"""Re-check a result file with nothing but the robot's URDF and the file (DESIGN.md section 4).

Independent of how the gait was computed: the equations of motion at every sample with the stated contact
forces, the contact points fixed, the limits and contact conditions on the samples, the periodicity after
exchanging the legs, and the cost from a quadrature of the stated torques.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
from scipy.integrate import simpson

from . import contact, dynamics
from .biped import Biped, load_robot
from .options import GaitOptions
from .result import GaitResult

PHYSICS_TOLERANCES = {
    "equations_of_motion": 1e-8, "contact_velocity": 1e-10, "periodicity_q": 1e-8, "periodicity_v": 1e-8,
    "under_actuation": 1e-8, "toe_centre_of_pressure": 1e-10, "cost_relative_error": 1e-2,
}
"""Largest error of each physical figure of a consistent result, in the units of ``Check``. The first six are
roundoff (observed 1e-13 or less); the cost is the file's quadrature of its own samples against the reported
200-sample criterion (observed 3e-3 with 50 samples per phase, 2e-8 with 210)."""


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
    violations: dict[str, float] = field(default_factory=dict)
    """Largest violation per constraint on the samples, in the units of ``constraints``."""

    def failures(self) -> dict[str, float]:
        """The physical figures above their ``PHYSICS_TOLERANCES``, with their values."""
        return {name: getattr(self, name) for name, tolerance in PHYSICS_TOLERANCES.items()
                if not getattr(self, name) <= tolerance}


def _frame_of_body(robot: Biped, body: str) -> int:
    leg = next(leg for leg in robot.legs.values() if robot.model.frames[leg.foot_frame].name == body)
    return leg.toe_frame


def check_result(result: GaitResult, robot: Biped | None = None, options: GaitOptions | None = None) -> Check:
    """Re-check ``result``; ``robot`` defaults to the one the file names."""
    options = options or result.gait_options()
    robot = (robot or load_robot(result.robot["urdf"] or result.robot["name"])).with_joint_ranges(options.joint_ranges)
    check = Check()
    scale = float(robot.torque_limit.max())
    effort = 0.0

    def worst(name: str, values: np.ndarray) -> None:
        check.violations[name] = max(check.violations.get(name, -np.inf), float(np.max(values)))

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
        worst("torque", np.abs(tau) / robot.torque_limit - 1.0)
        worst("joint_velocity", np.abs(v[:, 3:]) / robot.velocity_limit - 1.0)
        worst("joint_range", np.maximum(q[:, 3:] - robot.upper, robot.lower - q[:, 3:]) / (robot.upper - robot.lower))
        weight = robot.mass * robot.gravity
        for c in phase["contacts"]:
            force = np.asarray(c["force"])
            worst("normal_force", (options.min_normal_force - force[:, 1]) / weight)
            worst("friction", (np.abs(force[:, 0]) - robot.friction * force[:, 1]) / weight)
        if phase["kind"] == "flat_foot":
            leg = robot.legs[phase["stance_leg"]]
            cop = np.asarray(phase["contacts"][0]["point"])[:, 0]
            length = leg.toe_length + leg.heel_length
            worst("zmp", np.maximum(cop - leg.toe_length, -leg.heel_length - cop) / length)
        if phase["kind"] != "double_support":
            for k in range(len(t)):
                points = swing_points(q[k])
                coordinate = np.full(2, t[k]) if options.clearance_profile == "time" else points[:, 0]
                span = window[1] - window[0]
                fraction = np.clip((coordinate - window[0]) / np.where(span > 0, span, np.inf), 0.0, 1.0)
                floor = options.clearance * np.sin(np.pi * fraction)
                worst("clearance", (floor - points[:, 1]) / options.clearance)
    check.cost_relative_error = abs(effort / result.step_length - result.cost) / result.cost
    first = result.phase_arrays(0)
    last = result.phase_arrays(len(result.phases) - 1)
    v_plus = np.asarray(result.transitions[-1]["v_plus"])
    check.periodicity_q = float(np.abs(robot.exchange(last["q"][-1], result.step_length) - first["q"][0]).max())
    check.periodicity_v = float(np.abs(robot.exchange(v_plus) - first["v"][0]).max())
    return check
