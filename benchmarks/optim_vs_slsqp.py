"""Benchmark: optim.solve vs scipy SLSQP on the Hock–Schittkowski library.

Run from the repository root: ``python benchmarks/optim_vs_slsqp.py``.
Both solvers get the same starting points and analytic derivatives; nfev counts
objective evaluations.  A problem counts as solved when the objective is within
1e-6 (relative) of the published optimum and the violation is <= 1e-8.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
from scipy.optimize import Bounds, minimize

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from optim import solve
from tests.optim.hs_problems import LIBRARY, HSProblem

OBJECTIVE_RTOL = 1e-6
FEASIBILITY_TOL = 1e-8
SLSQP_FTOL = 1e-10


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


def _slsqp(hs: HSProblem) -> tuple[int, int, float, float, float]:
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
                 options={"ftol": SLSQP_FTOL, "maxiter": 500})
    return int(r.nit), count[0], time.perf_counter() - t, float(r.fun), _violation(hs, r.x)


def _solved(hs: HSProblem, fun: float, viol: float) -> bool:
    return abs(fun - hs.f_opt) <= OBJECTIVE_RTOL * max(1.0, abs(hs.f_opt)) and viol <= FEASIBILITY_TOL


def main() -> None:
    """Run both solvers and print the comparison table."""
    head = f"{'problem':8s} | {'optim it':>8s} {'nfev':>5s} {'ms':>7s} {'f':>14s} {'viol':>8s} {'ok':>3s} | " \
           f"{'slsqp it':>8s} {'nfev':>5s} {'ms':>7s} {'f':>14s} {'viol':>8s} {'ok':>3s}"
    print(head)
    print("-" * len(head))
    rows = []
    for hs in LIBRARY:
        r = solve(hs.problem(), np.array(hs.x0))
        ok_o = r.success and _solved(hs, r.fun, r.max_violation)
        s = _slsqp(hs)
        ok_s = _solved(hs, s[3], s[4])
        rows.append((r.nit, r.nfev, r.time_s, ok_o, s[0], s[1], s[2], ok_s))
        print(f"{hs.name:8s} | {r.nit:8d} {r.nfev:5d} {r.time_s * 1e3:7.2f} {r.fun:14.8g} {r.max_violation:8.1e} "
              f"{'y' if ok_o else 'N':>3s} | {s[0]:8d} {s[1]:5d} {s[2] * 1e3:7.2f} {s[3]:14.8g} {s[4]:8.1e} "
              f"{'y' if ok_s else 'N':>3s}")
    a = np.array(rows, dtype=float)
    print("-" * len(head))
    print(f"{'total':8s} | {a[:, 0].sum():8.0f} {a[:, 1].sum():5.0f} {a[:, 2].sum() * 1e3:7.2f} "
          f"{'':14s} {'':8s} {int(a[:, 3].sum()):3d} | {a[:, 4].sum():8.0f} {a[:, 5].sum():5.0f} "
          f"{a[:, 6].sum() * 1e3:7.2f} {'':14s} {'':8s} {int(a[:, 7].sum()):3d}")
    print(f"median nfev: optim {np.median(a[:, 1]):.1f}, SLSQP {np.median(a[:, 5]):.1f}; "
          f"solved: optim {int(a[:, 3].sum())}/{len(rows)}, SLSQP {int(a[:, 7].sum())}/{len(rows)} "
          f"(SLSQP ftol={SLSQP_FTOL:g})")


if __name__ == "__main__":
    main()
