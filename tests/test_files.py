"""The files written: readable by all (0644), one naming of speeds, and the quick start's outputs ignored by git."""

import dataclasses
import re
import subprocess
from pathlib import Path

import pytest

from biped_gaits.files import result_stem, speed_label, write_atomically
from biped_gaits.solve.result import GaitResult
from biped_gaits.study.store import Store, result_name

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data"
NAMED_SPEED = re.compile(r"_?gait\d_(\d+(?:\.\d+)?)(?:_|\.json|\.html)")
"""A speed in a result's file name, figure or page."""


@pytest.mark.parametrize(("speed", "label"), [(1, "1.0"), (1.0, "1.0"), (1.2, "1.2"), (0.5, "0.5"), (0.775, "0.775"),
                                              (0.1 + 0.2, "0.3"), (0.7126, "0.713"), (2.0004, "2.0")])
def test_a_speed_is_named_to_the_mm_per_s_with_a_decimal(speed, label):
    assert speed_label(speed) == label


def test_every_named_file_of_the_repository_follows_the_one_naming():
    named = [p for top in ("tests", "docs", "examples") for p in (ROOT / top).rglob("*") if NAMED_SPEED.search(p.name)]
    named += [ROOT / m for m in re.findall(r"[\w/.]*gait\d_[\d.]+[\w.]*", (ROOT / "README.md").read_text())]
    assert len(named) > 10
    for path in named:
        speed = NAMED_SPEED.search(path.name).group(1)
        label = speed_label(float(speed))
        assert speed == label, f"{path.relative_to(ROOT)}: name its speed {label}"


def test_results_figures_and_sweep_files_name_a_speed_alike(tmp_path):
    from biped_gaits.viz.figures import result_figures

    result = dataclasses.replace(GaitResult.load(DATA / "table3_gait4_1.2.json"), speed=1.0)
    assert result_stem("table3", 4, 1.0) == "table3_gait4_1.0" and result_name(4, 1.0) == "gait4_1.0.json"
    figures = {p.name for p in result_figures(result, tmp_path)}
    assert {"table3_gait4_1.0_stick.png", "table3_gait4_1.0_time.png"} <= figures


def test_written_files_are_readable_by_all(tmp_path):
    from biped_gaits import viz

    result = GaitResult.load(DATA / "table3_gait1_0.5.json")
    store = Store(tmp_path / "sweep")
    written = [write_atomically(tmp_path / "a" / "text.txt", "text"), result.save(tmp_path / "result.json"),
               store.save(result), store.directory / "index.json", viz.export_html(result, tmp_path / "page.html")]
    assert {oct(path.stat().st_mode & 0o777) for path in written} == {oct(0o644)}
    assert not list(tmp_path.rglob("*.tmp")), "a temporary file was left behind"


def test_the_quick_start_writes_only_what_git_ignores():
    quick_start = re.search(r"## Quick start.*?```bash\n(.*?)```", (ROOT / "README.md").read_text(), re.S).group(1)
    out, plots = re.search(r"--out (\S+)", quick_start).group(1), re.search(r"--plots (\S+)", quick_start).group(1)
    written = [out, f"{plots}/table3_gait1_0.5_stick.png", "gait1.html", "gait4.json", "sweep/table3/index.json",
               "table3_gait6_1.2.json"]
    ignored = subprocess.run(["git", "check-ignore", *written], cwd=ROOT, capture_output=True, text=True).stdout
    assert ignored.split() == written
    kept = subprocess.run(["git", "check-ignore", "tests/data/table3_gait1_0.5.json"], cwd=ROOT, capture_output=True)
    assert kept.returncode == 1, "the reference results must not be ignored"
