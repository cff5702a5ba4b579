"""Start-up time: ``import biped_gaits``, ``biped-gaits --help`` and an argument error, against their targets.

Each command runs --runs times in a fresh interpreter; the median wall time is compared with its target (and
with an empty ``python -c pass``, the interpreter's own start). The heavy modules (Pinocchio, SciPy's
optimizers, yourdfpy and trimesh, matplotlib, meshcat, dask) are imported where they are used, not at start.
Exit 1 when a median exceeds its target.

usage: python benchmarks/startup.py [--runs 9]
"""

import argparse
import statistics
import subprocess
import sys
import time

COMMANDS = {
    "python -c pass": ([sys.executable, "-c", "pass"], None),
    "import biped_gaits": ([sys.executable, "-c", "import biped_gaits"], 0.5),
    "biped-gaits --help": ([sys.executable, "-m", "biped_gaits.cli", "--help"], 0.4),
    "biped-gaits optimize --gait x": ([sys.executable, "-m", "biped_gaits.cli", "optimize", "--gait", "x"], 0.4),
}
"""Label: (command, target median in s or None)."""


def median_time(command: list[str], runs: int) -> float:
    """Median wall time of ``runs`` runs of ``command``, s (its output discarded)."""
    times = []
    for _ in range(runs):
        began = time.perf_counter()
        subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
        times.append(time.perf_counter() - began)
    return statistics.median(times)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=int, default=9, help="runs of each command (the median is reported)")
    runs = parser.parse_args().runs
    over = []
    print(f"{'command':32} {'median s':>9} {'target s':>9}")
    for label, (command, target) in COMMANDS.items():
        seconds = median_time(command, runs)
        verdict = "" if target is None else ("ok" if seconds <= target else "OVER")
        print(f"{label:32} {seconds:9.3f} {'' if target is None else f'{target:9.2f}':>9}  {verdict}")
        if verdict == "OVER":
            over.append(label)
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
