"""CPU time of one half-step evaluation, compiled core against Python reference, beside Pinocchio's floor.

For each gait of table3 at its headline speed, the point is an optimum (``optimize(..., starts=["kinematic"])``,
about 15 s for the six gaits, or ``--points`` from an earlier ``--save``). Every kind below is timed with
``time.process_time`` (CPU time: the machine may be shared), the kinds of a gait in turn, five calls of each a round,
``--repeats`` calls of each, so that the machine's changes of speed fall on all of them alike (the floors measure
their own pass in C++); the median of each is printed, with numpy's BLAS on one thread as ``optimize`` runs it
(else its idle threads' spinning counts in the CPU time):

* ``values``: what the NLP reads at a point, the core's one call (``CompiledHalfStep(x)``, ``core/src/gaits.cpp``);
* ``tangents``: the same with ``tangents = diag(half_width)``, as ``GaitProblem.derivatives`` asks it: the
  gradients, the inequalities' Jacobian and the criterion's Gauss–Newton matrix;
* ``py values``, ``py tangents``: ``half_step(robot, gait, x, options)``, without and with those tangents, with the
  Python reference alone (``BIPED_GAITS_EVALUATION=python``; its Jacobian and Gauss–Newton matrix not assembled);
* ``phases``: what the NLP read before the one call, in the same run: ``half_step`` with tangents orchestrated in
  Python over the core's phase calls, then its inequalities, gradient, Jacobian and Gauss–Newton matrix assembled
  by ``HalfStep``'s methods (``nlp_reads``); ``1 call/phases`` the one call's CPU over it;
* ``floor``: what Pinocchio alone needs for the same samples: per sample ``rnea``, ``computeRNEADerivatives``,
  ``computeJointJacobians``, two foot ``getFrameJacobian`` and ``computeCentroidalMomentum``, at as many random
  states as the evaluation has samples (its phases' grid points), called from Python (``py floor``) and in a C++
  loop on the same model and states (``C++ floor``, the core's ``floor``, ``core/src/floor.cpp``);
  ``×C++ floor`` is the evaluation with tangents over the C++ floor, ``×py floor`` over the Python one;
* ``core calls``: the Pinocchio calls that the core's own flat foot makes at each sample with derivatives
  (``_core.flat_foot_calls``: the held frame's Jacobian, drift and acceleration partials, the swing points'
  Jacobians, the kinematics' and the inverse dynamics' derivatives), in the same C++ loop over the same states,
  and ``calls/floor`` their ratio to the C++ floor: the part of the evaluation that is Pinocchio's own work.

With ``--samples 5 10 20 40 80``, the one call with derivatives is also timed with that many grid points per phase
(``GaitOptions(samples=N)``, the same parameters), and a line through those times splits it into a fixed part per
call (its value at no samples) and a part per sample.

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
from threadpoolctl import threadpool_limits

from biped_gaits import Biped, GaitProblem, load_robot, optimize
from biped_gaits.motion import _core, compiled
from biped_gaits.motion.gaits import CompiledHalfStep, HalfStep, half_step
from biped_gaits.options import GaitOptions
from biped_gaits.robot.paper_robots import HEADLINE_SPEEDS

SPEEDS = HEADLINE_SPEEDS


def cpu_median(call: Callable[[], Any], repeats: int) -> float:
    """Median CPU time of ``call()`` over ``repeats`` runs (one warm-up run first), s."""
    return interleaved({"call": timed(call)}, repeats)["call"]


def timed(call: Callable[[], Any]) -> Callable[[], float]:
    """``call`` as a function that returns the CPU seconds it took."""
    def run() -> float:
        began = time.process_time()
        call()
        return time.process_time() - began
    return run


BLOCK = 5
"""Calls of one kind in a row in ``interleaved``: the later ones find the caches as a loop of that kind leaves them."""


def interleaved(kinds: dict[str, Callable[[], float]], repeats: int) -> dict[str, float]:
    """The median seconds of each kind (a function that returns the seconds it took) over ``repeats`` calls, the
    kinds in turn ``BLOCK`` calls at a time after one warm-up round: the machine's changes of speed fall on all of
    them alike."""
    for kind in kinds.values():
        kind()
    times: dict[str, list[float]] = {name: [] for name in kinds}
    for _ in range(max(1, repeats // BLOCK)):
        for name, kind in kinds.items():
            times[name] += [kind() for _ in range(BLOCK)]
    return {name: statistics.median(values) for name, values in times.items()}


def with_reference(call: Callable[[], Any]) -> Callable[[], Any]:
    """``call`` with the Python reference in use (``BIPED_GAITS_EVALUATION=python``)."""
    def run() -> Any:
        compiled.use("python")
        try:
            return call()
        finally:
            compiled.use("compiled")
    return run


def floor_states(robot: Biped, samples: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``samples`` random states near the neutral configuration: q, v, a (samples, 9) each."""
    model = robot.model
    rng = np.random.default_rng(0)
    q = pin.neutral(model) + 0.1 * rng.standard_normal((samples, model.nq))
    return q, rng.standard_normal((samples, model.nv)), rng.standard_normal((samples, model.nv))


def nlp_reads(evaluate: Callable[[], HalfStep]) -> None:
    """What ``GaitProblem`` read of a half step with tangents before the one call: its values and derivatives."""
    step = evaluate()
    step.inequalities(), step.cost_gradient(), step.duration_gradient(), step.inequality_jacobian()
    step.cost_gauss_newton()


def floors(robot: Biped, samples: int) -> dict[str, Callable[[], float]]:
    """Pinocchio's calls that any evaluation with derivatives needs, at ``samples`` states, each a function that
    returns the CPU seconds of one pass (``interleaved``'s kinds).

    From Python (``py floor``), then in the C++ loop of the core (``C++ floor``, ``_core.floor``), on the same model
    and states; last, the calls that the core's flat foot makes there (``core calls``, ``_core.flat_foot_calls``,
    stance on the left foot).
    """
    model, data = robot.model, robot.data
    q, v, a = floor_states(robot, samples)
    feet = (robot.legs["left"].toe_frame, robot.legs["right"].toe_frame)
    world = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    swing = robot.legs["right"]

    def calls() -> None:
        for qk, vk, ak in zip(q, v, a, strict=True):
            pin.rnea(model, data, qk, vk, ak)
            pin.computeRNEADerivatives(model, data, qk, vk, ak)
            pin.computeJointJacobians(model, data, qk)
            for frame in feet:
                pin.getFrameJacobian(model, data, frame, world)
            pin.computeCentroidalMomentum(model, data, qk, vk)

    return {"py floor": timed(calls), "C++ floor": lambda: _core.floor(model, data, list(feet), q, v, a, 1),
            "core calls": lambda: _core.flat_foot_calls(model, data, robot.legs["left"].toe_frame,
                                                        [swing.toe_frame, swing.heel_frame], q, v, a, 1)}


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
    print("CPU ms per evaluation (median); values: without derivatives, tangents: with them; floor: Pinocchio's calls"
          " alone for the same samples, from Python and from C++")
    print(f"{'gait':>4} {'samples':>7} {'values':>8} {'py values':>9} {'tangents':>9} {'py tangents':>11}"
          f" {'phases':>7} {'1 call/phases':>13} {'py floor':>8} {'C++ floor':>9} {'×py floor':>9} {'×C++ floor':>10}"
          f" {'speed-up':>8} {'core calls':>10} {'calls/floor':>11}")
    for gait, x in points.items():
        problem = GaitProblem(robot, gait, SPEEDS[gait])
        seed = np.diag(problem.half_width)
        one_call = CompiledHalfStep(robot, gait, problem.options, problem.grids)
        values = partial(half_step, robot, gait, x, problem.options)
        tangents = partial(values, tangents=seed)
        samples = sum(len(phase.t) for phase in values().phases)
        kinds = {"values": timed(partial(one_call, x)), "tangents": timed(partial(one_call, x, seed)),
                 "phases": timed(partial(nlp_reads, tangents)), "py values": timed(with_reference(values)),
                 "py tangents": timed(with_reference(tangents)), **floors(robot, samples)}
        t = interleaved(kinds, arguments.repeats)
        core_values, core_tangents, phases, py_values, py_tangents = (
            t["values"], t["tangents"], t["phases"], t["py values"], t["py tangents"])
        python_floor, core_floor, core_calls = t["py floor"], t["C++ floor"], t["core calls"]
        print(f"{gait:4d} {samples:7d} {1e3 * core_values:8.2f} {1e3 * py_values:9.2f} {1e3 * core_tangents:9.2f}"
              f" {1e3 * py_tangents:11.2f} {1e3 * phases:7.2f} {core_tangents / phases:13.2f}"
              f" {1e3 * python_floor:8.2f} {1e3 * core_floor:9.3f}"
              f" {core_tangents / python_floor:9.1f} {core_tangents / core_floor:10.1f}"
              f" {py_tangents / core_tangents:8.1f} {1e3 * core_calls:10.3f} {core_calls / core_floor:11.2f}")
    if arguments.samples:
        print_sample_split(robot, points, arguments.samples, arguments.repeats)
    return 0


def print_sample_split(robot: Biped, points: dict[int, np.ndarray], samples: list[int], repeats: int) -> None:
    """The evaluation with derivatives at each number of ``samples`` per phase, and a line's fit through them."""
    default = GaitOptions().samples
    print("\nthe one call with derivatives, CPU ms at N grid points per phase; fixed = the fit's value at none")
    print(f"{'gait':>4} " + " ".join(f"{f'N={n}':>8}" for n in samples)
          + f" {'fixed ms':>9} {'µs/sample':>10} {f'fixed at N={default}':>15}")
    for gait, x in points.items():
        times = []
        for count in samples:
            options = GaitOptions(samples=count)
            problem = GaitProblem(robot, gait, SPEEDS[gait], options)
            one_call = CompiledHalfStep(robot, gait, options, problem.grids)
            times.append(cpu_median(partial(one_call, x, np.diag(problem.half_width)), repeats))
        slope, intercept = np.polyfit(samples, times, 1)
        at_default = intercept + slope * default
        print(f"{gait:4d} " + " ".join(f"{1e3 * t:8.2f}" for t in times)
              + f" {1e3 * intercept:9.2f} {1e6 * slope:10.1f} {intercept / at_default:15.0%}")


if __name__ == "__main__":
    with threadpool_limits(limits=1, user_api="blas"):
        sys.exit(main())
