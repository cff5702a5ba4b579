"""Issue 38's newcomer's list, each point a test can tell: names the README uses, paths, a missing child link,
absurd values refused before solving, option names, conflicts, ``--force``, ``reduce`` of a non-biped, the
figures' legend, ``play`` under signals, the wording."""

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from biped_gaits.cli import main

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "tests" / "data" / "table3_gait1_0.5.json"
CLI = [sys.executable, "-m", "biped_gaits.cli"]


def test_every_name_the_readme_imports_from_biped_gaits_is_there():
    import biped_gaits

    for name in ("GaitOptions", "GaitResult", "GaitProblem", "load_robot", "optimize", "sweep", "check_result",
                 "explain"):
        assert name in biped_gaits.__all__ and getattr(biped_gaits, name) is not None, name


@pytest.mark.parametrize("option", ["--out", "--html"])
def test_an_output_path_creates_its_last_folder_at_most(tmp_path, capsys, option):
    target = tmp_path / "missing" / "sub" / ("r.json" if option == "--out" else "x.html")
    assert main(["optimize", "--gait", "1", "--speed", "0.5", option, str(target)]) == 2
    assert f"the folder '{tmp_path / 'missing'}' does not exist" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("signal_number, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143),
                                                  (signal.SIGKILL, -signal.SIGKILL)])
def test_play_stops_its_meshcat_server_on_ctrl_c_sigterm_and_kill(tmp_path, signal_number, code):
    process = subprocess.Popen([*CLI, "play", str(REFERENCE)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True)
    deadline, children = time.monotonic() + 60, []
    while not children and time.monotonic() < deadline:
        time.sleep(0.2)
        children = Path(f"/proc/{process.pid}/task/{process.pid}/children").read_text().split()
    time.sleep(1.0)  # the server started and the page shown
    process.send_signal(signal_number)
    _, err = process.communicate(timeout=60)
    assert process.returncode == code and "Traceback" not in err, err
    deadline = time.monotonic() + 10  # a busy machine: the server takes its time to end
    while any(_alive(int(pid)) for pid in children) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not any(_alive(int(pid)) for pid in children)


def _alive(pid: int) -> bool:
    """Whether process ``pid`` still runs (a zombie waiting for its reaper does not)."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False


def test_a_joint_whose_child_link_is_missing_is_named(tmp_path):
    from biped_gaits import RobotDescriptionError, load_robot

    text = (ROOT / "urdf" / "table3.urdf").read_text()
    start = text.index('<link name="left_tibia"')
    end = text.index("</link>", start) + len("</link>")
    path = tmp_path / "broken.urdf"
    path.write_text(text[:start] + text[end:])
    with pytest.raises(RobotDescriptionError, match=r"joint 'left_knee' names the child link 'left_tibia', which the "
                                                    r"URDF does not have"):
        load_robot(str(path))


def test_reduce_says_a_quadruped_is_not_a_biped(tmp_path, capsys):
    assert main(["reduce", "solo12", "--out", str(tmp_path / "solo")]) == 2
    err = capsys.readouterr().err
    assert "this robot is not a biped: 4 legs reach the ground" in err and "axis axis" not in err


def test_reduce_writes_its_files_readable_by_all(tmp_path, capsys):
    assert main(["reduce", "romeo", "--out", str(tmp_path)]) == 0
    written = sorted(tmp_path.iterdir())
    assert [p.suffix for p in written] == [".toml", ".urdf"]
    assert all(p.stat().st_mode & 0o777 == 0o644 for p in written)


@pytest.mark.parametrize(("arguments", "says"), [
    (["optimize", "--speed", "1e9"], "speed 1e+09 m/s: gait 6 of table3 cannot walk faster than 10.2 m/s, its longest "
                                     "step (1.05 m) in its shortest half step (0.103 s)"),
    (["optimize", "--min-toe-rotation", "5"], "min_toe_rotation 5 s (--min-toe-rotation): longer than any phase may "
                                              "last (max_phase_duration 2 s)"),
    (["sweep", "--gaits", "1", "--speeds", "0.5,40"], "speeds up to 40 m/s: gait 1 of table3 cannot walk faster than "
                                                      "21 m/s"),
])
def test_absurd_values_are_refused_before_solving_with_the_bound(tmp_path, capsys, arguments, says):
    began = time.monotonic()
    assert main([*arguments, "--out", str(tmp_path / "out")]) == 2
    assert says in capsys.readouterr().err
    assert time.monotonic() - began < 5 and list(tmp_path.iterdir()) == []


def test_conflicting_options_are_refused_or_said(capsys):
    assert main(["optimize", "--preset", "straight-knees", "--joint-range", "knee=10:"]) == 2
    assert "--joint-range knee=... and --preset straight-knees both set the range of 'knee'" in capsys.readouterr().err


def test_more_starts_than_a_gait_has_are_said(monkeypatch):
    """``--starts 100000`` runs every start there is, and says how many (a warning, one line on the command line)."""
    from biped_gaits import optimize
    from biped_gaits.errors import BipedGaitsWarning
    from biped_gaits.solve import optimize as module

    class Solved(Exception):
        """Raised instead of solving: the warning comes before."""

    def attempt(*arguments, **options):
        raise Solved

    monkeypatch.setattr(module, "_attempt", attempt)
    with pytest.warns(BipedGaitsWarning, match=r"starts 100000: gait 1 has \d+ starts; all \d+ are tried"):
        with pytest.raises(Solved):
            optimize("table3", 1, 0.5, starts=100000, workers=1)


def test_an_optimum_made_with_other_options_is_replaced_only_with_force(tmp_path, capsys):
    out = tmp_path / "g1.json"
    out.write_text(REFERENCE.read_text())
    assert main(["optimize", "--gait", "1", "--speed", "0.5", "--grid", "10", "--out", str(out)]) == 2
    assert "made with other options (--grid 20 there, 10 here)" in capsys.readouterr().err
    assert out.read_text() == REFERENCE.read_text()


def test_the_limit_labels_are_inside_the_axes_where_the_legend_cannot_hide_them():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from biped_gaits.viz.figures import _limit_lines, outside_legend

    figure, axes = plt.subplots()
    axes.plot([0, 1], [0, 100], label="left_hip")
    _limit_lines(axes, {"left_hip": 150.0, "left_knee": 170.0}, {"left_hip": "hip", "left_knee": "knee"}, "N m")
    outside_legend(axes)
    figure.canvas.draw()
    renderer = figure.canvas.get_renderer()
    legend = axes.get_legend().get_window_extent(renderer)
    box = axes.get_window_extent(renderer)
    labels = [text.get_window_extent(renderer) for text in axes.texts]
    assert len(labels) == 2
    assert all(box.x0 <= label.x0 and label.x1 <= box.x1 and not label.overlaps(legend) for label in labels)
    plt.close(figure)


def test_the_wording_points(capsys):
    """optimize --help lists --gait and --speed right after --robot; reduce --help is wrapped; μ has no stray
    space before its colon."""
    from biped_gaits.motion.limits import Limit
    from biped_gaits.solve.explanations import Binding, Explanation, format_explanation

    with pytest.raises(SystemExit):
        main(["optimize", "--help"])
    usage = capsys.readouterr().out
    assert usage.index("--robot") < usage.index("--gait") < usage.index("--speed") < usage.index("--samples")
    with pytest.raises(SystemExit):
        main(["reduce", "--help"])
    described = capsys.readouterr().out.split("\n\n")[1]  # after the usage: the description
    assert described.startswith("Reduce a humanoid") and max(len(line) for line in described.splitlines()) <= 80
    friction = Limit("friction", "friction", "friction coefficient μ", (), 0.6667, "", 1)
    text = format_explanation(Explanation([Binding(friction, [], 0.0, 1.0, -3.504, -0.5)], 1000.0, 1e-9))
    assert "friction coefficient μ 0.6667: -3.504 N² m s per unit" in text
