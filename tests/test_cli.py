"""The command line's bad input: every output path checked before the work, an optimal result kept, sweep
arguments refused before a folder exists, one default sweep folder, and the progress bar's count."""

import importlib
import json
import shutil
import sys
from dataclasses import replace
from pathlib import Path

import pytest

from biped_gaits.cli import main
from biped_gaits.solve.result import GaitResult
from biped_gaits.study.store import Store, result_name

DATA = Path(__file__).parent / "data"
REFERENCE = DATA / "table3_gait1_0.5.json"


@pytest.fixture
def no_solve(monkeypatch):
    """Every optimization replaced by a failure: bad input must be refused before any work."""
    def refuse(*args, **kwargs):
        raise AssertionError("the work started before the bad input was refused")

    monkeypatch.setattr(importlib.import_module("biped_gaits.solve.optimize"), "optimize", refuse)  # run() imports it
    monkeypatch.setattr(importlib.import_module("biped_gaits.study.sweeps"), "optimize", refuse)


@pytest.fixture
def places(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "a.json").write_text("{}")
    (tmp_path / "folder").mkdir()
    return tmp_path


@pytest.mark.parametrize(("arguments", "says"), [
    (["optimize", "--out", "/proc/x.json"], "--out /proc/x.json: cannot write in '/proc'"),
    (["optimize", "--out", "folder"], "--out folder: that is a folder"),
    (["optimize", "--out", "a.json/x.json"], "--out a.json/x.json: 'a.json' is a file, not a folder"),
    (["optimize", "--plots", "a.json"], "--plots a.json: that is a file, not a folder"),
    (["optimize", "--plots", "/proc/plots"], "--plots /proc/plots: cannot write in '/proc'"),
    (["optimize", "--html", "folder"], "--html folder: that is a folder; give a file name in it, e.g. folder/gait.htm"),
    (["optimize", "--html", "a.json/x.html"], "'a.json' is a file"),
    (["play", str(REFERENCE), "--html", "/proc/x.html"], "--html /proc/x.html: cannot write in '/proc'"),
    (["plot", str(REFERENCE), "--out", "a.json"], "--out a.json: that is a file, not a folder"),
    (["report", str(DATA), "--out", "/proc/report"], "--out /proc/report: cannot write in '/proc'"),
    (["sweep", "--out", "/proc/sweep"], "--out /proc/sweep: cannot write in '/proc'"),
    (["sweep", "--out", "a.json/sweep"], "'a.json' is a file"),
    (["sweep", "--scheduler", "notaurl"], "scheduler 'notaurl': give a Dask scheduler's address"),
    (["sweep", "--workers", "0"], "workers 0: give at least 1 worker process"),
    (["sweep", "--resolution", "-1"], "--resolution -1: give a positive resolution"),
    (["sweep", "--samples", "0"], "--samples 0: give 3 to 1000 output samples per phase"),
    (["sweep", "--portfolio-every", "-1"], "portfolio every -1 speeds: give a whole number >= 0"),
    (["optimize", "--workers", "0"], "workers 0: give a positive number of processes"),
    (["optimize", "--min-toe-rotation", "-0.01"], "min_toe_rotation -0.01 s: give a finite duration >= 0"),
    (["sweep", "--min-toe-rotation", "nan"], "min_toe_rotation nan s: give a finite duration >= 0"),
    (["sweep", "--speeds", "1.2:0.4:0.2"], "STOP 0.4 is below START 1.2; a range runs upward: 0.4:1.2:0.2"),
    (["sweep", "--speeds", "-0.4:1.2:0.2"], "speeds '-0.4:1.2:0.2': walking speeds are positive"),
    (["sweep", "--speeds", "0.4:1.2:0"], "STEP 0 is not positive"),
    (["sweep", "--gaits", "1,9"], "unknown gait 9"),
])
def test_bad_input_is_one_line_before_any_work(places, no_solve, capsys, arguments, says):
    assert main(arguments) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and says in err[0], err
    assert sorted(p.name for p in places.iterdir()) == ["a.json", "folder"]  # nothing written, no folder made


def not_optimal(path: Path) -> GaitResult:
    return replace(GaitResult.load(path), status="infeasible", message="gait 1 cannot walk at 50 m/s")


@pytest.mark.parametrize("force", [False, True])
def test_an_optimal_result_is_not_replaced_by_one_that_is_not_without_force(places, monkeypatch, capsys, force):
    shutil.copy(REFERENCE, places / "keep.json")
    monkeypatch.setattr(importlib.import_module("biped_gaits.solve.optimize"), "optimize",
                        lambda *a, **k: not_optimal(REFERENCE))
    assert main(["optimize", "--gait", "1", "--speed", "0.5", "--out", "keep.json"] + ["--force"] * force) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert GaitResult.load(places / "keep.json").status == ("infeasible" if force else "optimal")
    assert any("kept 'keep.json': it holds an optimal gait and this one is infeasible" in e for e in err) != force


def test_a_result_that_is_not_optimal_replaces_one_that_is_not_either(places, monkeypatch):
    not_optimal(REFERENCE).save(places / "failed.json")
    monkeypatch.setattr(importlib.import_module("biped_gaits.solve.optimize"), "optimize",
                        lambda *a, **k: not_optimal(REFERENCE))
    assert main(["optimize", "--gait", "1", "--speed", "0.5", "--out", "failed.json"]) == 1
    assert GaitResult.load(places / "failed.json").status == "infeasible"


def stored_sweep(folder: Path) -> None:
    for path in sorted(DATA.glob("table3_gait*.json")):
        result = GaitResult.load(path)
        result.save(folder / result_name(result.gait, result.speed))
    Store(folder).write_index()


def test_sweep_and_report_share_one_default_folder(places, no_solve, monkeypatch, capsys):
    stored_sweep(places / "sweep" / "table3")
    assert main(["sweep"]) == 2  # it would write where the report reads
    assert "'sweep/table3' already holds results" in capsys.readouterr().err
    written = []
    monkeypatch.setattr("biped_gaits.viz.report.write_report",
                        lambda results, out: written.append((len(results), out)) or out)
    assert main(["report"]) == 0 and written == [(6, Path("sweep") / "table3")]


def test_the_progress_bar_counts_results_and_ends_at_their_number(places, monkeypatch, capsys):
    results = [GaitResult.load(p) for p in sorted(DATA.glob("table3_gait*.json"))]

    def fake_sweep(robot, gaits, speeds, directory, progress, **options):
        progress(0, 30)
        progress(4, 30)
        return results

    monkeypatch.setattr(importlib.import_module("biped_gaits.study.sweeps"), "sweep", fake_sweep)
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)  # the bar shows on a terminal only
    assert main(["sweep", "--gaits", "1,2,3,4,5,6", "--speeds", "0.4:1.2:0.1"]) == 0
    captured = capsys.readouterr()
    last = captured.err.replace("\r", "\n").strip().splitlines()[-1]
    assert "6/6" in last and "result" in last and "gait/s" not in captured.err
    assert "gait 4: 1 of 9 speeds optimal, up to 1.2 m/s (capped: the sweep tried no faster speed" in captured.out


def test_the_index_records_the_sweep(places):
    from biped_gaits import load_robot
    from biped_gaits.study.store import sweep_record

    store = Store(places / "s", sweep_record(load_robot("table3"), [1, 4], [0.4, 0.8], {"output_samples": 5}))
    store.claim()
    index = json.loads((places / "s" / "index.json").read_text())
    assert index["sweep"]["robot"]["name"] == "table3" and len(index["sweep"]["robot"]["urdf_sha256"]) == 64
    assert index["sweep"]["gaits"] == [1, 4] and index["sweep"]["options"] == {"output_samples": 5}
    assert index["results"] == []
