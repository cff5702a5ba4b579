"""Issue 28's newcomer's list, each point that a test can tell: Ctrl-C at start-up, the resume guard, bounded and
early-checked arguments, --version, --help, degrees in errors, refused overwrites, a truncated file, the verdict
of ``check``, the warning of ``play``, the ``[names]`` hint, and the README's synopsis of every option."""

import importlib
import os
import re
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import pytest

from biped_gaits.audit.verify import Check
from biped_gaits.cli import main, parser
from biped_gaits.errors import RobotDescriptionError
from biped_gaits.motion import compiled
from biped_gaits.solve.result import GaitResult

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "tests" / "data" / "table3_gait1_0.5.json"
HEAVY = ("pinocchio", "scipy", "yourdfpy", "trimesh", "matplotlib", "meshcat")


@pytest.fixture
def here(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


@pytest.fixture
def solved(monkeypatch):
    """``optimize`` replaced by the reference result (gait 1 at 0.5 m/s on table3): no solve."""
    module = importlib.import_module("biped_gaits.solve.optimize")
    monkeypatch.setattr(module, "optimize", lambda *a, **k: GaitResult.load(REFERENCE))


@pytest.mark.parametrize("delay", [0.3, 0.5, 1.0, 2.0])
def test_ctrl_c_during_start_up_stops_without_a_file_or_a_traceback(here, delay):
    """Point 1: SIGINT during the start-up and the solve ends the command with 130, nothing written, no traceback.

    (Before ``biped_gaits.cli`` has been imported, in the interpreter's first tenths of a second, Python's own
    KeyboardInterrupt traceback is printed, as for any Python program.)
    """
    command = [sys.executable, "-m", "biped_gaits.cli", "optimize", "--gait", "6", "--speed", "1.2", "--out", "f.json"]
    # The Python evaluation keeps the solve running past the last delay (the compiled core ends it in about 2 s).
    environment = os.environ | {compiled.VARIABLE: "python"}
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=environment)
    time.sleep(delay)
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130, err
    assert not (here / "f.json").exists() and "Traceback" not in err, err


@pytest.mark.parametrize("folder", ["missing", "empty"])
def test_resume_refuses_a_folder_without_a_sweep(here, capsys, folder):
    """Point 2."""
    (here / "empty").mkdir()
    assert main(["sweep", "--out", folder, "--resume"]) == 2
    assert f"--resume: '{folder}' holds no sweep to continue" in capsys.readouterr().err


@pytest.mark.parametrize("arguments", [
    ["optimize", "--gait", "7"], ["optimize", "--speed", "0"], ["optimize", "--speed", "nan"],
    ["optimize", "--speed", "inf"], ["optimize", "--samples", "0"], ["optimize", "--samples", "100000"],
    ["optimize", "--starts", "0"], ["check", str(REFERENCE), "--samples", "100000"],
])
def test_argument_errors_answer_at_once_before_any_work(here, arguments):
    """Points 3 and 4: one line, exit 2, before any heavy module is imported or any file written.

    How long that takes is a figure of ``benchmarks/startup.py``, not of a test (a loaded machine slows it).
    """
    probe = (f"import sys\nfrom biped_gaits.cli import main\ncode = main({arguments!r})\n"
             f"print(code, ' '.join(m for m in {HEAVY!r} if m in sys.modules))")
    run = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    assert run.stdout.split() == ["2"], (run.stdout, run.stderr)
    assert len(run.stderr.strip().splitlines()) == 1 and "optimizing" not in run.stderr, run.stderr
    assert list(here.iterdir()) == []


def test_the_same_fewest_samples_in_optimize_and_check(here, capsys):
    """Point 11: 2 output samples per phase are refused by both (the cost does not re-check on 2), 3 are not."""
    assert main(["optimize", "--samples", "2"]) == 2
    assert main(["check", str(REFERENCE), "--samples", "2"]) == 2
    first, second = capsys.readouterr().err.strip().splitlines()
    assert first == second == "biped-gaits: error: --samples 2: give 3 to 1000 output samples per phase (the " \
                              "dense check uses 200)"


def test_no_progress_updates_in_a_redirected_log(here, solved, capsys):
    """Point 7: the spinner's carriage returns are for a terminal only."""
    assert main(["optimize", "--gait", "1", "--speed", "0.5", "--out", "g.json"]) == 0
    err = capsys.readouterr().err
    assert "\r" not in err and "optimizing" not in err


def test_the_leading_start_is_read_across_forked_processes():
    """Point 7: a start running in a forked child posts to the board; the parent shows the leading start."""
    import multiprocessing

    from biped_gaits.solve.live import Board

    shown = []
    board = Board(["homotopy", "kinematic"], shown.append)
    child = multiprocessing.get_context("fork").Process(target=board.post, args=("kinematic", 3, 700.0, 0.0))
    child.start()
    child.join()
    assert shown == []  # a child does not show
    board.post("homotopy", 5, 900.0, 0.0)
    board.post("homotopy", 6, 650.0, 0.2)  # cheaper but infeasible: the feasible one leads
    assert [(s.start, s.iteration, s.cost) for s in shown] == [("kinematic", 3, 700.0)] * 2
    assert str(shown[0]) == "kinematic start: iteration 3, cost 700 N² m s, violation 0"


def test_optimize_reports_the_leading_starts_iterations():
    """Point 7: ``optimize(progress=)`` is called at each iteration with the start, its cost and violation; the
    last report is the cheapest start's optimum."""
    from biped_gaits import optimize

    shown = []
    result = optimize("table3", gait=2, speed=0.4, workers=1, progress=shown.append)
    assert len(shown) > 10 and {s.start for s in shown} <= {"homotopy", "kinematic", "slower", "faster", "refinement"}
    cheapest = min((a for a in result.solver["attempts"] if a["status"] == "optimal"), key=lambda a: a["cost"])
    assert shown[-1].cost == pytest.approx(cheapest["cost"], rel=1e-9)  # two starts may tie: either leads
    assert shown[-1].violation <= 1e-6


def test_version(capsys):
    """Point 8."""
    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0 and re.fullmatch(r"biped-gaits \d+\.\d+\.\d+\S*\n", capsys.readouterr().out)


def _subcommands():
    top = parser()
    return next(a for a in top._actions if a.dest == "command").choices


def test_help_shows_each_default_once_and_no_empty_one():
    """Point 9."""
    for name, command in _subcommands().items():
        text = " ".join(command.format_help().split())
        assert "(default: None)" not in text and "(default: [])" not in text and "(default: False)" not in text, name
        formatter = command._get_formatter()
        for action in command._actions:
            if "default" in (action.help or ""):  # the help names its default: none added
                assert formatter._get_help_string(action) == action.help, f"{name} {action.dest}"


def test_joint_range_errors_speak_degrees(capsys):
    """Point 10."""
    assert main(["optimize", "--joint-range", "knee=10:5"]) == 2
    assert "the lower end 10° must be below the upper end 5°" in capsys.readouterr().err


@pytest.mark.parametrize(("content", "says"), [
    ("hello", "holds something that is not a result file"),
    ("table3_gait4_1.2.json", "holds the optimal gait 4 of table3 at 1.2 m/s, not gait 1 of table3 at 0.5 m/s"),
])
def test_out_refuses_what_is_not_this_gait_unless_forced(here, solved, capsys, content, says):
    """Point 12: refused before any work, naming what the file holds; --force replaces it."""
    source = ROOT / "tests" / "data" / content
    (here / "f.json").write_text(source.read_text() if source.is_file() else content)
    arguments = ["optimize", "--gait", "1", "--speed", "0.5", "--out", "f.json"]
    assert main(arguments) == 2
    assert says in capsys.readouterr().err
    assert main([*arguments, "--force"]) == 0 and GaitResult.load(here / "f.json").gait == 1


def test_check_says_a_truncated_file_is_truncated(here, capsys):
    """Point 13."""
    (here / "cut.json").write_text(REFERENCE.read_text()[:20000])
    assert main(["check", "cut.json"]) == 2
    err = capsys.readouterr().err
    assert "is not complete JSON" in err and "truncated?" in err and "delimiter" not in err


def test_check_gives_a_verdict_that_puts_physics_and_constraints_apart(here, monkeypatch, capsys):
    """Point 14: a result whose physics holds but whose constraints fail gets a verdict saying so, and exit 1."""
    replace(GaitResult.load(REFERENCE), status="infeasible", message="too fast").save(here / "fast.json")
    failing = Check(violations={"torque": -0.1, "clearance": 0.618})
    monkeypatch.setattr(importlib.import_module("biped_gaits.audit.verify"), "check_result", lambda result: failing)
    assert main(["check", "fast.json"]) == 1
    verdict = capsys.readouterr().out.strip().splitlines()[-1]
    assert verdict == ("verdict: the physics holds; the constraints FAIL (status infeasible): this is not a gait "
                       "the robot can walk")


def test_play_warns_of_a_result_that_is_not_optimal(here, capsys):
    """Point 14: ``play`` says so before it shows a motion that may break its constraints."""
    replace(GaitResult.load(REFERENCE), status="infeasible", message="too fast").save(here / "fast.json")
    assert main(["play", "fast.json", "--html", "fast.html"]) == 0
    assert "fast.json is not an optimal gait (status infeasible: too fast)" in capsys.readouterr().err


def test_a_urdf_with_another_root_link_is_told_where_to_map_it(here):
    """Point 15: the message names NAME.toml, its [names] table and the line to write."""
    from importlib import resources

    from biped_gaits import load_robot

    text = (resources.files("biped_gaits.urdf") / "table3.urdf").read_text()
    (here / "mine.urdf").write_text(text.replace('"torso"', '"base"'))
    with pytest.raises(RobotDescriptionError, match=r'mine\.toml beside the URDF, a table \[names\] with the line '
                                                    r'torso = "base"'):
        load_robot(here / "mine.urdf")


def test_the_readme_synopsis_lists_every_option():
    """Point 18: every option of every command is in the README's command-line synopsis."""
    readme = (ROOT / "README.md").read_text()
    synopsis = re.search(r"## Command line\n\n```\n(.*?)```", readme, re.S)
    assert synopsis, "README.md has no synopsis under '## Command line'"
    blocks = re.split(r"\n(?=biped-gaits )", synopsis.group(1))
    for name, command in _subcommands().items():
        block = next((b for b in blocks if b.startswith(f"biped-gaits {name} ")), None)
        assert block, f"the synopsis has no line for {name}"
        for action in command._actions:
            option = max(action.option_strings, key=len, default=None)
            if option and option != "--help":
                assert option in block, f"{name}: {option} missing from the README's synopsis"
