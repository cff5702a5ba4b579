"""``biped-gaits check``: a result file re-checked from its URDF alone, and a corrupted one caught."""

import json
import re
from pathlib import Path

import pytest

from biped_gaits import check_result
from biped_gaits.audit.verify import PHYSICS_TOLERANCES, Check
from biped_gaits.cli import main
from biped_gaits.options import GaitOptions
from biped_gaits.solve.result import GaitResult

DATA = Path(__file__).parent / "data"


def test_a_reference_result_is_consistent(capsys):
    assert main(["check", str(DATA / "table3_gait4_1.2.json")]) == 0
    lines = capsys.readouterr().out.splitlines()
    physics = [line for line in lines if line.split(" ")[0] in PHYSICS_TOLERANCES]
    assert len(physics) == len(PHYSICS_TOLERANCES) and all(line.endswith("passes") for line in physics)
    assert "consistent: the physics holds to roundoff" in lines


def test_check_result_prints_what_passes_and_what_fails_relative_to_each_limit():
    """A margin is a pass with what is left, an excess within the optimizer's tolerance a pass, anything more a
    failure by its share of the limit; ``ok`` is the physics alone."""
    check = Check(violations={"torque": -0.3, "zmp": 7.9e-7, "clearance": 0.04})
    text = str(check)
    assert re.search(r"^torque .* passes, 30 % of the torque limit to spare$", text, re.M)
    assert re.search(r"^zmp .* passes to the optimizer's tolerance 1e-06 \(7.9e-05 % of the foot's length\)$", text,
                     re.M)
    assert re.search(r"^clearance .* FAILS by 4 % of the clearance height$", text, re.M)
    assert "constraints: 1 of 3 exceeded on these samples, at most clearance by 4 % of the clearance height" in text
    assert check.ok and check.exceeded() == {"clearance": 0.04}
    assert "under_actuation" not in text  # no toe rotation: its figures do not apply


def test_check_result_of_a_file_is_readable_and_ok():
    check = check_result(GaitResult.load(DATA / "table3_gait1_0.5.json"))
    assert check.ok and str(check).splitlines()[-1] == "consistent: the physics holds to roundoff"
    assert "Check(" not in str(check)


def test_a_changed_torque_is_caught(tmp_path, capsys):
    document = json.loads((DATA / "table3_gait1_0.5.json").read_text())
    document["phases"][0]["tau"][7][2] += 0.5  # N m, one joint at one sample
    path = tmp_path / "changed.json"
    path.write_text(json.dumps(document))
    assert main(["check", str(path)]) == 1
    out = capsys.readouterr().out
    assert re.search(r"^equations_of_motion .* FAILS: [0-9.e+]+ times the tolerance$", out, re.M)
    *_, inconsistent, verdict = out.strip().splitlines()
    assert inconsistent.startswith("inconsistent: equations_of_motion") and "the physics FAILS" in verdict
    assert not check_result(GaitResult.load(path)).ok


def test_a_force_moved_off_the_toe_is_caught(tmp_path, capsys):
    document = json.loads((DATA / "table3_gait4_1.2.json").read_text())
    toe = next(p for p in document["phases"] if p["kind"] == "toe_rotation")
    toe["contacts"][0]["point"][5][0] += 0.01  # the force 1 cm ahead of the toe
    path = tmp_path / "moved.json"
    path.write_text(json.dumps(document))
    assert main(["check", str(path)]) == 1
    assert "toe_centre_of_pressure" in capsys.readouterr().out.splitlines()[-2]  # above the verdict


def test_a_denser_resampling_shows_the_violations_between_grid_points(capsys):
    """Talos's gait 1 of an earlier release, optimized on its grid alone, dips under the clearance between the
    grid's points; a reference of this release, refined (``biped_gaits.solve.refinement``), holds there too."""
    assert main(["check", str(DATA / "talos_sagittal_gait1_0.8.json"), "--samples", "40"]) == 0
    out = capsys.readouterr().out
    assert "40 samples in its phases" in out
    # Not "FAILS" where the verdict passes (issue 38): named for what it is.
    assert re.search(r"^clearance .* above by [0-9.]+ % of the clearance height between the optimizer's grid points; "
                     r"held on its grid alone \(a file of an earlier release: no dense check\)$", out, re.M)
    assert "FAILS" not in out
    assert "status optimal: every constraint holds on the optimizer's 20-point grid" in out
    assert main(["check", str(DATA / "table3_gait1_0.5.json"), "--samples", "40"]) == 0
    assert "constraints: all 7 hold on these samples" in capsys.readouterr().out


def test_a_missing_file_is_one_clear_line(tmp_path, capsys):
    assert main(["check", str(tmp_path / "nothing.json")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "cannot read result file" in err[0]


def test_a_reader_that_stops_early_gets_no_traceback():
    """``biped-gaits check FILE | head -1``: the pipe closes under the command, which stops quietly."""
    import subprocess
    import sys

    process = subprocess.Popen([sys.executable, "-m", "biped_gaits.cli", "check", str(DATA / "table3_gait6_1.2.json")],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert process.stdout is not None and process.stderr is not None
    process.stdout.close()  # before the command writes anything
    error = process.stderr.read().decode()
    assert process.wait(timeout=60) == 0 and "Traceback" not in error, error


def test_an_earlier_layout_of_parameters_is_refused_when_resampling(capsys):
    """Talos's gait 4 of an earlier release holds ṡ(0) where this release reads ln ṡ(0): recomputing its motion
    from the parameters would be wrong, so ``--samples`` refuses it; its own samples still re-check."""
    path = str(DATA / "talos_sagittal_gait4_0.8.json")
    assert main(["check", path, "--samples", "40"]) == 2
    assert "optimize it again" in capsys.readouterr().err
    assert main(["check", path]) == 0


def test_the_floor_on_the_toe_rotation_is_checked_from_the_samples(tmp_path):
    """Gait 4's rotation lasts 138 ms: within its file's floor of 3 ms and one of 0.1 s, 31 % short of one of
    0.2 s; files written before the floor existed had none."""
    result = GaitResult.load(DATA / "table3_gait4_1.2.json")
    assert result.gait_options().min_toe_rotation == 0.003
    assert check_result(result).violations["toe_rotation"] < 0.0
    document = json.loads((DATA / "table3_gait4_1.2.json").read_text())
    del document["options"]["min_toe_rotation"]
    (tmp_path / "earlier.json").write_text(json.dumps(document))
    earlier = GaitResult.load(tmp_path / "earlier.json")
    assert earlier.gait_options().min_toe_rotation == 0.0
    assert "toe_rotation" not in check_result(earlier).violations
    assert check_result(result, options=GaitOptions(min_toe_rotation=0.1)).violations["toe_rotation"] < 0.0
    short = check_result(result, options=GaitOptions(min_toe_rotation=0.2)).exceeded()
    assert abs(short["toe_rotation"] - (1.0 - 0.1379 / 0.2)) < 1e-3


@pytest.mark.parametrize(("field", "factor", "figure"), [
    ("speed", 1.3 / 1.2, "speed_equality"),  # 1.2 m/s edited to 1.3
    ("speed", 1.001, "speed_equality"),
    ("cost", 0.995, "cost_recomputed"),
    ("cost", 1.000001 + 1e-7, "cost_recomputed"),  # 1.1e-6 relative: above the 1e-9 roundoff
    ("duration", 1.001, "duration_error"),
    ("step_length", 1.001, "step_length_error"),
])
def test_an_edited_recorded_quantity_fails_naming_it(tmp_path, capsys, field, factor, figure):
    """Every number a result records that its motion or its parameters determine is recomputed (issue 38)."""
    document = json.loads((DATA / "table3_gait4_1.2.json").read_text())
    document[field] *= factor
    path = tmp_path / "edited.json"
    path.write_text(json.dumps(document))
    assert main(["check", str(path)]) == 1
    out = capsys.readouterr().out
    assert re.search(rf"^{figure} .* FAILS", out, re.M), out
    assert out.splitlines()[-1].startswith("verdict: the physics FAILS")


def test_the_recomputed_figures_of_a_reference_result_are_roundoff():
    check = check_result(str(DATA / "table3_gait4_1.2.json"))
    assert check.cost_recomputed is not None and check.cost_recomputed < PHYSICS_TOLERANCES["cost_recomputed"]
    for name in ("duration_error", "step_length_error", "speed_equality"):
        assert getattr(check, name) <= PHYSICS_TOLERANCES[name], name


def test_an_optimal_results_row_between_grid_points_does_not_say_fails():
    """Issue 38: "clearance +0.0102% FAILS" above a verdict that passes; the row now says what it is."""
    check = Check(violations={"clearance": 1.02e-4, "torque": -0.2}, optimal=True, dense_checked=True)
    text = str(check)
    assert "FAILS" not in text
    assert re.search(r"^clearance .* above by 0.0102 % of the clearance height between the optimizer's grid points; "
                     r"held on its grid and dense check$", text, re.M)
    assert not re.search(r"-0 %", str(Check(violations={"torque": 0.0})))


def test_check_result_and_explain_take_a_path_or_say_what_they_take():
    from biped_gaits import explain

    path = DATA / "table3_gait1_0.5.json"
    assert check_result(str(path)).ok and check_result(path).ok
    assert explain(str(path)).record() == explain(GaitResult.load(path)).record()
    for call in (check_result, explain):
        with pytest.raises(TypeError, match=r"takes a GaitResult or the path of a result file, not dict: read a file "
                                            r"with GaitResult.load\(path\)"):
            call({"gait": 1})
