"""The toe-rotation gaits at low speeds from the command line, with no start given.

    python benchmarks/low_speeds.py                       # table3, gaits 4, 5, 6, 0.2 to 1.0 m/s
    python benchmarks/low_speeds.py --robot rabbit --speeds 0.2,0.6
    python benchmarks/low_speeds.py --min-toe-rotation 0        # without the floor on the toe rotation

Runs ``biped-gaits optimize --gait G --speed V`` for each case (a fresh process, as a user would) and prints
its status, cost, the start that won, and the wall time of the call.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--robot", default="table3")
    parser.add_argument("--gaits", default="4,5,6")
    parser.add_argument("--speeds", default="0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9,1.0")
    parser.add_argument("--min-toe-rotation", help="passed to biped-gaits optimize, s (default: the CLI's)")
    arguments = parser.parse_args()
    optimal = total = 0
    print(f"{'gait':>4} {'speed':>5} {'status':>16} {'cost':>9} {'start':>10} {'optimal starts':>14} {'wall s':>7}")
    with tempfile.TemporaryDirectory() as folder:
        for gait in (int(g) for g in arguments.gaits.split(",")):
            for speed in (float(v) for v in arguments.speeds.split(",")):
                out = Path(folder) / f"gait{gait}_{speed}.json"
                began = time.perf_counter()
                run = subprocess.run([sys.executable, "-m", "biped_gaits.cli", "optimize", "--robot", arguments.robot,
                                      "--gait", str(gait), "--speed", str(speed), "--out", str(out),
                                      *(["--min-toe-rotation", arguments.min_toe_rotation]
                                        if arguments.min_toe_rotation else [])],
                                     capture_output=True, text=True)
                wall = time.perf_counter() - began
                result = json.loads(out.read_text()) if out.is_file() else None
                total += 1
                if result is None:
                    print(f"{gait:>4} {speed:>5} {'no result':>16} exit {run.returncode}: {run.stderr.strip()[:80]}")
                    continue
                optimal += result["status"] == "optimal"
                starts = result["solver"]["starts"]
                print(f"{gait:>4} {speed:>5} {result['status']:>16} {result['cost']:9.1f} "
                      f"{result['solver']['start']:>10} {starts['optimal']:>6} of {starts['tried']:<5} {wall:7.1f}",
                      flush=True)
    print(f"{optimal} of {total} optimal")


if __name__ == "__main__":
    main()
