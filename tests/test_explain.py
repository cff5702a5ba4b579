"""What limits a gait and what each limit costs: the rows' physical limits, the binding set, the sensitivities."""

import json
import re
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import biped_gaits
from biped_gaits.cli import main
from biped_gaits.motion.gaits import half_step
from biped_gaits.motion.limits import KINDS, binding_statement, bound_limits, inequality_rows, limits, with_limit
from biped_gaits.solve.explanations import explain_problem, problem_of, resolve_with_limit
from biped_gaits.solve.result import GaitResult

DATA = Path(__file__).parent / "data"
RELAX = 0.01
"""The limit relaxed by 1 % of its value."""
AGREEMENT = 0.1
"""The re-solved cost change within 10 % of the predicted one (issue 29)."""


@pytest.fixture(scope="module")
def gait1():
    result = GaitResult.load(DATA / "table3_gait1_0.5.json")
    problem, y = problem_of(result)
    return result, problem, y


def test_every_row_and_bound_has_a_known_limit_in_the_order_of_the_inequalities(gait1):
    _, problem, y = gait1
    step = problem.evaluate(y)
    rows = inequality_rows(problem.robot, problem.options, step)
    table = limits(problem.robot, problem.options)
    assert [row.group for row in rows] == step.inequality_names()
    assert [row.index for row in rows] == list(range(len(step.inequalities())))
    some = [5, 700, len(rows) - 1]
    assert inequality_rows(problem.robot, problem.options, step, only=some) == [rows[i] for i in some]
    assert {table[row.limit].kind for row in rows} <= set(KINDS)
    actuators = [row for row in rows if row.group == "phase0.flat_foot.actuators"][:24]
    assert [row.what for row in actuators[:6]] == [f"{name} torque" for name in problem.robot.joint_names]
    assert [row.limit for row in actuators[12:18]] == [f"velocity:{role}" for role in ("hip", "knee", "ankle") * 2]
    bounds = bound_limits(problem.robot, problem.gait, problem.options)
    assert len(bounds) == 2 * problem.layout.size
    rates = [b.limit for b in bounds if b.label.startswith("touchdown_rates")]  # gait 1: joint rates at touchdown
    assert rates == [f"velocity:{role}" for role in ("hip", "knee", "ankle") * 2 for _ in range(2)]


def test_a_violated_torque_is_named_with_its_joint_value_limit_and_phase(gait1):
    _, problem, y = gait1
    knee = [problem.robot.joint_names.index(n) for n in ("left_knee", "right_knee")]
    largest = np.abs(problem.evaluate(y).phases[0].tau[:, knee]).max()
    limit = float(int(0.8 * largest))  # N m, a whole number a fifth or more below the largest knee torque
    weak, options = with_limit(problem.robot, problem.options, "torque:knee", limit)
    step = half_step(weak, problem.gait, problem.parameters(y), options)
    statement = binding_statement(weak, options, step, count=1)
    assert re.fullmatch(rf"(left|right)_knee torque [0-9.]+ N m > {limit:g} in phase 0 \(flat_foot\) at t = [0-9.]+ s",
                        statement), statement
    assert float(statement.split(" torque ")[1].split(" ")[0]) == pytest.approx(largest, rel=1e-3)


def test_the_binding_limits_of_gait_1_and_their_costs(gait1):
    result = gait1[0]
    explanation = biped_gaits.explain(result)
    keys = [b.limit.key for b in explanation.bindings]
    assert keys[0] == "velocity:knee" and "clearance" in keys
    relative = [abs(b.relative) for b in explanation.bindings if b.relative is not None]
    assert relative == sorted(relative, reverse=True)
    knee = explanation.bindings[0]
    assert knee.limit.joints == ("left_knee", "right_knee") and knee.limit.unit == "rad/s"
    assert knee.sensitivity < 0 < knee.multiplier  # a faster knee motor makes the gait cheaper
    assert knee.relative == pytest.approx(knee.sensitivity * knee.limit.value / explanation.cost)
    assert explanation.stationarity < 1e-5


@pytest.mark.parametrize("key", ["velocity:knee", "clearance"])
def test_the_sensitivity_predicts_the_re_solved_cost_of_a_limit_relaxed_by_one_percent(gait1, key):
    _, problem, y = gait1
    explanation = explain_problem(problem, y)
    binding = next(b for b in explanation.bindings if b.limit.key == key)
    change = RELAX * abs(binding.limit.value) * binding.limit.relax
    status, cost = resolve_with_limit(problem, y, key, binding.limit.value + change)
    predicted, obtained = binding.sensitivity * change, cost - explanation.cost
    assert status == "optimal" and obtained < 0 and predicted < 0
    assert abs(obtained - predicted) <= AGREEMENT * abs(obtained)


def test_a_longer_sole_moves_the_toe_frames_on_both_feet(gait1):
    _, problem, _ = gait1
    robot = problem.robot
    longer, _ = with_limit(robot, problem.options, "toe", robot.legs["left"].toe_length + 0.01)
    for side in ("left", "right"):
        assert longer.legs[side].toe_length == pytest.approx(robot.legs[side].toe_length + 0.01)
        frame = robot.legs[side].toe_frame
        moved = longer.model.frames[frame].placement.translation - robot.model.frames[frame].placement.translation
        assert np.linalg.norm(moved) == pytest.approx(0.01)
    assert robot.legs["left"].toe_length != longer.legs["left"].toe_length  # the original is untouched


def test_explain_json_lists_the_issue_fields_and_a_result_that_is_not_optimal_exits_1(tmp_path, capsys):
    assert main(["explain", str(DATA / "table3_gait4_1.2.json"), "--json"]) == 0
    entries = json.loads(capsys.readouterr().out)
    assert entries and all({"limit", "kind", "joint", "value", "unit", "where", "sensitivity", "relative"} <= set(e)
                           for e in entries)
    assert {e["joint"] for e in entries if e["kind"] == "velocity"} <= {"left_hip, right_hip",
                                                                      "left_knee, right_knee",
                                                                      "left_ankle, right_ankle"}
    failed = replace(GaitResult.load(DATA / "table3_gait1_0.5.json"), status="failed", message="stopped")
    path = failed.save(tmp_path / "failed.json")
    assert main(["explain", str(path)]) == 1
    assert "not optimal" in capsys.readouterr().out


def test_an_optimal_result_records_its_binding_limits():
    recorded = GaitResult.load(DATA / "strider_gait5_0.5.json")
    assert recorded.limits["binding"] and recorded.solver["refinement"]["instants"] is not None
    again = biped_gaits.explain(recorded)
    assert [b["key"] for b in recorded.limits["binding"]] == [b.limit.key for b in again.bindings]
    for entry, binding in zip(recorded.limits["binding"], again.bindings, strict=True):
        if entry["sensitivity"] is not None:
            assert binding.sensitivity == pytest.approx(entry["sensitivity"], rel=1e-4)


def test_check_names_the_joint_where_a_limit_is_at_its_worst(capsys):
    main(["check", str(DATA / "table3_gait1_0.5.json")])
    out = capsys.readouterr().out
    assert re.search(r"^joint_velocity .*\n +at (left|right)_knee 4\.000[0-9]* rad/s \(limit 4\) in phase 0 "
                     r"\(flat_foot\) at t = [0-9.]+ s$", out, re.M), out


def test_the_stronger_knee_example_predicts_the_upgrade_to_first_order():
    """A 5 % raise is beyond first order: within a fifth of the prediction, the same sign."""
    example = Path(__file__).parents[1] / "examples" / "stronger_knee.py"
    out = subprocess.run([sys.executable, str(example)], check=True, capture_output=True, text=True).stdout
    assert "worth raising: knee speed limit of left_knee, right_knee, 4 -> 4.2 rad/s" in out
    assert "re-solved: optimal" in out
    found = re.search(r"predicted ([-+0-9.]+) N² m s .*, obtained ([-+0-9.]+) N² m s", out)
    predicted, obtained = float(found[1]), float(found[2])
    assert predicted < 0 and obtained < 0 and abs(obtained - predicted) <= 0.2 * abs(predicted)
