"""Pinocchio-based derivatives against central finite differences of the quantities they differentiate."""

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from biped_gaits.motion import charts, contact, derivatives, dynamics
from biped_gaits.motion.gaits import half_step
from biped_gaits.motion.phases import double_support, flat_foot, toe_rotation
from biped_gaits.motion.quadrature import PhaseGrid, simpson_weights
from biped_gaits.options import GaitOptions
from biped_gaits.robot.biped import load_robot
from biped_gaits.robot.paper_robots import HEADLINE_SPEEDS
from biped_gaits.solve.problem import GaitProblem
from biped_gaits.solve.result import GaitResult

pytestmark = pytest.mark.usefixtures("both_evaluations")  # the finite differences hold for both

ROBOT = load_robot("table3")
DATA = Path(__file__).parent / "data"
STEP = 1e-6


def central(function, x):
    """Central differences (m, n) of ``function`` at ``x``."""
    return np.column_stack([(function(x + STEP * e) - function(x - STEP * e)) / (2 * STEP) for e in np.eye(len(x))])


def random_state(seed):
    rng = np.random.default_rng(seed)
    q = ROBOT.neutral() + 0.4 * rng.standard_normal(9)
    return q, rng.standard_normal(9), rng.standard_normal(9)


def frame_motion(q, v, a, frame):
    pin.forwardKinematics(ROBOT.model, ROBOT.data, q, v, a)
    pin.updateFramePlacements(ROBOT.model, ROBOT.data)
    velocity = pin.getFrameVelocity(ROBOT.model, ROBOT.data, frame, contact.LWA).vector[contact.PLANAR_ROWS]
    acceleration = pin.getFrameClassicalAcceleration(ROBOT.model, ROBOT.data, frame, contact.LWA)
    return velocity, acceleration.vector[contact.PLANAR_ROWS]


@pytest.mark.parametrize("seed", range(3))
@pytest.mark.parametrize("frame_of", ["toe_frame", "heel_frame", "foot_frame"])
def test_point_motion_matches_differences_of_pinocchio_frame_motion(seed, frame_of):
    q, v, a = random_state(seed)
    frame = getattr(ROBOT.legs["right"], frame_of)
    (record,) = derivatives.record_motion(ROBOT, q, v, a, [frame]).frames
    motion = derivatives.PointMotion(record)
    velocity, acceleration = frame_motion(q, v, a, frame)
    np.testing.assert_allclose(motion.velocity, velocity, atol=1e-12)
    np.testing.assert_allclose(motion.acceleration, acceleration, atol=1e-11)
    np.testing.assert_allclose(motion.velocity_q, central(lambda x: frame_motion(x, v, a, frame)[0], q), atol=1e-7)
    np.testing.assert_allclose(motion.jacobian, central(lambda x: frame_motion(q, x, a, frame)[0], v), atol=1e-7)
    np.testing.assert_allclose(motion.acceleration_q, central(lambda x: frame_motion(x, v, a, frame)[1], q), atol=1e-6)
    np.testing.assert_allclose(motion.acceleration_v, central(lambda x: frame_motion(q, x, a, frame)[1], v), atol=1e-6)


@pytest.mark.parametrize("seed", range(3))
def test_force_hessian_is_the_derivative_of_the_generalized_force(seed):
    q, _, _ = random_state(seed)
    frame, force = ROBOT.legs["left"].heel_frame, np.array([30.0, 400.0])

    def generalized_force(x):
        contact.update_kinematics(ROBOT, x)
        return contact.frame_jacobian(ROBOT, frame)[:2].T @ force

    chain = derivatives.record_motion(ROBOT, q, np.zeros(9), frames=[frame]).frames[0].chain
    np.testing.assert_allclose(derivatives.force_hessian(ROBOT, frame, chain, force), central(generalized_force, q),
                               atol=1e-6)


def test_rnea_derivatives_are_right_on_the_planar_base():
    """The base is three simple joints: Pinocchio's derivatives are wrong for a configuration-dependent composite."""
    q, v, a = random_state(4)
    dq = np.eye(9)
    record = derivatives.record_motion(ROBOT, q, v, a, dynamics=True).dynamics
    tangent = derivatives.inverse_dynamics_tangent(record, dq, 0 * dq, 0 * dq)
    np.testing.assert_allclose(tangent, central(lambda x: dynamics.inverse_dynamics(ROBOT, x, v, a), q), atol=1e-5)
    w = np.arange(9.0)
    np.testing.assert_allclose(derivatives.mass_product_q(ROBOT, q, w),
                               central(lambda x: dynamics.mass_matrix(ROBOT, x) @ w, q), atol=1e-5)


def stance_state(joints, rates, accelerations):
    """Flat stance foot: the constrained state from the joints and their rates and accelerations (18,) stacked."""
    held = [contact.flat_contact(ROBOT, "left")]
    q = charts.stance_configuration(ROBOT, "left", 0.0, joints, ROBOT.legs["left"].toe_length)
    motion = charts.held_motion(ROBOT, held, np.eye(9)[3:], q[None], rates[None], accelerations[None])
    return q, motion.v[0], motion.a[0]


def test_constrained_tangents_match_differences_of_the_flat_stance_chart():
    rng = np.random.default_rng(5)
    x = np.concatenate([0.3 * rng.standard_normal(6) + [0.2, 0.4, -0.3, -0.3, 0.5, 0.1], rng.standard_normal(12)])
    q, v, a = stance_state(x[:6], x[6:12], x[12:])
    held = derivatives.HeldContacts.at(ROBOT, [contact.flat_contact(ROBOT, "left")], q, v, a)
    seed = np.eye(18)
    dq, dv, da = derivatives.constrained_tangents(held, np.eye(9)[3:], seed[:6], seed[6:12], seed[12:])
    for tangent, index in ((dq, 0), (dv, 1), (da, 2)):
        np.testing.assert_allclose(tangent, central(lambda y, i=index: stance_state(y[:6], y[6:12], y[12:])[i], x),
                                   atol=1e-6)


def flat_foot_inputs():
    """A flat-foot phase's inputs (31,) at gait 1's kinematic start: start joints and rates, middle, end, T."""
    problem = GaitProblem(ROBOT, 1, 0.5)
    x = problem.parameters(problem.initial_guess())
    phase = half_step(ROBOT, 1, x, problem.options).phases[0]
    middle = problem.layout.unpack(x)["middle"]
    return np.concatenate([phase.q[0][3:], phase.v[0][3:], middle, phase.q[-1][3:], phase.v[-1][3:],
                           [phase.duration]]), problem.options


def sampled_flat_foot(x, options, tangents=None):
    start = np.concatenate([np.zeros(3), x[:6]]), np.concatenate([np.zeros(3), x[6:12]])
    grid = np.linspace(0.0, 1.0, 7)
    return flat_foot(ROBOT, "left", start, x[12:18], (x[18:24], x[24:30]), x[30], grid, simpson_weights(7), 0.1,
                     options, tangents)


def test_flat_foot_jacobians_match_central_differences():
    x, options = flat_foot_inputs()
    seed = np.eye(len(x))
    pad = np.zeros((3, len(x)))
    tangents = {"start_q": np.vstack([pad, seed[:6]]), "start_v": np.vstack([pad, seed[6:12]]),
                "middle": seed[12:18], "end_q": seed[18:24], "end_v": seed[24:30], "duration": seed[30],
                "t0": np.zeros(len(x))}
    assert_phase_jacobians(lambda y: sampled_flat_foot(y, options), x, sampled_flat_foot(x, options, tangents),
                           atol=1e-6, final_atol=1e-6)


REFERENCES = HEADLINE_SPEEDS
"""The reference cases of tests/data (table3)."""


def near_reference(gait, options=None):
    """The problem, a point 0.01 (scaled) off the reference optimum, and the 7-sample half step there with tangents."""
    problem = GaitProblem(ROBOT, gait, REFERENCES[gait], options)
    reference = GaitResult.load(DATA / f"table3_gait{gait}_{REFERENCES[gait]:g}.json")
    x = problem.parameters(np.clip(problem.scaled(np.array(reference.parameters)) + 0.01, -1.0, 1.0))
    return problem, x, half_step(ROBOT, gait, x, problem.options, samples=7, tangents=np.eye(len(x)))


@pytest.mark.parametrize(("gait", "profile"), [(g, "position") for g in sorted(REFERENCES)] + [(2, "time"),
                                                                                              (6, "time")])
def test_half_step_jacobians_match_central_differences(gait, profile):
    """At a point near the reference optimum (every existence condition of the toe rotation holds), with the
    clearance along the ground (the default) and in time."""
    problem, x, step = near_reference(gait, GaitOptions(clearance_profile=profile))

    def values(y):
        other = half_step(ROBOT, gait, y, problem.options, samples=7)
        return np.concatenate([[other.cost, other.duration], other.inequalities()])

    expected = central(values, x)
    np.testing.assert_allclose(step.cost_gradient(), expected[0], rtol=1e-6, atol=1e-6 * abs(step.cost))
    np.testing.assert_allclose(step.duration_gradient(), expected[1], atol=1e-8)
    jacobian = step.inequality_jacobian()
    names = step.inequality_names()
    # Relative to each row's size: where a constraint is far from feasible (a ZMP 20 sole lengths out, a normal
    # force near 0) its derivatives reach 1e4 and central differences are good to ~1e-7 of that only.
    worst = np.abs(jacobian - expected[2:]).max(axis=1) / (1.0 + np.abs(expected[2:]).max(axis=1))
    assert worst.max() < 1e-6, names[int(worst.argmax())]


def test_half_step_jacobians_cover_the_rows_a_refinement_adds():
    """Gait 6 (all three kinds of phase) with instants between the 7 nodes of each phase (``refinement``)."""
    problem, x, _ = near_reference(6)
    grids = [PhaseGrid.build(7, np.array(instants)) for instants in ([0.03, 0.41], [0.5, 0.97], [0.2])]
    step = half_step(ROBOT, 6, x, problem.options, tangents=np.eye(len(x)), grids=grids)
    base = half_step(ROBOT, 6, x, problem.options, samples=7)
    assert len(step.inequalities()) > len(base.inequalities()) and np.isclose(step.cost, base.cost, rtol=1e-14)

    def values(y):
        other = half_step(ROBOT, 6, y, problem.options, grids=grids)
        return np.concatenate([[other.cost, other.duration], other.inequalities()])

    expected = central(values, x)
    np.testing.assert_allclose(step.cost_gradient(), expected[0], rtol=1e-6, atol=1e-6 * abs(step.cost))
    worst = np.abs(step.inequality_jacobian() - expected[2:]).max(axis=1) / (1.0 + np.abs(expected[2:]).max(axis=1))
    assert worst.max() < 1e-6, step.inequality_names()[int(worst.argmax())]


@pytest.mark.parametrize("gait", [1, 4, 6])
def test_gauss_newton_matrix_is_built_from_the_derivatives_of_the_torque_residuals(gait):
    """``cost_gauss_newton`` = 2 RᵀR with R the central-difference Jacobian of ``r_i = sqrt(w_i / d) τ_i``."""
    problem, x, step = near_reference(gait)

    def residuals(y):
        other = half_step(ROBOT, gait, y, problem.options, samples=7)
        return np.concatenate([(np.sqrt(p.weights / other.step)[:, None] * p.tau).ravel() for p in other.phases])

    assert np.isclose(residuals(x) @ residuals(x), step.cost, rtol=1e-12)
    jacobian = central(residuals, x)
    expected = 2.0 * jacobian.T @ jacobian
    np.testing.assert_allclose(step.cost_gauss_newton(), expected, rtol=1e-5, atol=1e-6 * np.abs(expected).max())


def test_momentum_tangents_match_differences_of_the_momentum_about_a_point():
    q, v, a = random_state(6)
    point = np.array([0.1, 0.0])
    x = np.concatenate([q, v, a])

    def values(y):
        return np.array([dynamics.angular_momentum_about(ROBOT, point, y[:9], y[9:18]),
                         dynamics.angular_momentum_rate_about(ROBOT, point, y[:9], y[9:18], y[18:]),
                         dynamics.gravity_moment_about(ROBOT, point, y[:9])])

    seed = np.eye(27)
    record = derivatives.record_motion(ROBOT, q, v, a, momentum_point=point).momentum
    tangents = derivatives.momentum_tangents(ROBOT, record, seed[:9], seed[9:18], seed[18:])
    np.testing.assert_allclose(np.vstack(tangents), central(values, x), atol=1e-6)


def assert_phase_jacobians(sample, x, motion, atol=2e-6, final_atol=1e-5):
    """Every constraint, the effort, the duration, the final state, the times and the swing points of a phase
    against central differences."""
    assert motion.jacobians is not None
    for name, jacobian in motion.jacobians.constraints.items():
        expected = central(lambda y, key=name: np.ravel(sample(y).constraints[key]), x)
        np.testing.assert_allclose(jacobian.reshape(-1, len(x)), expected, atol=atol, err_msg=name)
    effort = central(lambda y: np.array([sample(y).effort]), x)[0]
    np.testing.assert_allclose(motion.jacobians.effort, effort, rtol=1e-6, atol=1e-6 * abs(motion.effort))
    np.testing.assert_allclose(motion.jacobians.duration, central(lambda y: np.array([sample(y).duration]), x)[0],
                               atol=1e-8)
    final = central(lambda y: np.concatenate(sample(y).final_state()), x)
    np.testing.assert_allclose(np.vstack([motion.jacobians.final_q, motion.jacobians.final_v]), final,
                               atol=final_atol)
    np.testing.assert_allclose(motion.jacobians.times, central(lambda y: sample(y).t, x), atol=1e-8)
    if motion.swing_points is not None:
        points = central(lambda y: np.ravel(sample(y).swing_points), x)
        np.testing.assert_allclose(motion.jacobians.swing_points.reshape(-1, len(x)), points, atol=atol)


@pytest.mark.parametrize("grid", [PhaseGrid.even(7), PhaseGrid.build(7, np.array([0.08, 0.5, 0.93]))],
                         ids=["nodes", "nodes and instants between them"])
def test_toe_rotation_jacobians_match_central_differences(grid):
    """On the nodes, and with instants between them where the time law is read from the nodes' splines."""
    problem = GaitProblem(ROBOT, 4, 1.2)
    x0 = problem.parameters(problem.initial_guess())
    step = half_step(ROBOT, 4, x0, problem.options)
    toe = step.phases[1]
    p = problem.layout.unpack(x0)
    selectors = charts.joint_selectors(ROBOT, "left")
    x = np.concatenate([toe.q[0], toe.v[0], selectors @ toe.q[-1], p["touchdown_rates"],
                        np.exp(p["log_initial_rate"]), [0.2]])

    def sample(y, tangents=None):
        return toe_rotation(ROBOT, "left", (y[:9], y[9:18]), (y[18:25], y[25:32]), y[32], grid, y[33],
                            problem.options, tangents)[0]

    seed = np.eye(len(x))
    tangents = {"start_q": seed[:9], "start_v": seed[9:18], "end_path": seed[18:25], "end_slope": seed[25:32],
                "initial_rate": seed[32], "t0": seed[33]}
    assert_phase_jacobians(sample, x, sample(x, tangents))


def test_double_support_jacobians_match_central_differences():
    problem = GaitProblem(ROBOT, 3, 0.7)
    x0 = problem.parameters(problem.initial_guess())
    phase = half_step(ROBOT, 3, x0, problem.options).phases[1]
    p = problem.layout.unpack(x0)
    end_chart = np.concatenate([p["ds_final"][:1], [0.0], p["ds_final"][1:]])
    end_rates = np.concatenate([p["ds_final_rates"][:1], [0.0], p["ds_final_rates"][1:]]) + 0.1
    x = np.concatenate([phase.q[0], phase.v[0], end_chart, end_rates, p["ds_duration"], p["front_force"] + [5, -3, 8],
                        p["step"]])
    grid = np.linspace(0.0, 1.0, 7)

    def sample(y, tangents=None):
        f0, fm, f1 = y[29:32]
        duration = y[28]
        coefficients = np.array([f0, (-3 * f0 + 4 * fm - f1) / duration, (2 * f0 - 4 * fm + 2 * f1) / duration**2])
        return double_support(ROBOT, "left", y[32], (y[:9], y[9:18]), (y[18:23], y[23:28]), duration, coefficients,
                              grid, simpson_weights(7), 0.3, problem.options, tangents)

    seed = np.eye(len(x))
    tangents = {"start_q": seed[:9], "start_v": seed[9:18], "end_chart": seed[18:23], "end_rates": seed[23:28],
                "duration": seed[28], "front_force": seed[29:32], "step": seed[32], "t0": np.zeros(len(x))}
    assert_phase_jacobians(sample, x, sample(x, tangents))
