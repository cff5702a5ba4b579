"""Benchmark: optim's two QP engines, the least-distance solver (``qp_solver="nnls"``) and ProxQP ("proxsuite").

Run from the repository root: ``python benchmarks/qp_engines.py [--runs 3]``.

The six headline cases of table3 (gait 1 at 0.5, 2 at 0.4, 3 at 0.7, 4 at 1.2, 5 at 1.2, 6 at 1.2 m/s) are
posed as ``biped_gaits.optimize`` poses them (``_solve`` with exact derivatives: the Gauss–Newton matrix as
the known part of the Hessian, ``tol=1e-6``, ``feasibility_tol`` 1e-8, bounds ±1), from the start of the
solve whose result ``optimize`` reports: the phase-1 start (``smallest_violation`` of the kinematic guess),
or, where the default engine's solve from there does not end optimal (gait 5: the iteration limit), the
violation minimized again from where it stopped, as ``optimize`` retries. BLAS runs on one thread; each run
solves each case with both engines back to back in this process, so that their time ratio holds on a
shared machine. Per case: status,
iterations, cost, QP time (``Result.qp_time_s``, the median over the runs), total time and the QPs' share of
it, whether the runs of an engine took the same path (iterations and cost to the last bit), and the cost
difference. Then the Hock–Schittkowski library (tests/optim) at ``tol=1e-8`` with both engines.

``--calls``: instead, the six headline ``optimize`` calls whole (the default starts in turn, ``workers=1``, then
the refinement), the two engines in turn, gait by gait, in this one process: per call the wall time of each, their
costs and the ratio.
"""

from __future__ import annotations

import argparse
import statistics
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from threadpoolctl import threadpool_limits

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from biped_gaits.optim.options import QP_SOLVERS

from biped_gaits import load_robot, optim
from biped_gaits.robot.paper_robots import HEADLINE_SPEEDS
from biped_gaits.solve.optimize import (
    FEASIBILITY_TOLERANCE,
    PHASE_ONE_ITERATIONS,
    _largest_violation,
    smallest_violation,
)
from biped_gaits.solve.problem import GaitProblem
from tests.optim.hs_problems import LIBRARY

CASES = tuple(HEADLINE_SPEEDS.items())
"""(gait, speed in m/s) of the headline cases, table3."""
SOLVE_OPTIONS: dict[str, Any] = {"tol": 1e-6, "max_iter": 300, "feasibility_tol": FEASIBILITY_TOLERANCE * 1e-2,
                                 "hessian_scaling": False}
"""The options ``biped_gaits.solve.optimize._solve`` gives ``optim.solve`` with exact derivatives."""
COST_RTOL = 1e-3
"""Largest relative cost difference between the engines that counts as the same optimum."""
HS_TOL = 1e-8
HS_OBJECTIVE_RTOL = 1e-6
HS_FEASIBILITY_TOL = 1e-8


@dataclass(frozen=True)
class Run:
    """One solve: status, iterations, cost (scaled criterion), QP time and total time in seconds."""

    status: str
    nit: int
    fun: float
    qp_time_s: float
    time_s: float


def pose(gait: int, speed: float) -> tuple[optim.Problem, np.ndarray]:
    """The NLP of ``biped_gaits.optimize`` for ``gait`` of table3 at ``speed`` and the start (see the module)."""
    problem = GaitProblem(load_robot("table3"), gait, speed)
    problem.differentiate_every_evaluation = True
    nlp = problem.nlp()
    y0 = problem.initial_guess()
    if _largest_violation(problem, y0) > FEASIBILITY_TOLERANCE:
        first = smallest_violation(problem, y0, PHASE_ONE_ITERATIONS, exact=True)
        if first[1] <= FEASIBILITY_TOLERANCE:
            y0 = first[0]
    result = optim.solve(nlp, y0, **SOLVE_OPTIONS)
    if result.status != "optimal":
        retry = smallest_violation(problem, result.x, PHASE_ONE_ITERATIONS, exact=True)
        if retry[1] <= FEASIBILITY_TOLERANCE:
            y0 = retry[0]
    return nlp, y0


def solve(nlp: optim.Problem, y0: np.ndarray, engine: str) -> Run:
    """``biped_gaits.solve.optimize._solve``'s call of ``optim.solve``, with ``qp_solver=engine``."""
    result = optim.solve(nlp, y0, qp_solver=engine, **SOLVE_OPTIONS)
    return Run(result.status, result.nit, result.fun, result.qp_time_s, result.time_s)


def gait_table(runs: int) -> bool:
    """Print the gait cases' table; True when every check holds."""
    print(f"{'case':8} {'engine':9} {'status':8} {'iter':>4} {'cost':>12} {'QP s':>6} {'total s':>7} {'QP %':>5} "
          f"{'same path':>9} {'cost diff':>9} {'time ratio':>10}")
    good = True
    for gait, speed in CASES:
        with threadpool_limits(limits=1, user_api="blas"):
            nlp, y0 = pose(gait, speed)
            results: dict[str, list[Run]] = {engine: [] for engine in QP_SOLVERS}
            for _ in range(runs):
                for engine in QP_SOLVERS:
                    results[engine].append(solve(nlp, y0, engine))
        reference = results["nnls"][0]
        total = {engine: statistics.median(r.time_s for r in rs) for engine, rs in results.items()}
        for engine, rs in results.items():
            first = rs[0]
            same = all((r.status, r.nit, r.fun) == (first.status, first.nit, first.fun) for r in rs)
            diff = (first.fun - reference.fun) / abs(reference.fun)
            qp = statistics.median(r.qp_time_s for r in rs)
            ok = same and first.status == "optimal" and abs(diff) <= COST_RTOL
            good &= ok
            print(f"{gait}@{speed:<6} {engine:9} {first.status:8} {first.nit:4d} {first.fun:12.8f} {qp:6.2f} "
                  f"{total[engine]:7.2f} {100 * qp / total[engine]:5.0f} {'yes' if same else 'NO':>9} "
                  f"{100 * diff:+8.4f}% {total[engine] / total['nnls']:10.2f}{'' if ok else '  <- check fails'}")
    return good


def hs_table() -> bool:
    """Print the HS library's results at ``HS_TOL`` per engine; True when both solve every problem."""
    good = True
    for engine in QP_SOLVERS:
        failed = []
        for hs in LIBRARY:
            result = optim.solve(hs.problem(), np.array(hs.x0), tol=HS_TOL, qp_solver=engine)
            if not (result.status == "optimal" and result.max_violation <= HS_FEASIBILITY_TOL
                    and abs(result.fun - hs.f_opt) <= HS_OBJECTIVE_RTOL * max(1.0, abs(hs.f_opt))):
                failed.append(f"{hs.name} ({result.status})")
        good &= not failed
        print(f"HS library, tol={HS_TOL:g}, {engine}: {len(LIBRARY) - len(failed)} of {len(LIBRARY)} solved"
              f"{': failed ' + ', '.join(failed) if failed else ''}")
    return good


def calls_table() -> bool:
    """Print the six headline ``optimize`` calls with each engine in turn; True when both reach the same costs."""
    import functools
    import time

    import biped_gaits

    solve_with = optim.solve
    good = True
    print(f"{'case':8} {'nnls s':>7} {'proxsuite s':>11} {'ratio':>6} {'cost nnls':>10} {'cost proxsuite':>14}")
    for gait, speed in CASES:
        walls, costs = {}, {}
        for engine in QP_SOLVERS:
            optim.solve = functools.partial(solve_with, qp_solver=engine)  # the call of ``optimize._solve``
            try:
                began = time.perf_counter()
                result = biped_gaits.optimize("table3", gait=gait, speed=speed, workers=1)
                walls[engine], costs[engine] = time.perf_counter() - began, result.cost
            finally:
                optim.solve = solve_with
        good &= abs(costs["proxsuite"] - costs["nnls"]) <= COST_RTOL * costs["nnls"]
        print(f"{gait}@{speed:<6} {walls['nnls']:7.1f} {walls['proxsuite']:11.1f} "
              f"{walls['proxsuite'] / walls['nnls']:6.2f} {costs['nnls']:10.2f} {costs['proxsuite']:14.2f}")
    return good


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3, help="runs of each case and engine (default 3)")
    parser.add_argument("--calls", action="store_true", help="time the whole optimize calls instead (see above)")
    args = parser.parse_args()
    if args.calls:
        good = calls_table()
        print("both engines reach the same costs" if good else "the costs differ")
        return 0 if good else 1
    good = gait_table(args.runs)
    good &= hs_table()
    print("all checks hold" if good else "some checks fail")
    return 0 if good else 1


if __name__ == "__main__":
    sys.exit(main())
