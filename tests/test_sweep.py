"""Sweeps: continuation over speed, the store, and a killed run resumed to the same results."""

import json
import logging
import os
import re
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path
from typing import NamedTuple

import pytest

from biped_gaits import InvalidInput, ResultFileError, load_robot
from biped_gaits.options import GaitOptions
from biped_gaits.solve.result import GaitResult
from biped_gaits.study.store import Store, SweepFolderError, result_name, sweep_record
from biped_gaits.study.sweeps import largest_optimal_speeds, parse_speeds, sweep, sweep_gait

SPEEDS = [0.5, 0.55]
GRID = 8
OPTIONS = {"solvers": ("slsqp",), "output_samples": 5, "options": GaitOptions(samples=GRID)}


DATA = Path(__file__).parent / "data"
CLI = [sys.executable, "-m", "biped_gaits.cli"]


def test_parse_speeds():
    assert parse_speeds("0.1:0.5:0.1") == [0.1, 0.2, 0.3, 0.4, 0.5]
    assert parse_speeds("0.3,0.7") == [0.3, 0.7]
    with pytest.raises(InvalidInput, match="STOP 0 is below START 1; a range runs upward: 0:1:0.1"):
        parse_speeds("1:0:0.1")
    with pytest.raises(InvalidInput, match="walking speeds are positive"):
        parse_speeds("0.3,-0.5")
    with pytest.raises(InvalidInput, match="write START:STOP:STEP"):
        parse_speeds("0.1:0.5")


def test_killed_sweep_resumes_to_the_uninterrupted_results(tmp_path):
    reference = sweep("table3", [1], SPEEDS, tmp_path / "reference", **OPTIONS)
    assert [r.speed for r in reference] == SPEEDS
    assert (tmp_path / "reference" / "index.json").is_file()

    killed = tmp_path / "killed"
    command = [sys.executable, "-m", "biped_gaits.cli", "sweep", "--gaits", "1", "--speeds", "0.5,0.55",
               "--out", str(killed), "--workers", "1", "--solver", "slsqp", "--samples", "5", "--grid", str(GRID)]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while not list(killed.glob("gait*_*.json")) and time.monotonic() < deadline:
        time.sleep(0.05)
    process.send_signal(signal.SIGKILL)
    process.wait()
    stored = sorted(p.name for p in killed.glob("gait*_*.json"))
    assert 1 <= len(stored) < len(SPEEDS), stored

    resumed = sweep("table3", [1], SPEEDS, killed, resolution=0.025, **OPTIONS)
    assert [(r.speed, r.status) for r in resumed] == [(r.speed, r.status) for r in reference]
    for ours, theirs in zip(resumed, reference, strict=True):
        assert ours.cost == pytest.approx(theirs.cost, rel=1e-9)
        assert ours.parameters == pytest.approx(theirs.parameters, rel=1e-9, abs=1e-12)
    assert len(Store(killed).results()) == len(SPEEDS)


def test_cli_sweep_refuses_to_overwrite_without_resume(tmp_path):
    (tmp_path / "gait1_0.5.json").write_text("{}")
    run = subprocess.run([sys.executable, "-m", "biped_gaits.cli", "sweep", "--out", str(tmp_path)],
                         capture_output=True, text=True)
    assert run.returncode == 2 and "--resume" in run.stderr


def recorded_sweep(folder: Path, robot: str = "table3", gaits=(1,), speeds=(0.5, 0.55)) -> Store:
    store = Store(folder, sweep_record(load_robot(robot), list(gaits), list(speeds), OPTIONS))
    store.claim()
    return store


@pytest.mark.parametrize(("robot", "gaits", "speeds", "options", "difference"), [
    ("phema", [1], SPEEDS, OPTIONS, "robot table3 there, phema here"),
    ("table3", [1, 4], SPEEDS, OPTIONS, "gaits [1] there, [1, 4] here"),
    ("table3", [1], [0.5, 0.6], OPTIONS, "speeds [0.5, 0.55] there, [0.5, 0.6] here"),
    ("table3", [1], SPEEDS, {**OPTIONS, "output_samples": 7}, "--samples 5 there, 7 here"),
    ("table3", [1], SPEEDS, {**OPTIONS, "options": GaitOptions(samples=9)}, "--grid 8 there, 9 here"),
])
def test_a_folder_of_another_sweep_is_refused_naming_the_difference(tmp_path, robot, gaits, speeds, options,
                                                                    difference):
    recorded_sweep(tmp_path)
    with pytest.raises(SweepFolderError, match=difference.replace("[", r"\[").replace("]", r"\]")):
        sweep(robot, gaits, speeds, tmp_path, **options)
    assert [p.name for p in tmp_path.iterdir()] == ["index.json"]  # nothing solved, nothing written


def test_a_folder_whose_urdf_path_alone_differs_is_the_same_sweep(tmp_path):
    store = recorded_sweep(tmp_path)
    index = json.loads((tmp_path / "index.json").read_text())
    index["sweep"]["robot"]["urdf"] = "/elsewhere/table3.urdf"  # the folder moved with its robot
    (tmp_path / "index.json").write_text(json.dumps(index))
    Store(tmp_path, store.sweep).claim()


def test_a_folder_of_an_earlier_release_is_refused_naming_the_setting_it_lacks(tmp_path):
    store = recorded_sweep(tmp_path)
    index = json.loads((tmp_path / "index.json").read_text())
    del index["sweep"]["options"]["options"]["min_toe_rotation"]  # written before the floor existed
    (tmp_path / "index.json").write_text(json.dumps(index))
    with pytest.raises(SweepFolderError, match=r"--min-toe-rotation not recorded \(an earlier release\) "
                                               r"there, 0.003 here"):
        Store(tmp_path, store.sweep).claim()


def test_a_folder_with_a_changed_urdf_is_refused(tmp_path):
    store = recorded_sweep(tmp_path)
    index = json.loads((tmp_path / "index.json").read_text())
    index["sweep"]["robot"]["urdf_sha256"] = "0" * 64
    (tmp_path / "index.json").write_text(json.dumps(index))
    with pytest.raises(SweepFolderError, match="the robot's URDF has changed: sha256 0{64} there"):
        sweep("table3", [1], SPEEDS, store.directory, **OPTIONS)


def test_a_folder_that_is_no_sweep_is_refused(tmp_path):
    (tmp_path / "notes.txt").write_text("my notes")
    with pytest.raises(SweepFolderError, match="is not empty and holds no sweep"):
        sweep("table3", [1], SPEEDS, tmp_path, **OPTIONS)
    assert [p.name for p in tmp_path.iterdir()] == ["notes.txt"]


def test_cli_resume_of_another_robots_sweep_is_one_line(tmp_path):
    recorded_sweep(tmp_path)
    run = subprocess.run([*CLI, "sweep", "--robot", "phema", "--resume", "--out", str(tmp_path), "--gaits", "1"],
                         capture_output=True, text=True)
    assert run.returncode == 2 and len(run.stderr.strip().splitlines()) == 1
    assert "holds another sweep (robot table3 there, phema here" in run.stderr


def test_ctrl_c_stops_the_workers_and_says_how_to_resume(tmp_path):
    """SIGINT during a two-worker sweep: exit 130, no traceback, one line with the command that resumes, and the
    worker processes stopped (no file appears afterwards)."""
    out = tmp_path / "interrupted"
    command = [*CLI, "sweep", "--gaits", "1,2", "--speeds", "0.4:0.7:0.1", "--out", str(out), "--workers", "2",
               "--solver", "slsqp", "--samples", "5", "--grid", str(GRID), "--resolution", "0"]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while not list(out.glob("gait*_*.json")) and time.monotonic() < deadline:
        time.sleep(0.05)
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130 and "Traceback" not in err
    last = err.replace("\r", "\n").strip().splitlines()[-1]
    assert last.startswith("biped-gaits: interrupted") and last.endswith(
        f"--grid {GRID} --resolution 0 --resume"), last
    stored = sorted(p.name for p in out.iterdir())
    time.sleep(2.0)
    assert sorted(p.name for p in out.iterdir()) == stored and len(stored) < 9
    assert json.loads((out / "index.json").read_text())["sweep"]["gaits"] == [1, 2]


def test_a_worker_that_dies_ends_the_sweep_with_one_line_and_the_resume_command(tmp_path):
    """SIGKILL of a worker (as the out-of-memory killer would): exit 3 with the command that resumes, where a pool
    that lost a stage once waited forever."""
    out = tmp_path / "killed"
    command = [*CLI, "sweep", "--gaits", "1,2", "--speeds", "0.4:0.7:0.1", "--out", str(out), "--workers", "2",
               "--solver", "slsqp", "--samples", "5", "--grid", str(GRID), "--resolution", "0"]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    children = Path(f"/proc/{process.pid}/task/{process.pid}/children")
    deadline = time.monotonic() + 120
    while not list(out.glob("gait*_*.json")) and time.monotonic() < deadline:
        time.sleep(0.05)
    workers = children.read_text().split()
    assert workers, "the sweep runs no worker process"
    os.kill(int(workers[0]), signal.SIGKILL)
    _, err = process.communicate(timeout=120)
    assert process.returncode == 3 and "Traceback" not in err, err
    last = err.replace("\r", "\n").strip().splitlines()[-1]
    assert last.startswith("biped-gaits: error: a worker process died") and last.endswith(
        f"--grid {GRID} --resolution 0 --resume"), last


def test_a_largest_speed_at_the_end_of_what_was_tried_is_capped(tmp_path):
    results = [GaitResult.load(p) for p in sorted(DATA.glob("table3_gait*.json"))]
    assert all(capped for _, capped in largest_optimal_speeds(results).values())
    failed = replace(results[0], speed=0.6, status="infeasible")  # gait 1 tried faster, and failed there
    largest = largest_optimal_speeds([*results, failed])
    assert largest[1][0].speed == 0.5 and not largest[1][1] and largest[4][1]


def test_report_and_figures_of_a_store(tmp_path):
    from biped_gaits.viz.report import write_report

    data = Path(__file__).parent / "data"
    for path in sorted(data.glob("table3_gait*.json")):
        result = GaitResult.load(path)
        result.save(tmp_path / result_name(result.gait, result.speed))
    results = Store(tmp_path).results()
    report = write_report(results, tmp_path / "report").read_text()
    gait4 = next(r for r in results if r.gait == 4)
    assert "## Maximum speed per gait" in report and f"| 4 toe, impact | ≥ 1.2 (capped) | {gait4.cost:.4g} |" in report
    assert "| 4 vs 1 | none | – | – | unknown: both capped |" in report
    assert "| 4 vs 1 |" in report  # the toe-rotation comparison row exists
    for figure in ("cost_speed", "best_gait", "max_speed"):
        assert (tmp_path / "report" / f"table3_{figure}.png").stat().st_size > 5000
    run = subprocess.run([sys.executable, "-m", "biped_gaits.cli", "plot", str(tmp_path), "--out", str(tmp_path / "p")],
                         capture_output=True, text=True, check=True)
    assert "table3_cost_speed.svg" in run.stdout


def test_sweep_on_a_dask_cluster_matches_the_local_processes(tmp_path):
    from distributed import LocalCluster

    local = sweep("table3", [1, 2], [0.5], tmp_path / "local", workers=2, **OPTIONS)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        remote = sweep("table3", [1, 2], [0.5], tmp_path / "dask", scheduler=cluster.scheduler_address, **OPTIONS)
    assert [(r.gait, r.speed, r.status) for r in remote] == [(r.gait, r.speed, r.status) for r in local]
    for ours, theirs in zip(remote, local, strict=True):
        assert ours.cost == pytest.approx(theirs.cost, rel=1e-9)
    assert (tmp_path / "dask" / "index.json").is_file()


def test_an_unreachable_dask_scheduler_is_a_clear_error(tmp_path):
    from biped_gaits.errors import InvalidInput

    with pytest.raises(InvalidInput, match="no Dask scheduler answers at 'tcp://127.0.0.1:9'"):
        sweep("table3", [1], [0.5], tmp_path / "out", scheduler="tcp://127.0.0.1:9", **OPTIONS)
    assert list(tmp_path.iterdir()) == []  # checked before anything is written: the corrected command runs


def test_sweep_refines_the_largest_speed_past_the_fastest_optimal_one(tmp_path):
    store = Store(tmp_path)
    # 1.0 m/s, not 1.1: on this 8-point grid gait 1 at 1.1 m/s breaks its ZMP limit by 14 % between the grid
    # points, and no point near it holds on the dense check (the violation minimization stops at 2 %).
    results = sweep_gait("table3", 1, [1.0, 1.4], store, resolution=0.1, **OPTIONS)
    speeds = [r.speed for r in results]
    assert speeds[0] == 1.0 and speeds[-1] == 1.4 and len(speeds) > 2, speeds  # midpoints were solved and kept
    assert results[0].optimal and not results[-1].optimal
    reached = max(r.speed for r in results if r.optimal)
    failed_above = min(r.speed for r in results if not r.optimal and r.speed > reached)
    assert failed_above - reached <= 0.1 + 1e-9
    assert sorted(r.speed for r in store.results()) == speeds


class Call(NamedTuple):
    """One ``optimize`` call of a sweep under ``_fake_sweep``: its speed, where its start came from (a carried
    basin or a default start's name) and the arguments a sweep chooses."""

    speed: float
    origin: str
    gait: int
    refine_below: float | None
    flat_foot_parameters: list[float] | None


def _fake_sweep(monkeypatch, outcome):
    """``biped_gaits.study.sweeps`` with ``optimize`` replaced by ``outcome(speed, origin, source)``: the basin a start
    lands in and its cost (None where it fails), and optionally the status of a failure (default ``failed``);
    ``origin``: the start's basin, or a default start's name; ``source``: the start's speed (None for a default
    start). A result's parameters are ``[basin, speed]``. Returns the module and every call (``Call``)."""
    import importlib
    from types import SimpleNamespace

    module = importlib.import_module("biped_gaits.study.sweeps")
    calls = []

    def fake_optimize(robot, gait, speed, start=None, starts=None, solver="optim", refine_below=None,
                      flat_foot_parameters=None, **options):
        origin, source = (str(start[0]), float(start[1])) if start is not None else (starts[0], None)
        calls.append(Call(speed, origin, gait, refine_below,
                          None if flat_foot_parameters is None else list(flat_foot_parameters)))
        basin, cost, *failure = outcome(speed, origin, source)
        status = "optimal" if cost is not None else (failure or ["failed"])[0]
        return SimpleNamespace(optimal=cost is not None, status=status, cost=cost or 1e9, speed=speed, gait=gait,
                               parameters=[basin, speed])

    monkeypatch.setattr(module, "optimize", fake_optimize)
    return module, calls


def test_a_sweep_starts_at_its_anchor_and_runs_the_portfolio_every_k_speeds(monkeypatch, table3):
    """From the anchor (0.9 m/s on table3) up, then down; the default starts alone at the anchor and at every
    2nd speed from it (``portfolio_every=2``), continuation from the carried optimum everywhere else."""
    from biped_gaits.options import DEFAULT_STARTS

    module, calls = _fake_sweep(monkeypatch, lambda speed, origin, source: ("A", speed))
    speeds = [round(0.1 * i, 1) for i in range(1, 16)]
    assert speeds[module.anchor_index(table3, speeds)] == 0.9
    module.sweep_gait(table3, 4, speeds, consistent=False, portfolio_every=2)
    portfolio = [call.speed for call in calls if call.origin != "A"]
    assert DEFAULT_STARTS == 2
    assert portfolio == [0.9] * 2 + [1.1] * 2 + [1.3] * 2 + [1.5] * 2 + [0.7] * 2 + [0.5] * 2 + [0.3] * 2 + [0.1] * 2
    assert [call.speed for call in calls][:6] == [0.9, 0.9, 1.0, 1.1, 1.1, 1.1]
    assert [call.speed for call in calls if call.origin == "A"].count(0.1) == 1
    assert len(calls) == len(speeds) - 1 + len(portfolio)


def test_by_default_a_sweep_is_never_dearer_than_the_default_starts_at_any_speed(monkeypatch, table3):
    """Issue 26 point 5: the default starts run at every speed (``PORTFOLIO_EVERY`` 1), so where continuation
    from the carried optimum lands in a dearer basin (B) than the default starts (A), the sweep keeps A's cost at
    every speed, as ``optimize`` alone would. (``benchmarks/sweep_vs_optimize.py`` and ``tests/test_readme.py``
    compare it with ``optimize`` itself.)"""
    from biped_gaits.options import DEFAULT_STARTS, PORTFOLIO_EVERY

    def outcome(speed, origin, source):
        return ("B", 1100.0 * speed) if source is not None else ("A", 1000.0 * speed)

    module, calls = _fake_sweep(monkeypatch, outcome)
    speeds = [round(0.1 * i, 1) for i in range(1, 16)]
    results = module.sweep_gait(table3, 4, speeds)
    assert PORTFOLIO_EVERY == 1
    assert all(sum(c.speed == speed and c.origin in ("flat_foot", "kinematic") for c in calls) >= DEFAULT_STARTS
               for speed in speeds)
    assert [(r.speed, r.cost) for r in results] == [(speed, 1000.0 * speed) for speed in speeds]


def test_the_runner_up_basin_is_carried_where_it_reaches_further(monkeypatch, table3):
    """At the anchor the flat-foot start lands in basin A (cheaper, up to 1.1 m/s), the kinematic one in B (up to
    1.4 m/s): the sweep carries both, and B takes over where A fails."""
    def outcome(speed, origin, source):
        basin = {"flat_foot": "A", "kinematic": "B"}.get(origin, origin)
        reach, cost = {"A": (1.1, 1.0), "B": (1.4, 2.0), "homotopy": (0.0, None)}.get(basin, (0.0, None))
        return basin, cost * speed if speed <= reach + 1e-9 and cost else None

    module, _ = _fake_sweep(monkeypatch, outcome)
    results = module.sweep_gait(table3, 4, [0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6], portfolio_every=0)
    assert [(r.speed, r.parameters[0]) for r in results if r.optimal] == [
        (0.9, "A"), (1.0, "A"), (1.1, "A"), (1.2, "B"), (1.3, "B"), (1.4, "B")]
    assert [r.optimal for r in results] == [True] * 6 + [False] * 2


def test_the_bar_chart_marks_a_capped_largest_speed(monkeypatch):
    import biped_gaits.viz.sweep_figures as figures

    drawn = []
    monkeypatch.setattr(figures, "save_figure", lambda figure, path: drawn.append(figure) or [])
    results = [GaitResult.load(p) for p in sorted(DATA.glob("table3_gait*.json"))]
    failed = replace(results[0], speed=0.6, status="infeasible")  # gait 1 bracketed, the others capped
    figures.maximum_speed([*results, failed], Path("unused"))
    axes = drawn[0].axes[0]
    hatches = {label.get_text(): bar.get_hatch() for label, bar in zip(axes.get_yticklabels(), axes.patches,
                                                                          strict=True)}
    assert hatches["1 flat, impact"] is None and hatches["4 toe, impact"] == "//"
    assert sum("capped" in text.get_text() for text in axes.texts) == 5


def test_the_consistency_pass_removes_a_spike_between_basins(monkeypatch, table3):
    """At 2 m/s every start but the faster neighbour's lands in basin B (twice basin A's cost): the passes up and
    down leave that spike, and re-solving from the neighbours' optima removes it."""
    cost = {"A": 1.0, "B": 2.0}

    def outcome(speed, origin, source):
        if source is not None:  # a neighbour's basin, except from the slower neighbour into 2 m/s
            basin = "B" if speed == 2.0 and source < speed else origin
        else:  # the portfolio
            basin = "B" if speed == 2.0 else "A"
        return basin, cost[basin] * speed

    module, _ = _fake_sweep(monkeypatch, outcome)
    spiky = module.sweep_gait(table3, 4, [1.0, 2.0, 3.0], consistent=False, portfolio_every=1)
    assert [r.parameters[0] for r in spiky] == ["A", "B", "A"]
    smooth = module.sweep_gait(table3, 4, [1.0, 2.0, 3.0], portfolio_every=1)
    assert [r.parameters[0] for r in smooth] == ["A", "A", "A"]


def test_the_way_up_ends_at_the_first_certified_infeasible_speed(monkeypatch, table3):
    """Past an optimal speed, one ``infeasible`` result (a converged violation minimization) ends the way up;
    two failures that are not certified do too (``GIVE_UP``)."""
    verdict = {}
    module, calls = _fake_sweep(monkeypatch, lambda speed, origin, source: (
        "A", None, verdict["past"]) if speed >= 2.0 else ("A", speed))

    def kinds(speed):
        return [call.origin == "A" for call in calls if call.speed == speed]

    verdict["past"] = "infeasible"
    assert [r.speed for r in module.sweep_gait(table3, 4, [1.0, 2.0, 3.0, 4.0, 5.0])] == [1.0, 2.0]
    # Where every carried basin is certified infeasible, the default starts are not tried.
    assert kinds(2.0) == [True]
    verdict["past"], calls[:] = "failed", []
    assert [r.speed for r in module.sweep_gait(table3, 4, [1.0, 2.0, 3.0, 4.0, 5.0])] == [1.0, 2.0, 3.0]
    assert kinds(2.0).count(False) == kinds(3.0).count(False) == 2


def test_only_a_start_that_can_be_kept_is_refined(monkeypatch, table3):
    """A default start's solve is refined only below the dearer of two basins found already, a consistency
    re-solve only below the current cost less ``CONSISTENCY`` (``optimize``'s ``refine_below``)."""
    def outcome(speed, origin, source):  # a basin is named by its cost; from a carried one, 3 more
        cost = {"flat_foot": 2.0, "kinematic": 3.0}.get(origin) or float(origin) + 3.0
        return str(cost), cost

    module, calls = _fake_sweep(monkeypatch, outcome)
    module.sweep_gait(table3, 4, [1.0, 2.0], portfolio_every=1)
    made = [(call.speed, call.origin, call.refine_below) for call in calls]
    # The anchor's two default starts, refined (fewer than two basins before them); at 2 m/s the two carried basins
    # (5 and 6), the flat-foot start refined below 6, the kinematic one below 5 (the flat-foot optimum, 2, and 5
    # are kept then); the consistency pass re-solves 1 m/s from 2 m/s's optimum, refined below 0.995 × 2.
    assert made[:2] == [(1.0, "flat_foot", None), (1.0, "kinematic", None)]
    assert made[2:6] == [(2.0, "2.0", None), (2.0, "3.0", None), (2.0, "flat_foot", 6.0), (2.0, "kinematic", 5.0)]
    assert made[6:] == [(1.0, "2.0", pytest.approx((1.0 - module.CONSISTENCY) * 2.0))]


def test_a_toe_gait_starts_once_its_flat_foot_gait_of_the_same_store_has_ended():
    """Tasks (robot, gait, speeds, directory, record, options): gait 4 waits for gait 1 of its own store."""
    import importlib

    module = importlib.import_module("biped_gaits.study.sweeps")
    tasks = module._in_order([("r", gait, [], store, {}, {}) for store in ("a", "b") for gait in (4, 1, 6)])
    assert [(task[3], task[1]) for task in tasks] == [("a", 6), ("b", 6), ("a", 1), ("b", 1), ("a", 4), ("b", 4)]
    assert module._waits_for(tasks) == [None, None, None, None, 2, 3]
    submitted = []

    class Done:
        def ready(self):
            return True

        def get(self):
            return None

    def submit(task, stage):
        submitted.append((task[3], task[1], stage))
        return Done()

    module._run_stages(tasks, submit, lambda: None, capacity=2)
    assert len(submitted) == 4 * len(tasks)
    for store in ("a", "b"):
        assert submitted.index((store, 4, "anchor")) > submitted.index((store, 1, "consistent"))
    assert submitted.index(("a", 6, "anchor")) < submitted.index(("a", 1, "anchor"))  # gait 3 is not swept
    # Two at a time, the first task's ready stages first: gait 6's ways before gait 1's anchors.
    assert submitted[:4] == [("a", 6, "anchor"), ("b", 6, "anchor"), ("a", 6, "up"), ("a", 6, "down")]


def test_the_flat_foot_start_embeds_the_sweeps_flat_foot_result(monkeypatch, table3):
    from types import SimpleNamespace

    module, calls = _fake_sweep(monkeypatch, lambda speed, origin, source: (1.0, 1.0))
    stored = {}
    store = SimpleNamespace(load=lambda gait, speed: stored.get((gait, speed)), basins=lambda gait, speed: [],
                            save=lambda *results: stored.update({(r.gait, r.speed): r for r in results}),
                            results=lambda gait=None: [r for r in stored.values() if gait in (None, r.gait)])
    module.sweep_gait(table3, 1, [1.0], store)
    module.sweep_gait(table3, 4, [1.0], store)
    made = [(call.gait, call.origin, call.flat_foot_parameters) for call in calls]
    assert (4, "flat_foot", [1.0, 1.0]) in made and (4, "kinematic", None) in made


def test_several_robots_share_one_pool_and_keep_their_stores(tmp_path):
    from biped_gaits.study.sweeps import sweep_robots

    folders = {"table3": tmp_path / "table3", "phema": tmp_path / "phema"}
    swept = sweep_robots(folders, [1], [0.5], workers=2, **OPTIONS)
    assert {robot: [(r.robot["name"], r.speed) for r in results] for robot, results in swept.items()} == {
        "table3": [("table3", 0.5)], "phema": [("phema", 0.5)]}
    for robot, folder in folders.items():
        assert [r.robot["name"] for r in Store(folder).results()] == [robot]


def test_the_stages_on_two_workers_give_the_results_of_one_process(tmp_path):
    """Table3's anchor is 0.9 m/s: the ways up (1.0) and down (0.8) run on the two workers side by side."""
    speeds = [0.8, 0.9, 1.0]
    pooled = sweep("table3", [1], speeds, tmp_path / "pooled", workers=2, **OPTIONS)
    alone = sweep_gait("table3", 1, speeds, **OPTIONS)
    assert [(r.speed, r.status) for r in pooled] == [(r.speed, r.status) for r in alone]
    for ours, theirs in zip(pooled, alone, strict=True):
        assert ours.cost == pytest.approx(theirs.cost, rel=1e-9)


# Faults (issue 38): each ends the sweep with one line and the command that resumes it, or is survived; nothing
# is written after the command has ended.

TINY = ["sweep", "--gaits", "1,2", "--speeds", "0.4:0.7:0.1", "--workers", "2", "--solver", "slsqp", "--samples",
        "5", "--grid", str(GRID), "--resolution", "0"]
"""A small sweep on two local workers (about 10 s in all on one core), to stop after its first result."""


def _started(command: list[str], out: Path, **options) -> subprocess.Popen:
    """The command line ``command`` running, once it has stored its first result in ``out``."""
    process = subprocess.Popen([*CLI, *command, "--out", str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True, **options)
    deadline = time.monotonic() + 120
    while not list(out.glob("gait*_*.json")) and time.monotonic() < deadline and process.poll() is None:
        time.sleep(0.05)
    assert list(out.glob("gait*_*.json")), process.communicate()
    return process


def _alive(pid: int) -> bool:
    """Whether process ``pid`` still runs (a zombie waiting for its reaper does not)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError):
        return False
    return state != "Z"


def _ended(pids: list[int], seconds: float = 5.0) -> bool:
    """Whether every process of ``pids`` has ended within ``seconds``."""
    deadline = time.monotonic() + seconds
    while any(_alive(pid) for pid in pids) and time.monotonic() < deadline:
        time.sleep(0.05)
    return not any(_alive(pid) for pid in pids)


def _nothing_written_after(out: Path, seconds: float = 2.0) -> list[str]:
    """The files of ``out``, once ``seconds`` have passed without any being added or changed."""
    def snapshot() -> list[tuple[str, int]]:
        return sorted((str(p.relative_to(out)), p.stat().st_mtime_ns) for p in out.rglob("*") if p.is_file())

    before = snapshot()
    time.sleep(seconds)
    assert snapshot() == before
    return [name for name, _ in before]


def _last_line(err: str) -> str:
    return err.replace("\r", "\n").strip().splitlines()[-1]


def test_sigterm_stops_the_workers_and_says_how_to_resume(tmp_path):
    """SIGTERM is handled as Ctrl-C: exit 143 (128 + SIGTERM), the resume command, the workers stopped."""
    out = tmp_path / "terminated"
    process = _started(TINY, out)
    workers = [int(pid) for pid in Path(f"/proc/{process.pid}/task/{process.pid}/children").read_text().split()]
    assert workers
    process.send_signal(signal.SIGTERM)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 143 and "Traceback" not in err, err
    last = _last_line(err)
    assert last.startswith("biped-gaits: terminated (SIGTERM) (results kept in") and last.endswith(
        f"--resolution 0 --out {out} --resume"), last
    assert _ended(workers)
    assert ".lock" not in _nothing_written_after(out)


def test_the_workers_die_with_a_killed_sweep_and_write_nothing_more(tmp_path):
    """kill -9 of the sweep's main process: its pool workers end with it (PR_SET_PDEATHSIG), where they ran on
    and wrote into --out for ever."""
    out = tmp_path / "killed"
    process = _started(TINY, out)
    workers = [int(pid) for pid in Path(f"/proc/{process.pid}/task/{process.pid}/children").read_text().split()]
    assert workers
    process.send_signal(signal.SIGKILL)
    process.communicate(timeout=60)
    assert _ended(workers)
    _nothing_written_after(out)


def test_a_second_writer_of_a_sweep_folder_is_refused_with_the_first_ones_pid(tmp_path):
    from biped_gaits.study.lock import SweepFolderLocked, SweepLock

    with SweepLock(tmp_path / "held") as lock:
        with pytest.raises(SweepFolderLocked, match=rf"is being written by another sweep \(pid {os.getpid()} on "):
            sweep("table3", [1], SPEEDS, lock.directory, **OPTIONS)
        run = subprocess.run([*CLI, "sweep", "--gaits", "1", "--out", str(lock.directory)], capture_output=True,
                             text=True)
        assert run.returncode == 2 and len(run.stderr.strip().splitlines()) == 1, run.stderr
        assert f"another sweep (pid {os.getpid()} on" in run.stderr
    assert not (tmp_path / "held" / ".lock").exists()  # released


def test_two_identical_sweeps_started_together_run_once(tmp_path):
    out = tmp_path / "twice"
    first = _started(TINY, out)
    second = subprocess.run([*CLI, *TINY, "--out", str(out), "--resume"], capture_output=True, text=True)
    assert second.returncode == 2 and f"another sweep (pid {first.pid} on" in second.stderr, second.stderr
    first.send_signal(signal.SIGINT)
    first.communicate(timeout=60)


def test_a_worker_of_a_sweep_that_has_ended_writes_nothing(tmp_path):
    """A worker that outlives its sweep (a Dask worker whose scheduler was lost) checks the lock before each
    write: the lock file gone, or another run's, it writes nothing."""
    from biped_gaits.errors import SweepStopped
    from biped_gaits.study.lock import SweepLock

    result = GaitResult.load(DATA / "table3_gait1_0.5.json")
    with SweepLock(tmp_path) as lock:
        Store(tmp_path, run=lock.run).save(result)  # the sweep runs: written
        with pytest.raises(SweepStopped, match="has ended"):
            Store(tmp_path, run="another run").save(result)
    (tmp_path / result_name(1, 0.5)).unlink()
    with pytest.raises(SweepStopped, match="has ended"):
        Store(tmp_path, run=lock.run).save(result)
    assert not list(tmp_path.glob("gait*.json"))


def _a_store_of_one_file(folder: Path) -> tuple[Store, dict]:
    """A sweep folder holding table3's gait 1 at 0.5 m/s of tests/data (210 samples, a 20-point grid, optim)."""
    made_with = {"solvers": ("optim",), "output_samples": 210, "options": GaitOptions()}
    store = Store(folder, sweep_record(load_robot("table3"), [1], [0.5], made_with))
    store.claim()
    store.save(GaitResult.load(DATA / "table3_gait1_0.5.json"))
    return store, made_with


def test_a_damaged_index_is_rebuilt_from_the_files_before_a_resume_is_compared(tmp_path):
    """With index.json damaged, the files' own options are compared: --samples 30 --grid 10 over files made with
    210 and 20 is refused, naming both; the options they were made with are accepted and the index rewritten."""
    store, made_with = _a_store_of_one_file(tmp_path)
    (tmp_path / "index.json").write_text('{"sweep": {"robot"')  # damaged
    asked = {**made_with, "output_samples": 30, "options": GaitOptions(samples=10)}
    with pytest.raises(SweepFolderError, match=r"index.json is damaged, and its result files say: gait1_0.5.json was "
                                               r"made with --grid 20, here 10, --samples 210, here 30"):
        Store(tmp_path, sweep_record(load_robot("table3"), [1], [0.5], asked)).claim()
    assert (tmp_path / "index.json").read_text() == '{"sweep": {"robot"'  # nothing written
    Store(tmp_path, store.sweep).claim()
    assert json.loads((tmp_path / "index.json").read_text())["sweep"] == store.sweep


def test_a_result_edited_in_a_sweep_folder_is_refused_naming_its_file(tmp_path):
    _a_store_of_one_file(tmp_path)
    path = tmp_path / "gait1_0.5.json"
    document = json.loads(path.read_text())
    document["speed"] = 0.6
    path.write_text(json.dumps(document))
    with pytest.raises(ResultFileError, match=r"gait1_0.5.json' holds gait 1 at 0.6 m/s, not what its name says"):
        Store(tmp_path).results()


def _disk_full_after(monkeypatch, writes: int) -> None:
    """``Path.write_text`` (how the toolkit's files are written) finds the disk full after ``writes`` writes: a
    part of the file written, then ENOSPC, as a real full disk gives."""
    original, done = Path.write_text, []

    def write_text(self, text, *arguments, **options):
        done.append(self)
        if len(done) > writes:
            original(self, text[:100], *arguments, **options)
            raise OSError(28, "No space left on device")
        return original(self, text, *arguments, **options)

    monkeypatch.setattr(Path, "write_text", write_text)


def test_a_full_disk_leaves_no_partial_file_and_no_runner_up_without_its_result(tmp_path, monkeypatch):
    from biped_gaits.errors import DiskFull

    result = GaitResult.load(DATA / "table3_gait1_0.5.json")
    _disk_full_after(monkeypatch, 1)
    with pytest.raises(DiskFull, match=rf"no space left on the disk of '{tmp_path}' \(the file system at /"):
        Store(tmp_path).save(result, runner_up=result)  # the runner-up is written, its result is not
    assert [p for p in tmp_path.rglob("*") if p.is_file()] == []


def test_a_sweep_on_a_full_disk_ends_with_one_line_naming_the_folder_and_the_resume_command(tmp_path, monkeypatch,
                                                                                           capsys):
    from biped_gaits.cli import main

    out = tmp_path / "full"
    _disk_full_after(monkeypatch, 1)  # the index is written, the first result is not
    assert main([*TINY[:2], "1", "--speeds", "0.5", "--workers", "1", *TINY[7:], "--out", str(out)]) == 5
    err = capsys.readouterr().err
    assert "Traceback" not in err
    last = _last_line(err)
    assert last.startswith(f"biped-gaits: error: no space left on the disk of '{out}") and last.endswith(
        f"--resolution 0 --out {out} --resume"), last
    assert [p.name for p in out.rglob("*") if p.is_file()] == ["index.json"]  # no partial file, no lock left


def test_a_figure_on_a_full_disk_is_no_partial_file(tmp_path, monkeypatch, capsys):
    """``plot`` (and ``report``) write each figure atomically: a full disk leaves no 0-byte PNG."""
    from matplotlib.figure import Figure

    from biped_gaits.cli import main

    def savefig(self, path, **options):
        Path(path).write_bytes(b"")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(Figure, "savefig", savefig)
    assert main(["plot", str(DATA / "table3_gait1_0.5.json"), "--out", str(tmp_path)]) == 5
    assert _last_line(capsys.readouterr().err).startswith(f"biped-gaits: error: no space left on the disk of "
                                                          f"'{tmp_path}'")
    assert list(tmp_path.iterdir()) == []


class _Cluster(NamedTuple):
    """A Dask scheduler and one worker as processes of their own, on 127.0.0.1."""

    scheduler: subprocess.Popen
    worker: subprocess.Popen
    address: str


def _dask_cluster(folder: Path) -> _Cluster:
    """Start a scheduler (127.0.0.1, a free port) and one worker without a nanny (killed, it is not restarted)."""
    file = folder / "scheduler.json"
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
    scheduler = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                                  "--port", "0", "--no-dashboard", "--scheduler-file", str(file)], **quiet)
    deadline = time.monotonic() + 60
    while not file.is_file() and time.monotonic() < deadline:
        time.sleep(0.1)
    address = json.loads(file.read_text())["address"]
    worker = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", address, "--nthreads", "1",
                               "--no-nanny", "--no-dashboard", "--host", "127.0.0.1", "--death-timeout", "60"],
                              **quiet)
    return _Cluster(scheduler, worker, address)


def _stopped(cluster: _Cluster) -> None:
    for process in (cluster.worker, cluster.scheduler):
        if process.poll() is None:
            process.kill()
        process.wait()


@pytest.mark.parametrize("lost", ["scheduler", "worker"])
def test_a_lost_dask_cluster_ends_the_sweep_with_one_line_and_the_resume_command(tmp_path, lost):
    """The scheduler killed, or the only worker (with ``--worker-timeout 2``): exit 4, one line with the resume
    command, no traceback, and nothing written after the command ended (a Dask worker whose scheduler is gone
    goes on solving its stage, but its writes are refused: ``lock.still_running``)."""
    cluster = _dask_cluster(tmp_path)
    out = tmp_path / "dask"
    try:
        process = _started([*TINY[:5], "--scheduler", cluster.address, "--worker-timeout", "2", *TINY[7:]], out)
        (cluster.scheduler if lost == "scheduler" else cluster.worker).kill()
        _, err = process.communicate(timeout=90)
        assert process.returncode == 4 and "Traceback" not in err, err
        *progress, last = err.strip().splitlines()  # in a log, one line per stored result, then the error
        assert all(re.fullmatch(r"sweep table3: \d+ of \d+ results stored in .*", line) for line in progress), progress
        lines = [last]
        reason = "the Dask scheduler at " if lost == "scheduler" else "has had no worker for 2 s (--worker-timeout)"
        assert reason in lines[0] and lines[0].endswith(f"--out {out} --resume"), lines[0]
        assert ".lock" not in _nothing_written_after(out, 3.0)
    finally:
        _stopped(cluster)


def test_a_gather_that_the_clients_closing_ended_is_not_reported_by_asyncio(caplog):
    """After a lost cluster, asyncio's "exception never retrieved" of distributed's AllExit (a stage's result gather
    that the client's closing ended) prints no traceback, even once the sweep has restored the loggers' levels;
    another exception still does."""
    from distributed.client import AllExit

    from biped_gaits.study.sweeps import _CLOSED_GATHER_FILTER

    logger = logging.getLogger("asyncio")
    logger.addFilter(_CLOSED_GATHER_FILTER)
    with caplog.at_level(logging.ERROR, logger="asyncio"):
        for error in (AllExit(), RuntimeError("a real one")):
            try:
                raise error
            except Exception:
                logger.error("Task exception was never retrieved", exc_info=True)
    assert [record.exc_info[0] for record in caplog.records] == [RuntimeError]


def test_a_sweep_into_a_log_prints_one_line_per_stored_result(tmp_path):
    """stderr redirected to a file: no progress bar, one line for each result stored as it is stored."""
    out = tmp_path / "logged"
    with open(tmp_path / "log", "w") as log:
        run = subprocess.run([*CLI, *TINY[:2], "1", "--speeds", "0.5,0.55", "--workers", "1", *TINY[7:], "--out",
                              str(out)], stderr=log, stdout=subprocess.PIPE, text=True)
    assert run.returncode == 0
    lines = (tmp_path / "log").read_text().splitlines()
    assert lines[:2] == [f"sweep table3: {n} of 2 results stored in {out}" for n in (1, 2)], lines
    assert "\r" not in (tmp_path / "log").read_text()


def test_report_on_a_full_disk_is_one_line(tmp_path, monkeypatch, capsys):
    """Whatever writes a file, a full disk is one line and exit 5 (here ``report``'s REPORT.md)."""
    from biped_gaits.cli import main

    for path in sorted(DATA.glob("table3_gait*.json")):
        result = GaitResult.load(path)
        result.save(tmp_path / result_name(result.gait, result.speed))
    original = Path.write_text

    def write_text(self, text, *arguments, **options):
        if self.name.startswith(".REPORT.md."):  # its temporary file (files.replaced_atomically): a part written
            original(self, text[:10], *arguments, **options)
            raise OSError(28, "No space left on device", str(self))
        return original(self, text, *arguments, **options)

    monkeypatch.setattr(Path, "write_text", write_text)
    assert main(["report", str(tmp_path), "--out", str(tmp_path / "report")]) == 5
    err = capsys.readouterr().err
    assert err.startswith(f"biped-gaits: error: no space left on the disk of '{tmp_path / 'report'}'") and \
        len(err.strip().splitlines()) == 1, err
    assert not [p.name for p in (tmp_path / "report").iterdir() if "REPORT" in p.name]  # no partial report


def test_a_sweep_folder_whose_index_names_a_missing_file_is_refused(tmp_path, capsys):
    from biped_gaits.cli import main

    _a_store_of_one_file(tmp_path)
    index = json.loads((tmp_path / "index.json").read_text())
    index["results"].append({**index["results"][0], "speed": 1.3, "file": "gait1_1.3.json"})
    (tmp_path / "index.json").write_text(json.dumps(index))
    with pytest.raises(ResultFileError, match=r"index.json' names gait1_1.3.json, which the folder does not hold"):
        Store(tmp_path).results()
    assert main(["report", str(tmp_path), "--out", str(tmp_path / "report")]) == 2
    assert "names gait1_1.3.json, which the folder does not hold" in capsys.readouterr().err
