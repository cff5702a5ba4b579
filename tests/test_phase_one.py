"""Phase 1 (``optimize.smallest_violation``): optim's SQP by default, SciPy's SLSQP with ``solver="slsqp"``."""

import json
import subprocess
import sys

import pytest
from threadpoolctl import threadpool_limits

from biped_gaits.options import GaitOptions
from biped_gaits.solve.optimize import (
    FEASIBILITY_MARGIN,
    FEASIBILITY_TOLERANCE,
    INFEASIBILITY_THRESHOLD,
    PHASE_ONE_ITERATIONS,
    SOLVERS,
    smallest_violation,
)
from biped_gaits.solve.problem import GaitProblem

# The first import of scipy.optimize records who asked for it; then gait 1's kinematic start (infeasible: phase 1
# runs) is solved with the default solver, optim.
WITHOUT_SCIPY_OPTIMIZE = """
import importlib.abc, json, sys, traceback

importer = []


class Watch(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name == "scipy.optimize" and not importer:
            importer.append("".join(traceback.format_stack(limit=12)))
        return None


sys.meta_path.insert(0, Watch())
from biped_gaits import load_robot, optimize
from biped_gaits.solve.optimize import _largest_violation
from biped_gaits.solve.problem import FEASIBILITY_TOLERANCE
from biped_gaits.options import GaitOptions
from biped_gaits.solve.problem import GaitProblem

options = GaitOptions(samples=8)
problem = GaitProblem(load_robot("table3"), 1, 0.5, options)
infeasible_start = _largest_violation(problem, problem.initial_guess()) > FEASIBILITY_TOLERANCE
result = optimize("table3", 1, 0.5, options=options, starts=["kinematic"], output_samples=5, workers=1)
print(json.dumps({"infeasible_start": infeasible_start, "status": result.status,
                  "scipy.optimize": "scipy.optimize" in sys.modules, "importer": importer}))
"""


def test_the_default_solver_runs_phase_1_without_scipy_optimize():
    """Importing scipy.optimize costs some 0.5 s of a command's start-up (issue 30): only SLSQP needs it."""
    run = subprocess.run([sys.executable, "-c", WITHOUT_SCIPY_OPTIMIZE], capture_output=True, text=True, check=True)
    seen = json.loads(run.stdout.splitlines()[-1])
    assert seen["infeasible_start"] and seen["status"] == "optimal"
    assert not seen["scipy.optimize"], f"scipy.optimize was imported from:\n{seen['importer'][0]}"


@pytest.fixture(scope="module")
def too_fast(table3):
    """Gait 1 of table3 at 4 m/s on a coarse grid: no gait there (tests/test_gaits.py's unreachable speed)."""
    return GaitProblem(table3, 1, 4.0, GaitOptions(samples=5))


@pytest.mark.parametrize("solver", SOLVERS)
def test_both_engines_certify_an_unreachable_speed(too_fast, solver):
    """Converged means a KKT point of the min-max violation: ``optimize`` calls the speed infeasible on it."""
    with threadpool_limits(limits=1, user_api="blas"):
        y, violation, converged = smallest_violation(too_fast, too_fast.initial_guess(), PHASE_ONE_ITERATIONS,
                                                     exact=True, solver=solver)
    assert converged and violation > INFEASIBILITY_THRESHOLD
    assert y.shape == (too_fast.layout.size,) and abs(y).max() <= 1.0


@pytest.mark.parametrize("solver", SOLVERS)
def test_both_engines_stop_at_the_first_feasible_iterate(table3, solver):
    """Gait 4 at 1.2 m/s from the kinematic start (a violation of some 190): phase 1 ends within the margin."""
    problem = GaitProblem(table3, 4, 1.2)
    with threadpool_limits(limits=1, user_api="blas"):
        _, violation, converged = smallest_violation(problem, problem.initial_guess(), PHASE_ONE_ITERATIONS,
                                                     exact=True, solver=solver)
    assert converged and violation <= FEASIBILITY_MARGIN * FEASIBILITY_TOLERANCE
