"""A second engine's opinion: MuJoCo's inverse dynamics from the URDF alone agrees with every result in tests/data.

MuJoCo is a test dependency (the ``mujoco`` extra, which CI installs): these tests do not skip without it.
"""

import json
import sys
import warnings
from pathlib import Path

import pytest

from biped_gaits import load_robot
from biped_gaits.audit import mujoco_check
from biped_gaits.audit.mujoco_check import TOLERANCES, check_with_mujoco
from biped_gaits.cli import main
from biped_gaits.errors import RobotDescriptionWarning
from biped_gaits.motion.gaits import sampled_half_step
from biped_gaits.solve.problem import GaitProblem
from biped_gaits.solve.result import GaitResult, phase_records, robot_record, transition_records

DATA = Path(__file__).parent / "data"
RESULTS = sorted(DATA.glob("*.json"))
TAMPER = 1.05
"""Torques scaled by this must fail: 5 % of a torque is far above 1e-6 of its limit at any sample that works."""


def test_the_data_covers_every_gait_the_shipped_robots_and_a_user_urdf():
    results = [GaitResult.load(path) for path in RESULTS]
    assert {r.gait for r in results} == set(range(1, 7))
    assert {"table3", "phema", "rabbit", "talos_sagittal"} <= {r.robot["name"] for r in results}
    users = [r for r in results if r.robot["urdf"] and Path(r.robot["urdf"]).parent == DATA]
    assert users and all(r.optimal for r in results)


@pytest.mark.parametrize("path", RESULTS, ids=[p.stem for p in RESULTS])
def test_mujoco_agrees_with_every_result_file(path):
    check = check_with_mujoco(GaitResult.load(path))
    assert check.ok, str(check)
    assert set(check.figures) == set(TOLERANCES)


def test_torques_scaled_by_five_percent_fail(tmp_path, capsys):
    document = json.loads((DATA / "table3_gait4_1.2.json").read_text())
    for phase in document["phases"]:
        phase["tau"] = [[TAMPER * value for value in row] for row in phase["tau"]]
    path = tmp_path / "tampered.json"
    path.write_text(json.dumps(document))
    assert main(["check", str(path), "--engine", "mujoco"]) == 1
    out = capsys.readouterr().out
    assert "torque" in out.splitlines()[-1] and out.splitlines()[-1].startswith("MuJoCo disagrees")
    figures = check_with_mujoco(GaitResult.load(path)).figures
    assert figures["torque"] > 1e3 * TOLERANCES["torque"]
    assert figures["contact_velocity"] <= TOLERANCES["contact_velocity"]  # the motion itself is untouched


def test_a_contact_point_moved_along_the_foot_fails():
    result = GaitResult.load(DATA / "table3_gait4_1.2.json")
    toe = next(p for p in result.phases if p["kind"] == "toe_rotation")
    toe["contacts"][0]["point"][5][0] += 0.01  # m, one sample: the toe no longer where it was
    figures = check_with_mujoco(result).figures
    assert figures["contact_drift"] == pytest.approx(0.01, rel=1e-6)
    assert figures["torque"] > TOLERANCES["torque"]


def test_the_armature_of_the_toml_is_what_makes_rabbit_agree(monkeypatch):
    result = GaitResult.load(next(DATA.glob("rabbit_*.json")))
    assert max(result.robot["armature"].values()) > 0.5
    assert check_with_mujoco(result).ok
    monkeypatch.setattr(mujoco_check, "read_sidecar", lambda path: {})
    assert check_with_mujoco(result).figures["torque"] > 1e3 * TOLERANCES["torque"]


def test_the_cli_passes_an_optimal_file(capsys):
    assert main(["check", str(DATA / "table3_gait1_0.5.json"), "--engine", "mujoco"]) == 0
    assert capsys.readouterr().out.splitlines()[-1].startswith("MuJoCo agrees")


def test_without_mujoco_one_line_says_how_to_install_it(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "mujoco", None)
    assert main(["check", str(DATA / "table3_gait1_0.5.json"), "--engine", "mujoco"]) == 2
    captured = capsys.readouterr()
    assert captured.err.strip() == ('biped-gaits: error: the MuJoCo check needs MuJoCo: pip install '
                                    '"biped-gaits[mujoco]" (or pip install mujoco)')


ROBOTS = ["table3", "phema", "rabbit", "talos_sagittal", str(DATA / "strider.urdf")]
"""The shipped robots and a user URDF (other names, its soles from the foot boxes)."""


@pytest.mark.parametrize("gait", range(1, 7))
@pytest.mark.parametrize("robot", ROBOTS, ids=lambda r: Path(r).stem)
def test_mujoco_agrees_with_the_motion_of_every_gait_of_every_robot_at_its_kinematic_start(robot, gait):
    """The physics holds for any candidate motion (the torques and forces solve its dynamics), optimal or not: the
    kinematic start of each gait at 0.8 m/s (a toe rotation whose time law exists) as a result file holds it."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RobotDescriptionWarning)
        problem = GaitProblem(load_robot(robot), gait, 0.8)
    y = problem.initial_guess()
    assert problem.evaluate(y).regular
    x = problem.parameters(y)
    step = sampled_half_step(problem.robot, gait, x, problem.options, 10)
    result = GaitResult(robot=robot_record(problem.robot), gait=gait, speed=0.8, status="failed",
                        message="the kinematic start", cost=step.cost, step_length=step.step, duration=step.duration,
                        max_violation=0.0, solver={}, parameters=x.tolist(), phases=phase_records(step),
                        transitions=transition_records(step))
    check = check_with_mujoco(result)
    assert check.ok, str(check)
