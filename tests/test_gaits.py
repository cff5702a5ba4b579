"""Gaits 1-6: parametrization counts, and the reference results re-checked from their files alone."""

import inspect
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from biped_gaits import InvalidInput, UnknownGait
from biped_gaits.motion.gaits import half_step, half_step_model, layout
from biped_gaits.motion.polynomials import cubic, quartic
from biped_gaits.options import GaitOptions
from biped_gaits.robot.paper_robots import HEADLINE_SPEEDS
from biped_gaits.solve.optimize import optimize
from biped_gaits.solve.problem import GaitProblem
from biped_gaits.solve.result import GaitResult
from tests.recheck import PERIODICITY_TOLERANCE, assert_rechecked

DATA = Path(__file__).parent / "data"
REFERENCE = HEADLINE_SPEEDS


@pytest.mark.parametrize(("gait", "count"), [(1, 17), (2, 14), (3, 28), (4, 32), (5, 29), (6, 43)])
def test_parameter_counts_are_those_of_table_2(table3, gait, count):
    assert layout(table3, gait, GaitOptions()).size == count


def test_the_half_step_model_is_built_once_per_robot_gait_and_options(table3):
    options, stretched = GaitOptions(), GaitOptions(joint_ranges=(("knee", 0.0, None),))
    model = half_step_model(table3, 6, options)
    assert half_step_model(table3, 6, GaitOptions()) is model
    assert half_step_model(table3, 5, options) is not model
    lower = half_step_model(table3, 6, stretched).plan.lower  # the knees' lower ends at 0
    assert (lower <= model.plan.lower).all() and (lower < model.plan.lower).any()
    with pytest.raises(ValueError, match="read-only"):
        model.chart_selectors[0, 0] = 1.0


def test_polynomials_meet_their_boundary_conditions():
    tau = np.array([0.0, 0.5, 1.0])
    basis = quartic(tau)
    data = np.array([1.0, 2.0, 3.0, 4.0, 5.0])  # y(0), y'(0), y(1/2), y(1), y'(1)
    assert basis.values @ data == pytest.approx([1.0, 3.0, 4.0])
    assert (basis.first @ data)[[0, 2]] == pytest.approx([2.0, 5.0])
    basis = cubic(tau)
    assert basis.values @ [1.0, 0.0, 2.0, 0.0] == pytest.approx([1.0, 1.5, 2.0])


@pytest.mark.parametrize("gait", [1, 2, 3, 4, 5, 6])
def test_half_step_is_periodic_by_construction(table3, gait):
    problem = GaitProblem(table3, gait, REFERENCE[gait])
    step = half_step(table3, gait, problem.parameters(problem.initial_guess()), problem.options)
    q_start, v_start = step.phases[0].q[0], step.phases[0].v[0]
    assert np.abs(table3.exchange(step.phases[-1].q[-1], step.step) - q_start).max() <= PERIODICITY_TOLERANCE
    assert np.abs(table3.exchange(step.transitions[-1].v_plus) - v_start).max() <= PERIODICITY_TOLERANCE


@pytest.mark.parametrize("gait", [1, 2, 3, 4, 5, 6])
def test_reference_result_rechecked_from_its_file(gait):
    check = assert_rechecked(DATA / f"table3_gait{gait}_{REFERENCE[gait]:g}.json", REFERENCE[gait])
    print(f"gait {gait}: largest violation between grid points {check.violations}")


def test_bad_inputs_raise_specific_errors(table3):
    with pytest.raises(UnknownGait, match="1 to 6"):
        optimize(table3, 7, 0.5)
    for speed in (float("nan"), -0.3, 0.0):
        with pytest.raises(InvalidInput, match="speed"):
            optimize(table3, 1, speed)


def test_cli_rejects_nan_speed_without_writing(tmp_path):
    out = tmp_path / "r.json"
    run = subprocess.run([sys.executable, "-m", "biped_gaits.cli", "optimize", "--speed", "nan", "--out", str(out)],
                         capture_output=True, text=True)
    assert run.returncode == 2 and "speed" in run.stderr and "Traceback" not in run.stderr
    assert not out.exists()


def test_unreachable_speed_ends_infeasible_with_a_message_and_a_non_zero_exit(tmp_path):
    out = tmp_path / "fast.json"
    run = subprocess.run([sys.executable, "-m", "biped_gaits.cli", "optimize", "--gait", "1", "--speed", "4",
                          "--grid", "8", "--samples", "5", "--out", str(out)], capture_output=True, text=True)
    assert run.returncode == 1
    assert "cannot walk at 4 m/s" in run.stderr and "Traceback" not in run.stderr
    result = GaitResult.load(out)
    assert result.status == "infeasible" and "cannot walk at 4 m/s" in result.message
    assert result.max_violation > 1e-3


def test_a_toe_rotation_without_time_law_is_not_regular(table3):
    """Near gait 4's kinematic start the toe rotation asks for more than the momentum allows (σ² < 0): ṡ is held
    at a floor there, and a stationary point of the violation is then no proof of infeasibility."""
    problem = GaitProblem(table3, 4, 1.2)
    step = problem.evaluate(problem.initial_guess() * 0.9 + 0.01)
    assert not step.regular and step.phases[1].duration > 100.0
    reference = GaitResult.load(DATA / "table3_gait4_1.2.json")
    assert problem.evaluate(problem.scaled(np.array(reference.parameters))).regular


def test_a_start_without_time_law_fails_honestly_and_still_saves(tmp_path, monkeypatch):
    """Gait 4 at 0.3 m/s from the kinematic guess of the default step (its step not lengthened): the toe rotation
    has no time law there (torques ~1e24 N m), no QP can be solved; the result says so, is not called infeasible,
    and is a valid JSON file (no KKT error)."""
    monkeypatch.setattr("biped_gaits.solve.problem.MAX_GUESS_STEP", 0.0)
    result = optimize("table3", 4, 0.3, output_samples=5, starts=["kinematic"])
    assert result.status == "failed" and "no time law" in result.message
    assert result.solver["kkt_error"] is None
    assert GaitResult.load(result.save(tmp_path / "r.json")).status == "failed"


def test_gait_1_at_1_1_m_s_from_the_kinematic_start():
    """An elastic QP there made SciPy's NNLS stop at a non-optimal point (the QP "failed" at the first iteration)."""
    result = optimize("table3", 1, 1.1, output_samples=5)
    assert result.status == "optimal" and result.max_violation <= 1e-6


def test_output_samples_and_the_grid_are_named_apart():
    """``optimize(output_samples=)`` writes the result's samples; the constraint grid is ``GaitOptions.samples``
    (``--grid``); no retry flag is public (the retry from a feasible point is inside one start's attempt)."""
    parameters = inspect.signature(optimize).parameters
    assert "output_samples" in parameters and "samples" not in parameters
    assert [name for name in parameters if "retr" in name] == []
