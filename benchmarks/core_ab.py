"""One compiled core against another, the rest of the checkout the same: the evaluation's CPU time per gait.

    cp "$(python -c 'import biped_gaits.motion._core as m; print(m.__file__)')" /tmp/core_before.so  # before
    # ... change core/, rebuild (pip install, or cmake --build and copy the module into the package) ...
    python benchmarks/core_ab.py /tmp/core_before.so --pairs 4

Each pair runs two processes in turn: one with ``biped_gaits.motion._core`` loaded from the file given ("before"),
one with the installed core ("after"). Each times the evaluation with derivatives that ``GaitProblem.derivatives``
asks (the core's one call, ``CompiledHalfStep``; with ``--half-step``, ``half_step`` over the core's phase calls, for
a core from before the one call) at each gait's headline optimum of table3, CPU time, median of ``--repeats``
after 10 calls outside the figure, numpy's BLAS on one thread. The optima come from ``--points`` (a file of
``benchmarks/evaluation.py --save``) or are found first with the installed core. Prints, per gait, the median over
the pairs of each and their ratio: alternated in one session, the ratio is the figure, whatever the machine's load.

For a change outside the core, time one process at a time, alternating the two checkouts (``git stash``):

    python benchmarks/core_ab.py - --child installed --points POINTS.npz    # prints the six medians, ms
"""

from __future__ import annotations

import argparse
import importlib.util
import statistics
import subprocess
import sys
import tempfile
import time
from functools import partial
from pathlib import Path

import numpy as np

from biped_gaits.robot.paper_robots import HEADLINE_SPEEDS

SPEEDS = HEADLINE_SPEEDS


def load_core(path: str) -> None:
    """Make the module at ``path`` the package's compiled core, before anything imports the installed one."""
    import pinocchio  # noqa: F401  (loads the libraries the module links: its RPATH may not reach them from path)

    spec = importlib.util.spec_from_file_location("biped_gaits.motion._core", path)
    assert spec is not None and spec.loader is not None, path
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    import biped_gaits.motion

    biped_gaits.motion._core = module  # type: ignore[attr-defined]


def child(core: str, points: str, repeats: int, phases: bool) -> None:
    """Print the median CPU ms of an evaluation with derivatives per gait, with ``core`` (a path, or installed):
    the one call, or with ``phases`` ``half_step``."""
    if core != "installed":
        load_core(core)
    from threadpoolctl import threadpool_limits

    from biped_gaits import GaitProblem, load_robot
    from biped_gaits.motion.gaits import CompiledHalfStep, half_step

    robot, stored = load_robot("table3"), np.load(points)
    medians = []
    with threadpool_limits(limits=1, user_api="blas"):
        for gait, speed in SPEEDS.items():
            problem = GaitProblem(robot, gait, speed)
            x, seed = stored[str(gait)], np.diag(problem.half_width)
            one_call = CompiledHalfStep(robot, gait, problem.options, problem.grids)
            evaluate = (partial(half_step, robot, gait, x, problem.options, tangents=seed) if phases
                        else partial(one_call, x, seed))
            for _ in range(10):
                evaluate()
            times = []
            for _ in range(repeats):
                began = time.process_time()
                evaluate()
                times.append(time.process_time() - began)
            medians.append(1e3 * statistics.median(times))
    print(" ".join(f"{m:.4f}" for m in medians))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("before", help="the compiled core to compare with (a _core*.so file)")
    parser.add_argument("--pairs", type=int, default=4, help="alternated pairs of processes")
    parser.add_argument("--repeats", type=int, default=100, help="timed evaluations a gait in each process")
    parser.add_argument("--points", help="the optima from benchmarks/evaluation.py --save, instead of optimizing")
    parser.add_argument("--child", help="time in this process alone, with the core at this path or 'installed'")
    parser.add_argument("--half-step", action="store_true",
                        help="time half_step over the core's phases (a core from before the one call)")
    arguments = parser.parse_args()
    if arguments.child:
        if arguments.points is None:
            parser.error("--child needs --points (benchmarks/evaluation.py --save FILE writes them)")
        child(arguments.child, arguments.points, arguments.repeats, arguments.half_step)
        return 0
    with tempfile.TemporaryDirectory() as folder:
        points = arguments.points
        if points is None:
            from biped_gaits import optimize

            points = str(Path(folder) / "points.npz")
            np.savez(points, **{str(g): np.asarray(optimize("table3", g, v, starts=["kinematic"]).parameters)
                                for g, v in SPEEDS.items()})
        runs: dict[str, list[list[float]]] = {"before": [], "after": []}
        for _ in range(arguments.pairs):
            for name, core in (("before", arguments.before), ("after", "installed")):
                out = subprocess.run([sys.executable, __file__, arguments.before, "--child", core, "--points", points,
                                      "--repeats", str(arguments.repeats),
                                      *(["--half-step"] if arguments.half_step else [])],
                                     check=True, capture_output=True, text=True).stdout
                runs[name].append([float(v) for v in out.split()])
    before, after = ([statistics.median(column) for column in zip(*runs[name], strict=True)]
                     for name in ("before", "after"))
    print(f"CPU ms of an evaluation with derivatives, median of {arguments.pairs} alternated pairs of processes")
    print(f"{'gait':>4} {'before':>8} {'after':>8} {'after/before':>12}")
    for gait, old, new in zip(SPEEDS, before, after, strict=True):
        print(f"{gait:4d} {old:8.3f} {new:8.3f} {new / old:12.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
