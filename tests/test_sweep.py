"""Sweeps: continuation over speed, the store, and a killed run resumed to the same results."""

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from biped_gaits.options import GaitOptions
from biped_gaits.sweep import Store, parse_speeds, sweep, sweep_gait

SPEEDS = [0.5, 0.55]
GRID = 8
OPTIONS = {"solvers": ("slsqp",), "samples": 5, "options": GaitOptions(samples=GRID)}


def test_parse_speeds():
    assert parse_speeds("0.1:0.5:0.1") == [0.1, 0.2, 0.3, 0.4, 0.5]
    assert parse_speeds("0.3,0.7") == [0.3, 0.7]
    with pytest.raises(ValueError, match="START:STOP:STEP"):
        parse_speeds("1:0:0.1")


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

    resumed = sweep("table3", [1], SPEEDS, killed, **OPTIONS)
    assert [(r.speed, r.status) for r in resumed] == [(r.speed, r.status) for r in reference]
    for ours, theirs in zip(resumed, reference, strict=True):
        assert ours.cost == pytest.approx(theirs.cost, rel=1e-9)
        assert ours.parameters == pytest.approx(theirs.parameters, rel=1e-9, abs=1e-12)
    assert len(Store(killed).results()) == len(SPEEDS)


def test_cli_sweep_refuses_to_overwrite_without_resume(tmp_path):
    (tmp_path / "gait1_0.500.json").write_text("{}")
    run = subprocess.run([sys.executable, "-m", "biped_gaits.cli", "sweep", "--out", str(tmp_path)],
                         capture_output=True, text=True)
    assert run.returncode == 2 and "--resume" in run.stderr


def test_report_and_figures_of_a_store(tmp_path):
    from biped_gaits.result import GaitResult
    from biped_gaits.sweep import result_name
    from viz.report import write_report

    data = Path(__file__).parent / "data"
    for path in sorted(data.glob("table3_gait*.json")):
        result = GaitResult.load(path)
        result.save(tmp_path / result_name(result.gait, result.speed))
    results = Store(tmp_path).results()
    report = write_report(results, tmp_path / "report").read_text()
    assert "## Maximum speed per gait" in report and "4 toe, impact" in report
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
        sweep("table3", [1], [0.5], tmp_path, scheduler="tcp://127.0.0.1:9", **OPTIONS)


def test_sweep_refines_the_largest_speed_past_the_fastest_optimal_one(tmp_path):
    store = Store(tmp_path)
    results = sweep_gait("table3", 1, [1.1, 1.4], store, resolution=0.1, **OPTIONS)
    speeds = [r.speed for r in results]
    assert speeds[0] == 1.1 and speeds[-1] == 1.4 and len(speeds) > 2, speeds  # midpoints were solved and kept
    assert results[0].optimal and not results[-1].optimal
    reached = max(r.speed for r in results if r.optimal)
    failed_above = min(r.speed for r in results if not r.optimal and r.speed > reached)
    assert failed_above - reached <= 0.1 + 1e-9
    assert sorted(r.speed for r in store.results()) == speeds


def test_the_portfolio_is_compared_with_the_neighbour_on_the_way_up(monkeypatch):
    """With ``compare`` one optimize call gets the neighbour's start and the portfolio's first start (it keeps the
    cheaper optimum); without, the neighbour alone; without a neighbour, the portfolio alone."""
    import importlib
    from types import SimpleNamespace

    module = importlib.import_module("biped_gaits.sweep")  # `biped_gaits.sweep` is the function
    calls = []

    def fake_optimize(robot, gait, speed, start=None, starts=None, solver="optim", **options):
        calls.append((start is not None, starts))
        return SimpleNamespace(optimal=True, cost=1.0, parameters=[0.0])

    monkeypatch.setattr(module, "optimize", fake_optimize)
    neighbour = SimpleNamespace(optimal=True, parameters=[0.0])
    module.solve_with_continuation(None, 4, 1.2, neighbour, compare=True)
    module.solve_with_continuation(None, 4, 1.2, neighbour)
    module.solve_with_continuation(None, 4, 1.2, None)
    assert calls == [(True, 2), (True, 1), (False, 1)]
