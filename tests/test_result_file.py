"""The result file as an interface: its schema validated on load, and the robot's URDF found from anywhere."""

import json
import os
import shutil
import subprocess
import sys
from importlib import resources
from pathlib import Path

import pytest

from biped_gaits import ResultFileError, load_robot
from biped_gaits.cli import main
from biped_gaits.solve.result import GaitResult, robot_record

DATA = Path(__file__).parent / "data"
REFERENCE = DATA / "table3_gait1_0.5.json"
SCHEMA_CHECK = Path("/work/shared/checks/result_schema.py")
RENAMED = {"torso": "pelvis", "left_hip": "l_hip_pitch", "left_knee": "l_knee_pitch", "left_ankle": "l_ankle_pitch",
           "right_hip": "r_hip_pitch", "right_knee": "r_knee_pitch", "right_ankle": "r_ankle_pitch"}
"""Roles of table3 given other URDF names, reached only through ``load_robot(..., names=RENAMED)``."""


@pytest.fixture
def own_result(tmp_path):
    """The reference gait 1 of table3 recorded as the gait of a copy of table3 whose torso and joints have other
    names (the same robot, so the file's physics still holds), saved two folders below that copy's URDF."""
    text = resources.files("biped_gaits.urdf").joinpath("table3.urdf").read_text().replace('"torso"', '"pelvis"')
    for role, name in RENAMED.items():
        text = text.replace(f'<joint name="{role}"', f'<joint name="{name}"')
    urdf = tmp_path / "robots" / "renamed.urdf"
    urdf.parent.mkdir()
    urdf.write_text(text)
    urdf.with_suffix(".toml").write_text("friction = 0.6666666667\n")  # table3's (its armature is zero)
    robot = load_robot(urdf, names=RENAMED)
    result = GaitResult.load(REFERENCE)
    result.robot = robot_record(robot)
    path = result.save(tmp_path / "robots" / "results" / "gait1" / "renamed_gait1_0.5.json")
    return path, urdf


def test_the_urdf_is_recorded_relative_to_the_result_file_with_its_hash_and_mapping(own_result):
    path, urdf = own_result
    robot = json.loads(path.read_text())["robot"]
    assert robot["urdf"] == os.path.join("..", "..", "renamed.urdf")
    assert robot["urdf_absolute"] == str(urdf.resolve())
    assert robot["urdf_sha256"] == load_robot(urdf, names=RENAMED).urdf_sha256 and len(robot["urdf_sha256"]) == 64
    assert robot["names"] == RENAMED
    assert GaitResult.load(path).robot["urdf"] == str(urdf.resolve())


@pytest.mark.skipif(not SCHEMA_CHECK.is_file(), reason="the shared schema check is not on this machine")
def test_the_new_robot_fields_keep_the_shape_of_the_interface(own_result):
    run = subprocess.run([sys.executable, str(SCHEMA_CHECK), str(own_result[0])], capture_output=True, text=True)
    assert run.returncode == 0 and "shape ok" in run.stdout, run.stdout


def test_check_play_and_plot_work_from_another_directory(own_result, tmp_path, monkeypatch, capsys):
    path, _ = own_result
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    assert main(["check", str(path)]) == 0
    assert "consistent: the physics holds to roundoff" in capsys.readouterr().out
    assert main(["plot", str(path), "--out", "figures"]) == 0
    assert (elsewhere / "figures").is_dir() and any((elsewhere / "figures").glob("*.png"))
    assert main(["play", str(path), "--html", "page.html"]) == 0 and (elsewhere / "page.html").stat().st_size > 1e4


def test_a_folder_moved_with_its_urdf_still_finds_it(own_result, tmp_path, capsys):
    path, urdf = own_result
    moved = tmp_path / "moved"
    shutil.move(urdf.parent, moved)
    assert main(["check", str(moved / path.relative_to(urdf.parent))]) == 0


def test_a_moved_urdf_is_one_line_naming_the_file_and_its_hash(own_result, capsys):
    path, urdf = own_result
    digest = json.loads(path.read_text())["robot"]["urdf_sha256"]
    urdf.rename(urdf.with_name("elsewhere.urdf"))
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(urdf.resolve()) in err[0] and digest in err[0] and "is not at" in err[0]


def test_a_changed_urdf_is_one_line_naming_both_hashes(own_result, capsys):
    path, urdf = own_result
    digest = json.loads(path.read_text())["robot"]["urdf_sha256"]
    urdf.write_text(urdf.read_text() + "<!-- edited -->\n")
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "has changed" in err[0] and digest in err[0]
    assert load_robot(urdf, names=RENAMED).urdf_sha256 in err[0]


def corrupted(tmp_path: Path, change) -> Path:
    document = json.loads(REFERENCE.read_text())
    change(document)
    path = tmp_path / "corrupted.json"
    path.write_text(json.dumps(document))
    return path


@pytest.mark.parametrize(("change", "named"), [
    (lambda d: d.pop("phases"), "field 'phases' is missing"),
    (lambda d: d.update(gait=9), "field 'gait' is 9, not an integer from 1 to 6"),
    (lambda d: d.update(gait=True), "field 'gait' is true, not an integer"),
    (lambda d: d.update(status="fine"), "field 'status' is \"fine\""),
    (lambda d: d["robot"].pop("joint_names"), "field 'robot.joint_names' is missing"),
    (lambda d: d["phases"][0]["q"][3].pop(), "field 'phases[0].q' is not a 210 x 9 array of numbers"),
    (lambda d: d["phases"][0].update(kind="hopping"), "field 'phases[0].kind' is 'hopping'"),
    (lambda d: d["phases"][0]["contacts"][0]["force"].pop(), "field 'phases[0].contacts[0].force' is not a 210 x 2"),
    (lambda d: d["transitions"][0]["v_plus"].pop(), "field 'transitions[0].v_plus' is not a list of 9 numbers"),
    (lambda d: d["transitions"].clear(), "field 'transitions' has 0 entries, not one per phase end (1)"),
    (lambda d: d["options"].update(grid=3), "field 'options.grid' is no gait option"),
])
def test_a_malformed_result_file_is_refused_naming_the_field(tmp_path, change, named):
    path = corrupted(tmp_path, change)
    with pytest.raises(ResultFileError, match="docs/result-file.md") as caught:
        GaitResult.load(path)
    assert named in str(caught.value) and str(path) in str(caught.value)


def test_check_of_a_malformed_file_is_one_line(tmp_path, capsys):
    assert main(["check", str(corrupted(tmp_path, lambda d: d.update(gait=9)))]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "field 'gait' is 9" in err[0]


def test_the_documented_schema_lists_every_field_a_result_file_has():
    """docs/result-file.md names each field of a result written by this version."""
    text = (Path(__file__).parents[1] / "docs" / "result-file.md").read_text()
    document = json.loads(REFERENCE.read_text())
    fields = set(document) | {f"robot.{k}" for k in robot_record(load_robot("table3"))}
    fields |= {f"phases[].{k}" for k in document["phases"][0]}
    fields |= {f"transitions[].{k}" for k in document["transitions"][0]}
    missing = [name for name in sorted(fields) if f"`{name.rsplit('.', 1)[-1]}`" not in text]
    assert not missing, missing
