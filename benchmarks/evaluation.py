"""CPU time of one half-step evaluation, without and with derivatives, and its share in Pinocchio's calls.

For each gait of table3 at its headline speed, the point is an optimum (``optimize(..., starts=["kinematic"])``,
about 15 s for the six gaits, or ``--points`` from an earlier ``--save``). Each evaluation is timed alone with
``time.process_time`` (CPU time: the machine is shared) and the median of ``--repeats`` is printed:

* ``values``: ``half_step(robot, gait, x, options)``;
* ``tangents``: the same with ``tangents = diag(half_width)``, as ``GaitProblem.differentiate`` builds it;
* ``pin``: the Pinocchio calls of one such evaluation alone, replayed with the same arguments (recorded once by
  wrapping every function of the ``pinocchio`` module the package calls), and their share of the evaluation.
  Reads of ``data.oMf[...]`` and the like are not calls: they count as overhead.

With ``--samples 5 10 20 40 80``, the evaluation with derivatives is also timed with that many grid points per
phase (``GaitOptions(samples=N)``, the same parameters), and a line through those times splits it into a fixed
part per call (its value at no samples: Python's and numpy's per-call work) and a part per sample (the arithmetic
on the tangents and Pinocchio's calls).

usage: python benchmarks/evaluation.py [--repeats 60] [--gaits 1 4 6] [--points FILE.npz] [--save FILE.npz]
                                       [--samples 5 10 20 40 80]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections.abc import Callable
from functools import partial
from typing import Any

import numpy as np
import pinocchio as pin

from biped_gaits import Biped, GaitProblem, load_robot, optimize
from biped_gaits.gaits import half_step
from biped_gaits.options import GaitOptions

SPEEDS = {1: 0.5, 2: 0.4, 3: 0.7, 4: 1.2, 5: 1.2, 6: 1.2}
"""The headline speed of each gait, m/s."""


def cpu_median(call: Callable[[], Any], repeats: int) -> float:
    """Median CPU time of ``call()`` over ``repeats`` runs (one warm-up run first), s."""
    call()
    times = []
    for _ in range(repeats):
        began = time.process_time()
        call()
        times.append(time.process_time() - began)
    return statistics.median(times)


def recorded_calls(call: Callable[[], Any]) -> list[tuple[Callable[..., Any], tuple]]:
    """The Pinocchio functions ``call()`` calls, with copies of their array arguments, in order."""
    calls: list[tuple[Callable[..., Any], tuple]] = []
    originals = {name: getattr(pin, name) for name in dir(pin)
                 if not name.startswith("_") and str(type(getattr(pin, name))) == "<class 'Boost.Python.function'>"}

    def recorder(function: Callable[..., Any]) -> Callable[..., Any]:
        def recorded(*args: Any) -> Any:
            calls.append((function, tuple(a.copy() if isinstance(a, np.ndarray) else a for a in args)))
            return function(*args)
        return recorded

    for name, function in originals.items():
        setattr(pin, name, recorder(function))
    try:
        call()
    finally:
        for name, function in originals.items():
            setattr(pin, name, function)
    return calls


def replay(calls: list[tuple[Callable[..., Any], tuple]]) -> None:
    """Make the recorded calls again."""
    for function, args in calls:
        function(*args)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=60, help="timed evaluations of each kind (median)")
    parser.add_argument("--gaits", type=int, nargs="+", default=sorted(SPEEDS), help="gaits to time")
    parser.add_argument("--points", help="parameters per gait from --save, instead of optimizing")
    parser.add_argument("--save", help="write the optima's parameters to this .npz")
    parser.add_argument("--samples", type=int, nargs="+", help="also time the evaluation with derivatives at these "
                        "grid points per phase and split it into its fixed and per-sample parts")
    arguments = parser.parse_args()
    robot = load_robot("table3")
    stored = dict(np.load(arguments.points)) if arguments.points else {}
    points = {}
    for gait in arguments.gaits:
        points[gait] = (stored[str(gait)] if str(gait) in stored
                        else np.asarray(optimize(robot, gait, SPEEDS[gait], starts=["kinematic"]).parameters))
    if arguments.save:
        arrays: dict[str, Any] = {str(g): x for g, x in points.items()}
        np.savez(arguments.save, **arrays)
    print(f"{'gait':>4} {'values ms':>10} {'pin ms':>7} {'pin %':>6} {'tangents ms':>12} {'pin ms':>7} {'pin %':>6}"
          f" {'calls':>6}")
    for gait, x in points.items():
        problem = GaitProblem(robot, gait, SPEEDS[gait])
        values = partial(half_step, robot, gait, x, problem.options)
        tangents = partial(values, tangents=np.diag(problem.half_width))
        row = []
        for evaluation in (values, tangents):
            calls = recorded_calls(evaluation)
            total = cpu_median(evaluation, arguments.repeats)
            pinocchio = cpu_median(partial(replay, calls), arguments.repeats)
            row += [f"{1e3 * total:10.2f}", f"{1e3 * pinocchio:7.2f}", f"{100 * pinocchio / total:5.0f}%"]
        print(f"{gait:4d} {row[0]} {row[1]} {row[2]} {row[3]:>12} {row[4]} {row[5]} {len(calls):6d}")
    if arguments.samples:
        print_sample_split(robot, points, arguments.samples, arguments.repeats)
    return 0


def print_sample_split(robot: Biped, points: dict[int, np.ndarray], samples: list[int], repeats: int) -> None:
    """The evaluation with derivatives at each number of ``samples`` per phase, and a line's fit through them."""
    default = GaitOptions().samples
    print("\nwith derivatives, CPU ms at N grid points per phase; fixed = the fit's value at none")
    print(f"{'gait':>4} " + " ".join(f"{f'N={n}':>8}" for n in samples)
          + f" {'fixed ms':>9} {'µs/sample':>10} {f'fixed at N={default}':>15}")
    for gait, x in points.items():
        times = []
        for count in samples:
            options = GaitOptions(samples=count)
            problem = GaitProblem(robot, gait, SPEEDS[gait], options)
            times.append(cpu_median(partial(half_step, robot, gait, x, options,
                                            tangents=np.diag(problem.half_width)), repeats))
        slope, intercept = np.polyfit(samples, times, 1)
        at_default = intercept + slope * default
        print(f"{gait:4d} " + " ".join(f"{1e3 * t:8.2f}" for t in times)
              + f" {1e3 * intercept:9.2f} {1e6 * slope:10.1f} {intercept / at_default:15.0%}")


if __name__ == "__main__":
    sys.exit(main())
