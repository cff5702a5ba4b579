"""Start-up: what a process pays before and around its first solve, against the issue-30 targets.

Every figure is the median over --runs fresh interpreters, each run of a command paired with a run of the floor
``python -c "import pinocchio, numpy"`` in the same loop (so a busy moment moves both):

- ``import biped_gaits``, ``biped-gaits --help`` and an argument error: the whole process (targets 0.5, 0.4 and
  0.5 s);
- ``biped-gaits optimize --gait G --speed V --out F``: its wall time minus the ``solver.time_s`` written in F,
  minus the floor (target: at most 0.2 s), for gait 2 at 0.4 m/s, gait 6 at 1.2 m/s and a user URDF (table3's
  files copied under another name, loaded by path: every check of a user's URDF runs);
- in a process that has imported Pinocchio: the first ``optimize`` call's wall time minus its ``time_s``
  (target 0.2 s), and ``load_robot`` of a shipped robot and of a user URDF, the import of ``biped_gaits.robot.biped``
  included (target 0.1 s each).

Every command runs as a user's would: with the bytecode cache on (an installed package has its ``.pyc`` files;
an editable one writes them on first use), whatever ``PYTHONDONTWRITEBYTECODE`` says here, and after one
warm-up run that writes them (a checkout without them pays about 0.1 s once per process until then).

Exit 1 when a median misses its target.

usage: python benchmarks/startup.py [--runs 5]
"""

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from importlib import resources
from pathlib import Path

FLOOR = [sys.executable, "-c", "import pinocchio, numpy"]
FLOOR_LABEL = 'floor: python -c "import pinocchio, numpy"'
CLI = [sys.executable, "-m", "biped_gaits.cli"]
PROCESS_STARTS = {
    "import biped_gaits": ([sys.executable, "-c", "import biped_gaits"], 0.5),
    "biped-gaits --help": ([*CLI, "--help"], 0.4),
    "biped-gaits optimize --gait 7": ([*CLI, "optimize", "--gait", "7"], 0.5),
}
"""Label: (command, target median wall time in s)."""
SOLVES = {"gait 2 at 0.4 m/s": ["--gait", "2", "--speed", "0.4"],
          "gait 6 at 1.2 m/s": ["--gait", "6", "--speed", "1.2"]}
"""Label: the ``optimize`` arguments of a CLI start-up figure (table3)."""
SOLVE_TARGET = 0.2
"""Largest wall time minus ``solver.time_s`` above the floor, s."""
LOAD_TARGET = 0.1
"""Largest ``load_robot`` time with Pinocchio imported, s."""
IN_PROCESS = """
import time, pinocchio, numpy
began = time.perf_counter()
from biped_gaits import load_robot
load_robot({robot!r})
loaded = time.perf_counter() - began
import biped_gaits
began = time.perf_counter()
result = biped_gaits.optimize({robot!r}, gait=2, speed=0.4)
print(loaded, time.perf_counter() - began - result.solver["time_s"])
"""
"""Prints the first ``load_robot``'s time and the first ``optimize`` call's wall time minus its ``time_s``, s."""


ENVIRONMENT = {name: value for name, value in os.environ.items() if name != "PYTHONDONTWRITEBYTECODE"}
"""The commands' environment: the bytecode cache on."""


def wall(command: list[str]) -> float:
    """Wall time of one run of ``command``, s (its output discarded)."""
    began = time.perf_counter()
    subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False, env=ENVIRONMENT)
    return time.perf_counter() - began


def overhead(arguments: list[str], out: Path) -> float:
    """Wall time of one ``biped-gaits optimize ARGUMENTS --out OUT`` minus the ``solver.time_s`` it writes, s."""
    out.unlink(missing_ok=True)
    seconds = wall([*CLI, "optimize", *arguments, "--out", str(out), "--force"])
    return seconds - json.loads(out.read_text())["solver"]["time_s"]


def user_urdf(folder: Path) -> Path:
    """table3's URDF and TOML copied as ``my_biped``: loaded by path, as a user's robot."""
    shipped = resources.files("biped_gaits.urdf")
    for suffix in (".urdf", ".toml"):
        shutil.copyfile(str(shipped / f"table3{suffix}"), folder / f"my_biped{suffix}")
    return folder / "my_biped.urdf"


def report(label: str, value: float, target: float, over: list[str]) -> None:
    """Print one figure against its target; remember it when over."""
    verdict = "ok" if value <= target else "OVER"
    print(f"{label:58} {value:8.3f} {target:8.2f}  {verdict}")
    if verdict == "OVER":
        over.append(label)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=int, default=5, help="runs of each command (the median is reported)")
    runs = parser.parse_args().runs
    over: list[str] = []
    floors: list[float] = []
    print(f"{'figure (median of ' + str(runs) + ' runs, s)':58} {'value':>8} {'target':>8}")
    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(scratch)
        urdf = user_urdf(folder)
        overhead(["--gait", "2", "--speed", "0.4"], folder / "result.json")  # the warm-up: writes the .pyc files
        for label, (command, target) in PROCESS_STARTS.items():
            report(label, statistics.median(wall(command) for _ in range(runs)), target, over)
        solves = {**SOLVES, "gait 2 at 0.4 m/s, user URDF": ["--robot", str(urdf), "--gait", "2", "--speed", "0.4"]}
        for label, arguments in solves.items():
            above = []
            for _ in range(runs):
                floor = wall(FLOOR)
                floors.append(floor)
                above.append(overhead(arguments, folder / "result.json") - floor)
            report(f"optimize {label}: wall - solver.time_s - floor", statistics.median(above), SOLVE_TARGET, over)
        for label, robot in (("table3", "table3"), ("user URDF", str(urdf))):
            figures = [subprocess.run([sys.executable, "-c", IN_PROCESS.format(robot=robot)], capture_output=True,
                                      text=True, check=True, cwd=folder, env=ENVIRONMENT).stdout.split()
                       for _ in range(runs)]
            report(f"pinocchio imported: load_robot({label})", statistics.median(float(f[0]) for f in figures),
                   LOAD_TARGET, over)
            report(f"pinocchio imported: first optimize({label}, 2, 0.4) - time_s",
                   statistics.median(float(f[1]) for f in figures), SOLVE_TARGET, over)
    print(f"{FLOOR_LABEL:58} {statistics.median(floors):8.3f}")
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
