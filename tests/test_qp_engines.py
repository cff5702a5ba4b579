"""optim's ProxQP engine on a gait problem: optimal at the least-distance solver's cost, the same path every run."""

import numpy as np
from threadpoolctl import threadpool_limits

from biped_gaits import optim
from biped_gaits.solve.optimize import FEASIBILITY_TOLERANCE, PHASE_ONE_ITERATIONS, smallest_violation
from biped_gaits.solve.problem import GaitProblem


def test_proxsuite_solves_gait_3_reproducibly_at_the_nnls_cost(table3):
    """Gait 3 at 0.7 m/s failed at its first QP (a zero row); with other allocations between runs it took 107,
    39 and 42 iterations."""
    problem = GaitProblem(table3, 3, 0.7)
    problem.differentiate_every_evaluation = True
    nlp = problem.nlp()
    options = {"tol": 1e-6, "feasibility_tol": FEASIBILITY_TOLERANCE * 1e-2, "hessian_scaling": False}
    with threadpool_limits(limits=1, user_api="blas"):
        y0, violation, _ = smallest_violation(problem, problem.initial_guess(), PHASE_ONE_ITERATIONS, exact=True)
        assert violation <= FEASIBILITY_TOLERANCE
        nnls = optim.solve(nlp, y0, qp_solver="nnls", **options)
        runs = []
        for clutter in (0, 300):
            padding = [np.ones(k + 1) for k in range(clutter)]
            runs.append(optim.solve(nlp, y0, qp_solver="proxsuite", **options))
            assert len(padding) == clutter
    assert nnls.status == "optimal"
    assert all(run.status == "optimal" and abs(run.fun - nnls.fun) <= 1e-3 * abs(nnls.fun) for run in runs)
    assert runs[0].nit == runs[1].nit and runs[0].fun == runs[1].fun and np.array_equal(runs[0].x, runs[1].x)
    assert 0.0 < runs[0].qp_time_s < runs[0].time_s


def test_the_default_engine_takes_the_same_path_whatever_ran_before(table3):
    """A solve's path is its own: the same iterations and point after another gait's solve and other allocations."""
    options = {"tol": 1e-6, "feasibility_tol": FEASIBILITY_TOLERANCE * 1e-2, "hessian_scaling": False}

    def solved(gait, speed):
        problem = GaitProblem(table3, gait, speed)
        problem.differentiate_every_evaluation = True
        y0, _, _ = smallest_violation(problem, problem.initial_guess(), PHASE_ONE_ITERATIONS, exact=True)
        return optim.solve(problem.nlp(), y0, **options)

    with threadpool_limits(limits=1, user_api="blas"):
        first = solved(2, 0.4)
        solved(1, 0.5)
        padding = [np.ones(k + 1) for k in range(300)]
        second = solved(2, 0.4)
    assert len(padding) == 300 and first.status == "optimal"
    assert first.nit == second.nit and first.fun == second.fun and np.array_equal(first.x, second.x)
