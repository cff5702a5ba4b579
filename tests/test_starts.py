"""The starts of ``optimize``: the portfolio, its record, the flat-foot embedding, and starts that go wrong."""

import time

import numpy as np
import pytest

from biped_gaits import optimize
from biped_gaits.errors import InvalidInput
from biped_gaits.motion.quadrature import PhaseGrid
from biped_gaits.options import DEFAULT_STARTS, GaitOptions
from biped_gaits.solve import optimize as optimize_module
from biped_gaits.solve.optimize import Attempt, _refined_best
from biped_gaits.solve.problem import GaitProblem, KinematicShape, fastest_bound
from biped_gaits.solve.starts import (
    EMBEDDED_ROTATIONS,
    FLAT_FOOT_GAIT,
    applicable,
    default,
    embed_flat_foot,
    embedded_rotation,
    knee_homotopy,
    ordered,
)

WALL_TIME_TOLERANCE = 0.05
"""``solver.time_s`` against the wall time of the call (issue: within 5 %)."""


@pytest.fixture(scope="module")
def gait1():
    """Gait 1 of table3 at 0.5 m/s from two starts, and the wall time of the call."""
    began = time.perf_counter()
    result = optimize("table3", 1, 0.5, starts=["homotopy", "kinematic"], output_samples=5)
    return result, time.perf_counter() - began


def test_every_start_is_recorded_and_the_cheapest_optimum_kept(gait1):
    result, _ = gait1
    attempts = result.solver["attempts"]
    assert [a["start"] for a in attempts] == ["homotopy", "kinematic"]
    optimal = [a["cost"] for a in attempts if a["status"] == "optimal"]
    best = next(a for a in attempts if a["cost"] == min(optimal))
    assert result.status == "optimal" and result.solver["start"] == best["start"]
    assert result.solver["starts"] == {"tried": 2, "optimal": len(optimal),
                                       "within_1_percent": sum(c <= 1.01 * min(optimal) for c in optimal)}
    # The best start's solve, then refined where its motion breaks a limit between the grid points.
    refinement = result.solver["refinement"]
    assert result.solver["iterations"] == best["iterations"] + refinement["iterations"]
    assert result.solver["grid_cost"] == (pytest.approx(min(optimal), rel=0.02) if refinement["rounds"]
                                          else min(optimal))


def test_time_s_is_the_wall_time_of_the_whole_call(gait1):
    result, wall = gait1
    assert abs(result.solver["time_s"] - wall) <= WALL_TIME_TOLERANCE * wall
    assert all(a["time_s"] <= result.solver["time_s"] for a in result.solver["attempts"])


def test_the_starts_side_by_side_give_the_result_of_the_starts_in_turn(gait1):
    """The default runs the two starts on two processes where two cores are free; in turn, the same result, and
    the attempts' times add up within the call's."""
    side_by_side, _ = gait1
    began = time.perf_counter()
    in_turn = optimize("table3", 1, 0.5, starts=["homotopy", "kinematic"], output_samples=5, workers=1)
    wall = time.perf_counter() - began
    assert in_turn.parameters == side_by_side.parameters and in_turn.cost == side_by_side.cost
    assert [(a["start"], a["cost"], a["iterations"]) for a in in_turn.solver["attempts"]] == [
        (a["start"], a["cost"], a["iterations"]) for a in side_by_side.solver["attempts"]]
    assert abs(in_turn.solver["time_s"] - wall) <= WALL_TIME_TOLERANCE * wall
    assert sum(a["time_s"] for a in in_turn.solver["attempts"]) <= in_turn.solver["time_s"]


def test_the_flat_foot_start_embeds_given_flat_foot_parameters(table3):
    """As a sweep passes its flat-foot gait's result: the start does not solve that gait again."""
    flat = optimize(table3, 1, 0.5, starts=["homotopy"], output_samples=5)
    fresh = optimize(table3, 4, 0.5, starts=["flat_foot"], output_samples=5)
    given = optimize(table3, 4, 0.5, starts=["flat_foot"], output_samples=5, flat_foot_parameters=flat.parameters)
    assert given.status == fresh.status == "optimal" and given.solver["start"] == "flat_foot"
    assert given.cost == pytest.approx(fresh.cost, rel=0.01)
    assert given.solver["attempts"][0]["iterations"] < fresh.solver["attempts"][0]["iterations"]


@pytest.mark.parametrize(("gait", "size", "says"), [(1, 30, "gait 1 has no toe rotation"),
                                                     (4, 3, "must be 17 finite parameters of gait 1")])
def test_flat_foot_parameters_that_do_not_fit_are_refused(table3, gait, size, says):
    with pytest.raises(InvalidInput, match=says):
        optimize(table3, gait, 0.5, flat_foot_parameters=np.zeros(size))


def test_the_knee_homotopy_ends_at_the_problem_itself(table3):
    problem = GaitProblem(table3, 1, 0.5)
    stages = knee_homotopy(problem)
    floor = table3.lower[table3.legs["left"].knee - 3]
    assert floor > 0.0 and stages[-1] == problem.options
    assert [s.joint_ranges[-1][1] for s in stages[:-1]] == pytest.approx([0.0, 0.5 * floor])


@pytest.mark.parametrize("gait", [4, 5, 6])
def test_a_flat_foot_optimum_embedded_has_a_time_law(table3, gait):
    """At 0.4 m/s, where the kinematic guess of the default step has none (its s(t) does not exist).

    The embedded rotation starts at ``ṡ(0) = 1 / duration``; gravity then slows ``ṡ``, so it lasts a little
    longer than its nominal 10 ms (11 to 12 ms here), and the half step as much longer than the flat-foot one.
    """
    problem = GaitProblem(table3, gait, 0.4)
    flat = optimize(table3, FLAT_FOOT_GAIT[gait], 0.4, starts=["kinematic"], output_samples=5, max_iter=60)
    embedded = problem.evaluate(problem.scaled(embed_flat_foot(problem, np.array(flat.parameters))))
    assert embedded.regular
    nominal = EMBEDDED_ROTATIONS[0][0]
    assert nominal <= embedded.phases[1].duration <= 1.25 * nominal
    assert 0.0 <= embedded.duration - flat.duration <= 0.25 * nominal


def test_the_embedding_falls_back_to_a_shorter_rotation_without_a_time_law(table3, monkeypatch):
    """A 0.2 s rotation pitching the foot 0.3 rad has no time law on table3's gait 4 at 0.4 m/s: the next one is
    taken."""
    problem = GaitProblem(table3, 4, 0.4)
    flat = np.array(optimize(table3, 1, 0.4, starts=["kinematic"], output_samples=5, max_iter=60).parameters)
    assert not problem.evaluate(problem.scaled(embedded_rotation(problem, flat, 0.2, 0.3))).regular
    monkeypatch.setattr("biped_gaits.solve.starts.EMBEDDED_ROTATIONS", ((0.2, 0.3), (0.003, 1e-4)))
    embedded = problem.evaluate(problem.scaled(embed_flat_foot(problem, flat)))
    assert embedded.regular and embedded.phases[1].duration == pytest.approx(0.003, rel=0.1)


@pytest.mark.parametrize("gait", [4, 5, 6])
def test_a_kinematic_guess_lengthens_its_step_until_its_toe_rotation_has_a_time_law(table3, gait, monkeypatch):
    """Table3's default step at 0.4 m/s (0.59 leg lengths) turns the robot backward about the toe at heel-off."""
    problem = GaitProblem(table3, gait, 0.4)
    guess = problem.initial_guess()
    assert problem.evaluate(guess).regular
    assert problem.parameters(guess)[0] > 0.59 * table3.leg_length + 1e-9
    monkeypatch.setattr("biped_gaits.solve.problem.MAX_GUESS_STEP", 0.0)  # no longer step tried: the default's
    default = problem.initial_guess()
    assert problem.parameters(default)[0] == pytest.approx(0.59 * table3.leg_length)
    assert not problem.evaluate(default).regular


def test_a_degenerate_start_fails_with_its_reason_and_no_traceback(table3):
    """A step of 0.3 leg lengths puts gait 3's front heel behind the back toe: the double support is singular."""
    problem = GaitProblem(table3, 3, 0.7)
    start = problem.parameters(problem.initial_guess(KinematicShape(step=0.3)))
    result = optimize(table3, 3, 0.7, start=start, output_samples=5)
    assert result.status == "failed" and "singular" in result.message
    assert result.solver["attempts"][0]["cost"] is None


def test_unknown_starts_are_bad_input(table3):
    with pytest.raises(InvalidInput, match="homotopy"):
        optimize(table3, 1, 0.5, starts=["sideways"])
    with pytest.raises(InvalidInput, match="positive"):
        optimize(table3, 1, 0.5, starts=0)


@pytest.mark.parametrize("gait", [1, 4])
def test_the_default_is_the_first_ordered_starts_and_the_continuations_are_opt_in(table3, gait):
    problem = GaitProblem(table3, gait, 1.0)
    assert default(problem) == ordered(problem)[:DEFAULT_STARTS]
    assert default(problem, continuations=True) == [*ordered(problem)[:DEFAULT_STARTS], "slower", "faster"]
    assert not {"slower", "faster"} & set(ordered(problem))  # starts=N: the first N of ordered alone


def test_no_continuation_from_a_speed_the_gait_cannot_reach(table3):
    fastest = fastest_bound(table3, 1, GaitOptions())[0]
    near = GaitProblem(table3, 1, 0.9 * fastest)
    assert applicable(near, "slower") and not applicable(near, "faster")
    assert applicable(GaitProblem(table3, 1, 0.8 * fastest), "faster")


def test_a_continuation_in_speed_solves_the_slower_speed_then_the_speed_from_its_optima(table3):
    """Gait 2 at 0.4 m/s, whose starts all reach one optimum: from 0.32 m/s's optima the same, and the attempt
    counts the slower speed's solves too."""
    continued = optimize(table3, 2, 0.4, starts=["slower"], output_samples=5, workers=1)
    slower = optimize(table3, 2, 0.32, starts=DEFAULT_STARTS, output_samples=5, workers=1)
    from_there = optimize(table3, 2, 0.4, start=slower.parameters, output_samples=5, workers=1)
    assert continued.optimal and continued.solver["start"] == "slower"
    assert continued.cost == pytest.approx(from_there.cost, rel=1e-3)
    attempt = continued.solver["attempts"][0]
    assert attempt["iterations"] > from_there.solver["attempts"][0]["iterations"]
    assert attempt["time_s"] <= continued.solver["time_s"]


def test_a_continuation_without_an_optimum_at_its_speed_fails_saying_so(table3):
    result = optimize(table3, 1, 0.5, starts=["slower"], max_iter=3, output_samples=5, workers=1)
    attempt = result.solver["attempts"][0]
    assert result.status != "optimal" and attempt["status"] == "failed" and attempt["cost"] is None
    assert "no start ended optimal at 0.4 m/s (0.8 times the speed)" in result.message


def _refined_as(refinable: set[str], widened: tuple):
    """A stand-in for ``refine``: an optimal run of the starts in ``refinable``; every other one fails after
    refining the grids to ``widened``."""
    def refine(problem, run, solve, tolerance, rounds=None):
        if run["message"] in refinable:
            return run, {"rounds": 0}
        problem.use_grids(widened)
        return {**run, "status": "failed"}, {"rounds": 1}
    return refine


def test_where_the_cheapest_optimum_does_not_refine_the_next_cheapest_is_refined(table3, monkeypatch):
    """As on rabbit's gait 4 at 1.0 m/s, whose cheapest grid optimum (1381 N² m s) ends its refinement at the
    iteration limit: the next (1650) is refined, on the grids it was solved on, not the failed refinement's."""
    problem = GaitProblem(table3, 1, 0.5)
    grids = problem.grids
    widened = tuple(PhaseGrid.even(problem.options.samples + 1) for _ in grids)
    y = np.zeros(problem.layout.size)
    attempts = [Attempt(name, "optim", status, name, y, cost) for name, status, cost in (
        ("kinematic", "optimal", 1650.0), ("slower", "optimal", 1381.0), ("flat_foot", "iteration_limit", 1300.0))]
    monkeypatch.setattr(optimize_module, "refine", _refined_as({"kinematic"}, widened))
    best, run, _ = _refined_best(problem, attempts, lambda problem, y0: {}, None)
    assert (best.start, run["status"]) == ("kinematic", "optimal") and problem.grids == grids
    monkeypatch.setattr(optimize_module, "refine", _refined_as(set(), widened))
    problem.use_grids(grids)
    best, run, record = _refined_best(problem, attempts, lambda problem, y0: {}, None)
    assert (best.start, run["status"], record["rounds"]) == ("slower", "failed", 1) and problem.grids == widened


def test_the_optimum_kept_is_the_cheapest_after_refinement_and_dearer_grid_optima_are_not_refined(table3, monkeypatch):
    """As G1's gait 1 at 1.04 m/s: a 477.2 N² m s grid optimum refined to 532.3, a 527.2 one to 528.1. Here the
    stand-in refinement keeps each point, so a point's refined cost is its cost on the grid."""
    problem = GaitProblem(table3, 1, 0.5)
    points = sorted((np.full(problem.layout.size, value) for value in (0.0, 0.05)),
                    key=lambda y: problem.evaluate(y).cost)
    cheaper, dearer = (problem.evaluate(y).cost for y in points)
    attempts = [Attempt("kinematic", "optim", "optimal", "kinematic", points[0], 0.9 * cheaper),
                Attempt("slower", "optim", "optimal", "slower", points[1], 0.5 * cheaper),
                Attempt("faster", "optim", "optimal", "faster", points[1], 1.01 * cheaper)]
    refined = []
    monkeypatch.setattr(optimize_module, "refine", lambda problem, run, *rest, **options: (
        refined.append(run["message"]) or (run, {})))
    best, _, _ = _refined_best(problem, attempts, lambda problem, y0: {}, None)
    assert dearer > cheaper and best.start == "kinematic" and refined == ["slower", "kinematic"]
