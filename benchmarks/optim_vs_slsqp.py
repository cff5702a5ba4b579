"""Benchmark: optim.solve vs scipy SLSQP on the Hock–Schittkowski library.

Run from the repository root: ``python benchmarks/optim_vs_slsqp.py``.
Both solvers get the same starting points and analytic derivatives; nfev counts
objective evaluations.  A problem counts as solved when the objective is within
1e-6 (relative) of the published optimum and the violation is <= 1e-8.

The two stopping tests differ (optim: KKT error <= tol; SLSQP: objective change <= ftol), so each
solver runs at the loosest of ``TOLERANCES`` at which it still solves as many problems as at any of
them (a looser test saves evaluations but, past a point, stops short of the required accuracy); the
scan is printed first, then the table at the chosen tolerances.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from scipy.optimize import Bounds, minimize

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from biped_gaits.optim import solve

from tests.optim.hs_problems import LIBRARY, HSProblem

OBJECTIVE_RTOL = 1e-6
FEASIBILITY_TOL = 1e-8
TOLERANCES = (1e-6, 1e-7, 1e-8, 1e-10, 1e-12)


def _violation(hs: HSProblem, x: np.ndarray) -> float:
    v = 0.0
    if hs.eq is not None:
        v = max(v, float(np.max(np.abs(hs.eq(x)))))
    if hs.ineq is not None:
        v = max(v, float(np.max(hs.ineq(x), initial=0.0)))
    if hs.lb is not None:
        v = max(v, float(np.max(np.array(hs.lb) - x)))
    if hs.ub is not None:
        v = max(v, float(np.max(x - np.array(hs.ub))))
    return v


def _slsqp(hs: HSProblem, ftol: float) -> tuple[int, int, float, float, float]:
    count = [0]

    def f(x: np.ndarray) -> float:
        count[0] += 1
        return float(hs.objective(x))

    cons = []
    if hs.eq is not None:
        cons.append({"type": "eq", "fun": hs.eq, "jac": hs.eq_jacobian})
    if hs.ineq is not None:
        ineq, jac = hs.ineq, hs.ineq_jacobian
        assert jac is not None
        cons.append({"type": "ineq", "fun": lambda x: -ineq(x), "jac": lambda x: -np.atleast_2d(jac(x))})
    n = len(hs.x0)
    bounds = None
    if hs.lb is not None or hs.ub is not None:
        bounds = Bounds(np.array(hs.lb) if hs.lb else np.full(n, -np.inf),
                        np.array(hs.ub) if hs.ub else np.full(n, np.inf))
    t = time.perf_counter()
    r = minimize(f, np.array(hs.x0), jac=hs.gradient, method="SLSQP", bounds=bounds, constraints=cons,
                 options={"ftol": ftol, "maxiter": 500})
    return int(r.nit), count[0], time.perf_counter() - t, float(r.fun), _violation(hs, r.x)


def _solved(hs: HSProblem, fun: float, viol: float) -> bool:
    return abs(fun - hs.f_opt) <= OBJECTIVE_RTOL * max(1.0, abs(hs.f_opt)) and viol <= FEASIBILITY_TOL


def _optim(hs: HSProblem, tol: float) -> tuple[int, int, float, float, float, bool]:
    r = solve(hs.problem(), np.array(hs.x0), tol=tol)
    return r.nit, r.nfev, r.time_s, r.fun, r.max_violation, r.success


def _loosest(name: str, run: Callable[[HSProblem, float], tuple]) -> float:
    """The loosest tolerance at which ``run`` solves the most problems; prints the scan."""
    solved = {}
    for tol in TOLERANCES:
        results = [(hs, run(hs, tol)) for hs in LIBRARY]
        solved[tol] = sum(_solved(hs, r[3], r[4]) and (len(r) < 6 or r[5]) for hs, r in results)
        print(f"{name} tol {tol:g}: solved {solved[tol]}/{len(LIBRARY)}, "
              f"median nfev {np.median([r[1] for _, r in results]):g}")
    best = max(solved.values())
    return next(tol for tol in TOLERANCES if solved[tol] == best)


def main() -> None:
    """Scan the tolerances, then run both solvers at theirs and print the comparison table."""
    tol, ftol = _loosest("optim", _optim), _loosest("SLSQP", _slsqp)
    head = f"{'problem':8s} | {'optim it':>8s} {'nfev':>5s} {'ms':>7s} {'f':>14s} {'viol':>8s} {'ok':>3s} | " \
           f"{'slsqp it':>8s} {'nfev':>5s} {'ms':>7s} {'f':>14s} {'viol':>8s} {'ok':>3s}"
    print(head)
    print("-" * len(head))
    rows = []
    for hs in LIBRARY:
        r = _optim(hs, tol)
        ok_o = r[5] and _solved(hs, r[3], r[4])
        s = _slsqp(hs, ftol)
        ok_s = _solved(hs, s[3], s[4])
        rows.append((r[0], r[1], r[2], ok_o, s[0], s[1], s[2], ok_s))
        print(f"{hs.name:8s} | {r[0]:8d} {r[1]:5d} {r[2] * 1e3:7.2f} {r[3]:14.8g} {r[4]:8.1e} "
              f"{'y' if ok_o else 'N':>3s} | {s[0]:8d} {s[1]:5d} {s[2] * 1e3:7.2f} {s[3]:14.8g} {s[4]:8.1e} "
              f"{'y' if ok_s else 'N':>3s}")
    a = np.array(rows, dtype=float)
    print("-" * len(head))
    print(f"{'total':8s} | {a[:, 0].sum():8.0f} {a[:, 1].sum():5.0f} {a[:, 2].sum() * 1e3:7.2f} "
          f"{'':14s} {'':8s} {int(a[:, 3].sum()):3d} | {a[:, 4].sum():8.0f} {a[:, 5].sum():5.0f} "
          f"{a[:, 6].sum() * 1e3:7.2f} {'':14s} {'':8s} {int(a[:, 7].sum()):3d}")
    print(f"median nfev: optim {np.median(a[:, 1]):.1f}, SLSQP {np.median(a[:, 5]):.1f}; "
          f"solved: optim {int(a[:, 3].sum())}/{len(rows)}, SLSQP {int(a[:, 7].sum())}/{len(rows)} "
          f"(optim tol={tol:g}, SLSQP ftol={ftol:g})")


if __name__ == "__main__":
    main()
