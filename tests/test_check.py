"""``biped-gaits check``: a result file re-checked from its URDF alone, and a corrupted one caught."""

import json
from pathlib import Path

from biped_gaits.cli import main

DATA = Path(__file__).parent / "data"


def test_a_reference_result_is_consistent(capsys):
    assert main(["check", str(DATA / "table3_gait4_1.2.json")]) == 0
    out = capsys.readouterr().out
    assert "under_actuation" in out and "toe_centre_of_pressure" in out
    assert "consistent: the physics holds to roundoff" in out
    assert "FAILS" not in out


def test_a_changed_torque_is_caught(tmp_path, capsys):
    document = json.loads((DATA / "table3_gait1_0.5.json").read_text())
    document["phases"][0]["tau"][7][2] += 0.5  # N m, one joint at one sample
    path = tmp_path / "changed.json"
    path.write_text(json.dumps(document))
    assert main(["check", str(path)]) == 1
    out = capsys.readouterr().out
    assert "equations_of_motion" in out and "FAILS" in out
    assert out.strip().splitlines()[-1].startswith("inconsistent: equations_of_motion")


def test_a_force_moved_off_the_toe_is_caught(tmp_path, capsys):
    document = json.loads((DATA / "table3_gait4_1.2.json").read_text())
    toe = next(p for p in document["phases"] if p["kind"] == "toe_rotation")
    toe["contacts"][0]["point"][5][0] += 0.01  # the force 1 cm ahead of the toe
    path = tmp_path / "moved.json"
    path.write_text(json.dumps(document))
    assert main(["check", str(path)]) == 1
    assert "toe_centre_of_pressure" in capsys.readouterr().out.splitlines()[-1]


def test_a_denser_resampling_shows_the_violations_between_grid_points(capsys):
    assert main(["check", str(DATA / "table3_gait1_0.5.json"), "--samples", "40"]) == 0
    out = capsys.readouterr().out
    assert "40 samples in its phases" in out
    assert "clearance" in out and "violated on these samples" in out


def test_a_missing_file_is_one_clear_line(tmp_path, capsys):
    assert main(["check", str(tmp_path / "nothing.json")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "cannot read result file" in err[0]
