"""Contact dynamics against an independent toe-rooted chain, finite differences and conservation laws."""

import numpy as np
import pinocchio as pin
import pytest

from biped_gaits import load_robot
from biped_gaits.motion import charts, contact, dynamics
from biped_gaits.robot.paper_robots import PAPER_ROBOTS
from tests.toe_chain import ToeChain

pytestmark = pytest.mark.usefixtures("both_evaluations")  # the finite differences hold for both

MODEL_TOLERANCE = 1e-9
"""Relative agreement of two exact formulations of the same model (rounding only)."""
FIXED_TOLERANCE = 1e-10
"""Velocity (m/s) and acceleration (m/s²) of a held contact point."""
FD_STEP = 1e-6
FD_TOLERANCE = 1e-7

# Chain order [θ0, ankle1, knee1, hip1, hip2, knee2, ankle2] from our [θ0, lhip, lknee, lankle, rhip, rknee, rankle].
CHAIN_FROM_OURS = [0, 3, 2, 1, 4, 5, 6]


def random_stance(robot, rng, foot_pitch=None):
    """A left-stance configuration and constrained velocity/acceleration about the left toe."""
    joints = rng.uniform([-0.4, 0.1, -0.3, -0.4, 0.1, -0.3], [0.4, 1.2, 0.3, 0.4, 1.2, 0.3])
    pitch = rng.uniform(0.0, 0.4) if foot_pitch is None else foot_pitch
    q = charts.stance_configuration(robot, "left", pitch, joints, toe_x=0.12)
    rates = rng.normal(size=7)
    accelerations = rng.normal(size=7) * 3
    if foot_pitch == 0.0:
        rates[0] = accelerations[0] = 0.0
    held = [contact.point_contact(robot, "left", "toe")]
    selectors = charts.joint_selectors(robot, "left")
    contact.update_kinematics(robot, q)
    v = charts.constrained_velocity(robot, held, selectors, rates)
    contact.update_kinematics(robot, q, v)
    a = charts.constrained_acceleration(robot, held, selectors, accelerations)
    chain_q = np.concatenate([[pitch], joints])[CHAIN_FROM_OURS]
    return q, v, a, chain_q, rates[CHAIN_FROM_OURS], accelerations[CHAIN_FROM_OURS]


@pytest.mark.parametrize("name", ["table3", "phema", "rabbit"])
def test_total_mass(name):
    expected = {"table3": 56.0, "phema": 40.74, "rabbit": 39.0}[name]
    assert load_robot(name).mass == pytest.approx(expected, abs=1e-12)


def toe_basis(robot, q):
    """(9, 7) map from the rates of the chain's coordinates (our order) to v, the left toe held."""
    held = [contact.point_contact(robot, "left", "toe")]
    contact.update_kinematics(robot, q)
    return np.column_stack([charts.constrained_velocity(robot, held, charts.joint_selectors(robot, "left"), e)
                            for e in np.eye(7)])


@pytest.mark.parametrize("name", ["table3", "rabbit"])
def test_inertia_matrix_and_nonlinear_terms_match_toe_rooted_chain(name, rng):
    """M_r = Tᵀ M T and M_r q̈_r + h_r = Tᵀ (M a + h) for any motion holding the toe (eq. (2))."""
    robot, chain = load_robot(name), ToeChain(PAPER_ROBOTS[name])
    for _ in range(5):
        q, v, a, cq, cdq, cddq = random_stance(robot, rng)
        basis = toe_basis(robot, q)
        ours = (basis.T @ dynamics.mass_matrix(robot, q) @ basis)[np.ix_(CHAIN_FROM_OURS, CHAIN_FROM_OURS)]
        expected = chain.mass_matrix(cq)
        assert np.abs(ours - expected).max() <= MODEL_TOLERANCE * np.abs(expected).max()
        forces = (basis.T @ dynamics.inverse_dynamics(robot, q, v, a))[CHAIN_FROM_OURS]
        expected = chain.generalized_forces(cq, cdq, cddq)
        assert np.abs(forces - expected).max() <= MODEL_TOLERANCE * np.abs(expected).max()


@pytest.mark.parametrize("name", ["table3", "rabbit"])
def test_toe_rotation_torques_match_toe_rooted_chain(name, rng):
    """For a motion that satisfies the under-actuated row (11), the torques agree and the row balances."""
    robot, chain = load_robot(name), ToeChain(PAPER_ROBOTS[name])
    for _ in range(5):
        q, v, a, cq, cdq, cddq = random_stance(robot, rng)
        basis = toe_basis(robot, q)
        contact.update_kinematics(robot, q)
        residual = dynamics.toe_dynamics(robot, "left", q, v, a).residual
        unit = dynamics.toe_dynamics(robot, "left", q, v, a + basis[:, 0]).residual - residual
        a = a - basis[:, 0] * residual / unit  # the foot's angular acceleration the dynamics impose
        cddq[0] -= residual / unit
        expected = chain.generalized_forces(cq, cdq, cddq)
        result = dynamics.toe_dynamics(robot, "left", q, v, a)
        scale = np.abs(expected).max()
        assert abs(result.residual) <= MODEL_TOLERANCE * scale and abs(expected[0]) <= MODEL_TOLERANCE * scale
        assert np.abs(result.tau - expected[[3, 2, 1, 4, 5, 6]]).max() <= MODEL_TOLERANCE * scale


def test_angular_momentum_about_toe_is_first_row_of_toe_rooted_inertia(table3, rng):
    chain = ToeChain(PAPER_ROBOTS["table3"])
    q, v, _, cq, cdq, _ = random_stance(table3, rng)
    contact.update_kinematics(table3, q)
    toe = contact.frame_position(table3, table3.legs["left"].toe_frame)
    sigma = dynamics.angular_momentum_about(table3, toe, q, v)
    assert sigma == pytest.approx(chain.mass_matrix(cq)[0] @ cdq, rel=MODEL_TOLERANCE)


def test_flat_foot_torques_and_zmp_match_toe_rooted_chain(table3, rng):
    chain = ToeChain(PAPER_ROBOTS["table3"])
    q, v, a, cq, cdq, cddq = random_stance(table3, rng, foot_pitch=0.0)
    expected = chain.generalized_forces(cq, cdq, cddq)
    contact.update_kinematics(table3, q)
    result = dynamics.flat_foot_dynamics(table3, "left", q, v, a)
    assert np.abs(result.tau - expected[[3, 2, 1, 4, 5, 6]]).max() <= MODEL_TOLERANCE * np.abs(expected).max()
    # The ground's moment about the toe is the chain's generalized force on θ0: -(x_cop - x_toe) fz = Q0.
    assert -(result.cop - 0.12) * result.force[1] == pytest.approx(expected[0], rel=MODEL_TOLERANCE)


def test_armature_enters_the_inertia_matrix_exactly(rabbit, rng):
    q = rabbit.neutral()
    q[3:] = rng.uniform(-0.5, 0.5, 6)
    with_rotors = dynamics.mass_matrix(rabbit, q)
    bare = load_robot("rabbit")
    bare.model.armature = np.zeros(9)
    difference = with_rotors - dynamics.mass_matrix(bare, q)
    expected = np.diag(np.concatenate([np.zeros(3), [0.83, 0.83, 0.0, 0.83, 0.83, 0.0]]))
    assert np.abs(difference - expected).max() <= 1e-12


def random_double_contact(robot, rng):
    chart = np.array([rng.uniform(0, 0.3), rng.uniform(-0.3, 0), rng.uniform(0, 0.6), rng.uniform(0, 0.6),
                      rng.uniform(-0.1, 0.3)])
    step = rng.uniform(0.3, 0.6)
    q, margin = charts.double_contact_configuration(robot, "left", step, chart)
    assert margin > 0
    held = [contact.point_contact(robot, "left", "toe"), contact.point_contact(robot, "right", "heel")]
    selectors = charts.coordinate_selectors(robot, "left")
    contact.update_kinematics(robot, q)
    v = charts.constrained_velocity(robot, held, selectors, rng.normal(size=5))
    contact.update_kinematics(robot, q, v)
    a = charts.constrained_acceleration(robot, held, selectors, rng.normal(size=5) * 3)
    return q, v, a, step, chart, held


def test_double_contact_chart_holds_the_contacts(table3, rng):
    for _ in range(10):
        q, v, a, step, chart, held = random_double_contact(table3, rng)
        contact.update_kinematics(table3, q, v)
        legs = table3.legs
        assert np.allclose(contact.frame_position(table3, legs["left"].toe_frame), [0.12, 0.0], atol=1e-12)
        assert np.allclose(contact.frame_position(table3, legs["right"].heel_frame), [step - 0.09, 0.0], atol=1e-12)
        assert contact.frame_pitch(table3, legs["left"].foot_frame) == pytest.approx(chart[0], abs=1e-12)
        assert contact.frame_pitch(table3, legs["right"].foot_frame) == pytest.approx(chart[1], abs=1e-12)
        assert q[legs["left"].knee] == pytest.approx(chart[2]) and q[2] == pytest.approx(chart[4])
        pin.forwardKinematics(table3.model, table3.data, q, v, a)
        for c in held:
            velocity = pin.getFrameVelocity(table3.model, table3.data, c.frame, contact.LWA).linear
            acceleration = pin.getFrameClassicalAcceleration(table3.model, table3.data, c.frame, contact.LWA).linear
            assert np.abs(velocity).max() <= FIXED_TOLERANCE
            assert np.abs(acceleration).max() <= FIXED_TOLERANCE


def test_double_support_forces_satisfy_the_equations_of_motion(table3, rng):
    q, v, a, _, _, held = random_double_contact(table3, rng)
    contact.update_kinematics(table3, q)
    result = dynamics.double_support_dynamics(table3, "left", q, v, a, front_fx=37.0)
    forces = np.concatenate([result.back_force, result.front_force])
    residual = (dynamics.inverse_dynamics(table3, q, v, a) - np.concatenate([np.zeros(3), result.tau])
                - contact.constraint_jacobian(table3, held).T @ forces)
    assert np.abs(residual).max() <= 1e-10 * np.abs(result.tau).max()
    assert result.front_force[0] == 37.0
    # Global balance (16): the two reactions carry the weight and the mass centre's acceleration.
    pin.centerOfMass(table3.model, table3.data, q, v, a)
    com_acceleration = table3.data.acom[0][[0, 2]]
    expected = table3.mass * (com_acceleration + np.array([0.0, table3.gravity]))
    assert np.allclose(result.back_force + result.front_force, expected, rtol=1e-10)


def landing_state(robot, rng):
    q, _ = charts.double_contact_configuration(robot, "left", 0.45, np.array([0.15, -0.2, 0.2, 0.0, 0.05]))
    v_minus = np.zeros(9)
    v_minus[3:] = rng.normal(size=6)
    contact.update_kinematics(robot, q)
    held = [contact.point_contact(robot, "left", "toe")]
    return q, charts.constrained_velocity(robot, held, charts.joint_selectors(robot, "left"),
                                          np.concatenate([[0.3], v_minus[3:]]))


@pytest.mark.parametrize("name", ["table3", "rabbit"])
def test_heel_impact_conserves_angular_momentum_about_the_heel(name, rng):
    robot = load_robot(name)
    q, v_minus = landing_state(robot, rng)
    contact.update_kinematics(robot, q)
    heel = contact.point_contact(robot, "right", "heel")
    result = dynamics.impact(robot, heel, q, v_minus)
    before = dynamics.angular_momentum_about(robot, result.point, q, v_minus)
    after = dynamics.angular_momentum_about(robot, result.point, q, result.v_plus)
    assert after == pytest.approx(before, rel=1e-10)
    assert np.abs(contact.frame_jacobian(robot, heel.frame)[:2] @ result.v_plus).max() <= 1e-12
    # The impulse changes the linear momentum by itself.
    def linear_momentum(velocity):
        pin.centerOfMass(robot.model, robot.data, q, velocity)
        return robot.mass * robot.data.vcom[0][[0, 2]]

    change = linear_momentum(result.v_plus) - linear_momentum(v_minus)
    assert np.allclose(change, result.impulse, rtol=1e-10, atol=1e-10)


def test_flat_impact_conserves_angular_momentum_about_the_impulsive_centre_of_pressure(table3, rng):
    q, _ = charts.double_contact_configuration(table3, "left", 0.45, np.array([0.0, 0.0, 0.2, 0.05, 0.05]))
    contact.update_kinematics(table3, q)
    v_minus = charts.constrained_velocity(
        table3, [contact.flat_contact(table3, "left")], np.eye(9)[3:], rng.normal(size=6))
    landing = contact.flat_contact(table3, "right")
    result = dynamics.impact(table3, landing, q, v_minus)
    before = dynamics.angular_momentum_about(table3, result.point, q, v_minus)
    after = dynamics.angular_momentum_about(table3, result.point, q, result.v_plus)
    assert after == pytest.approx(before, rel=1e-10, abs=1e-10)
    contact.update_kinematics(table3, q)
    assert np.abs(contact.frame_jacobian(table3, landing.frame) @ result.v_plus).max() <= 1e-12


def test_frame_velocities_and_accelerations_match_finite_differences(table3, rng):
    q = table3.neutral() + np.concatenate([[0.1, -0.05, 0.1], rng.uniform(-0.4, 0.4, 6)])
    v, a = rng.normal(size=9), rng.normal(size=9)
    frame = table3.legs["right"].toe_frame

    def position(t):
        pin.framesForwardKinematics(table3.model, table3.data, q + v * t + 0.5 * a * t * t)
        return table3.data.oMf[frame].translation.copy()

    pin.forwardKinematics(table3.model, table3.data, q, v, a)
    velocity = pin.getFrameVelocity(table3.model, table3.data, frame, contact.LWA).linear
    acceleration = pin.getFrameClassicalAcceleration(table3.model, table3.data, frame, contact.LWA).linear
    h = FD_STEP
    assert np.abs((position(h) - position(-h)) / (2 * h) - velocity).max() <= FD_TOLERANCE
    h = 1e-4
    second = (position(h) - 2 * position(0.0) + position(-h)) / h**2
    assert np.abs(second - acceleration).max() <= 1e-5
    contact.update_kinematics(table3, q, v)
    jacobian = contact.frame_jacobian(table3, frame)
    assert np.allclose(jacobian[:2] @ v, velocity[[0, 2]], atol=1e-12)
    assert np.allclose(jacobian[:2] @ a + contact.frame_drift(table3, frame)[:2], acceleration[[0, 2]], atol=1e-10)


def test_the_batched_passes_over_samples_give_each_sample_alone(table3, rng):
    """``held_motion`` and the reactions of a phase's samples agree with one state at a time."""
    held = [contact.point_contact(table3, "left", "toe"), contact.point_contact(table3, "right", "heel")]
    selectors = charts.coordinate_selectors(table3, "left")
    charts_at = np.array([[0.15, -0.2, 0.2, 0.1, 0.05], [0.1, -0.1, 0.3, 0.05, 0.0], [0.2, -0.3, 0.25, 0.2, -0.05]])
    q, _ = charts.double_contact_configuration(table3, "left", 0.45, charts_at)
    rates, accelerations, front_fx = rng.normal(size=(3, 5)), 3 * rng.normal(size=(3, 5)), np.array([20.0, -5.0, 37.0])
    motion = charts.held_motion(table3, held, selectors, q, rates, accelerations)
    rhs = dynamics.inverse_dynamics_at(table3, q, motion.v, motion.a)
    batched = dynamics.double_support_reactions(motion.jacobian, rhs, front_fx)
    for k in range(3):
        single_q, _ = charts.double_contact_configuration(table3, "left", 0.45, charts_at[k])
        np.testing.assert_allclose(q[k], single_q, atol=1e-15)
        contact.update_kinematics(table3, q[k])
        v = charts.constrained_velocity(table3, held, selectors, rates[k])
        contact.update_kinematics(table3, q[k], v)
        a = charts.constrained_acceleration(table3, held, selectors, accelerations[k])
        np.testing.assert_allclose(motion.v[k], v, atol=1e-12)
        np.testing.assert_allclose(motion.a[k], a, atol=1e-10)
        single = dynamics.double_support_dynamics(table3, "left", q[k], v, a, front_fx[k])
        np.testing.assert_allclose(batched.tau[k], single.tau, atol=1e-9)
        np.testing.assert_allclose(batched.back_force[k], single.back_force, atol=1e-9)
        np.testing.assert_allclose(batched.front_force[k], single.front_force, atol=1e-9)
