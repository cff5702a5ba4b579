"""Constraint refinement: an `optimal` result holds on the dense check grid, as an independent re-check sees it."""

import numpy as np
import pytest

from biped_gaits.audit.verify import check_result
from biped_gaits.cli import main
from biped_gaits.errors import InvalidInput
from biped_gaits.motion.gaits import half_step, sampled_half_step
from biped_gaits.motion.quadrature import PhaseGrid
from biped_gaits.options import GaitOptions
from biped_gaits.robot.biped import load_robot
from biped_gaits.solve.optimize import FEASIBILITY_TOLERANCE, optimize
from biped_gaits.solve.problem import GaitProblem
from biped_gaits.solve.refinement import DENSE_SAMPLES, dense_check, dense_grid, grid_only

CASE = ("table3", 4, 1.2)
"""Both kinds of single-support phase, refined in a few seconds."""


@pytest.fixture(scope="module")
def refined():
    return optimize(*CASE)


@pytest.fixture(scope="module")
def unrefined():
    return optimize(*CASE, options=GaitOptions(refinement_rounds=0))


def test_an_optimal_result_holds_every_limit_on_the_dense_grid(refined):
    """Re-checked from the result alone on 200 samples per phase (``verify``, not the optimizer's functions)."""
    assert refined.status == "optimal", refined.message
    assert refined.solver["refinement"]["rounds"] >= 1 and refined.solver["refinement"]["rows_added"] > 0
    check = check_result(refined.resampled(DENSE_SAMPLES))
    assert not check.failures()
    held = {name: value for name, value in check.violations.items()
            if name not in grid_only(refined.gait_options())}
    assert {"torque", "joint_velocity", "joint_range", "normal_force", "friction", "zmp"} <= set(held)
    worst = max(held, key=lambda name: held[name])
    assert held[worst] <= FEASIBILITY_TOLERANCE, (worst, held[worst])
    assert refined.solver["refinement"]["violations"][-1] <= FEASIBILITY_TOLERANCE


def test_without_refinement_the_same_solve_is_not_called_optimal(unrefined):
    assert unrefined.status == "failed" and "between the grid points after 0 refinement rounds" in unrefined.message
    assert unrefined.solver["refinement"]["violations"][-1] > FEASIBILITY_TOLERANCE
    assert unrefined.violations["grid"] <= FEASIBILITY_TOLERANCE < unrefined.violations["between_grid_points"]


def test_a_grid_optimum_not_below_refine_below_is_only_checked(refined, unrefined):
    """``refine_below``: a sweep's bound on the cost a result must beat to be kept; refining only adds rows."""
    grid_cost = unrefined.solver["grid_cost"]
    skipped = optimize(*CASE, refine_below=grid_cost)
    assert skipped.parameters == unrefined.parameters and skipped.solver["refinement"]["rounds"] == 0
    assert skipped.status == "failed" and f"not refined: its grid cost {grid_cost:.6g}" in skipped.message
    assert skipped.solver["refine_below"] == grid_cost
    below = optimize(*CASE, refine_below=1.001 * grid_cost)
    assert below.status == "optimal" and below.parameters == refined.parameters


@pytest.mark.parametrize("bound", [float("nan"), "1e3", True])
def test_a_refine_below_that_is_no_cost_is_refused(bound):
    with pytest.raises(InvalidInput, match="refine_below"):
        optimize(*CASE, refine_below=bound)


def test_check_with_the_dense_samples_sees_what_the_result_reports(unrefined, tmp_path, capsys):
    """``check --samples 200`` re-samples the motion the optimizer saw: its largest violation is the file's."""
    path = unrefined.save(tmp_path / "unrefined.json")
    # the constraints fail between the grid points: check says so and exits 1
    assert main(["check", str(path), "--samples", str(DENSE_SAMPLES)]) == 1
    assert "exceeded on these samples" in capsys.readouterr().out
    check = check_result(unrefined.resampled(DENSE_SAMPLES))
    assert check.exceeded()
    assert max(check.violations.values()) == pytest.approx(unrefined.violations["between_grid_points"], rel=1e-6)


def test_rows_at_other_instants_sample_the_same_motion():
    """Extra instants leave the grid's rows, criterion and duration as they are, and their rows are the dense
    check's at the same instants (the toe rotation's time law read from the nodes, not re-integrated)."""
    robot = load_robot("table3")
    problem = GaitProblem(robot, 4, 1.2)
    y = problem.initial_guess()
    x = problem.parameters(y)
    dense, rows = dense_check(problem, y), [13, 101, 187]
    instants = dense_grid(problem).points[rows]
    grid = PhaseGrid.build(problem.options.samples, instants)
    refined = half_step(robot, 4, x, problem.options, grids=[grid, grid])
    base = half_step(robot, 4, x, problem.options)
    assert len(refined.inequalities()) > len(base.inequalities())
    assert refined.cost == pytest.approx(base.cost, rel=1e-14) and refined.duration == base.duration
    at = np.searchsorted(grid.points, instants)
    for phase, on_nodes, on_dense in zip(refined.phases, base.phases, dense.phases, strict=True):
        np.testing.assert_allclose(phase.tau[grid.nodes], on_nodes.tau, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(phase.t[at], on_dense.t[rows], rtol=1e-14)
        np.testing.assert_allclose(phase.tau[at], on_dense.tau[rows], rtol=1e-12, atol=1e-12)
    output = sampled_half_step(robot, 4, x, problem.options, DENSE_SAMPLES)
    assert [len(p.t) for p in output.phases] == [DENSE_SAMPLES] * 2 and output.duration == base.duration
