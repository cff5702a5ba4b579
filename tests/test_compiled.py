"""The compiled core (``biped_gaits.motion._core``) against the Python reference: every value and Jacobian entry.

Three robots, six gaits, at a kinematic start, a perturbed start and (table3) the shipped optima, with both
evaluations of the same ``GaitProblem`` (the core's one call per half step, ``CompiledHalfStep``, against
``half_step`` in Python); to ``RELATIVE`` of each entry's magnitude (at least 1).
"""

import pickle
from pathlib import Path

import numpy as np
import pytest

from biped_gaits import GaitProblem, load_robot
from biped_gaits.errors import InvalidInput
from biped_gaits.motion import compiled
from biped_gaits.motion.gaits import CompiledHalfStep, HalfStep, HalfStepValues
from biped_gaits.motion.quadrature import PhaseGrid
from biped_gaits.options import GaitOptions
from biped_gaits.solve.problem import KinematicShape
from biped_gaits.solve.result import GaitResult

RELATIVE = 1e-10
"""Largest difference between the two evaluations, relative to max(1, |reference|)."""
DATA = Path(__file__).parent / "data"
ROBOTS = {name: load_robot(name) for name in ("table3", "phema", "rabbit")}


def evaluations(problem: GaitProblem, y: np.ndarray, choice: str) -> list[np.ndarray]:
    """Every output of one evaluation with derivatives at ``y``, with ``choice`` in use."""
    compiled.use(choice)
    try:
        problem.use_grids(problem.grids)  # empties the caches
        return [np.atleast_1d(problem.objective(y)), problem.equalities(y), problem.inequalities(y),
                problem.objective_gradient(y), problem.objective_gauss_newton(y), problem.equality_jacobian(y),
                problem.inequality_jacobian(y)]
    finally:
        compiled.use("compiled")


def assert_same(problem: GaitProblem, y: np.ndarray) -> None:
    reference, core = evaluations(problem, y, "python"), evaluations(problem, y, "compiled")
    for expected, actual in zip(reference, core, strict=True):
        assert actual.shape == expected.shape
        np.testing.assert_array_less(np.abs(actual - expected), RELATIVE * np.maximum(1.0, np.abs(expected)))


@pytest.mark.parametrize("name", sorted(ROBOTS))
@pytest.mark.parametrize("gait", range(1, 7))
def test_the_core_evaluates_as_the_reference_at_starts(name, gait):
    problem = GaitProblem(ROBOTS[name], gait, 0.8)
    start = problem.initial_guess()
    assert_same(problem, start)
    perturbed = np.clip(start + 0.05 * np.random.default_rng(gait).standard_normal(start.size), -1.0, 1.0)
    assert_same(problem, perturbed)


@pytest.mark.parametrize("path", sorted(DATA.glob("table3_gait*.json")), ids=lambda p: p.stem)
def test_the_core_evaluates_as_the_reference_at_optima(path):
    result = GaitResult.load(path)
    problem = GaitProblem(ROBOTS["table3"], result.gait, result.speed, result.gait_options())
    optimum = problem.scaled(np.array(result.parameters))
    assert_same(problem, optimum)
    assert_same(problem, np.clip(optimum + 0.02 * np.random.default_rng(result.gait).standard_normal(optimum.size),
                                 -1.0, 1.0))


def test_an_unknown_evaluation_is_refused():
    with pytest.raises(InvalidInput, match="BIPED_GAITS_EVALUATION"):
        compiled.use("fortran")
    assert compiled.evaluation() == "compiled"


@pytest.mark.parametrize("gait", [1, 5])
def test_the_core_evaluates_as_the_reference_with_the_clearance_in_time(gait):
    problem = GaitProblem(ROBOTS["table3"], gait, 0.8, GaitOptions(clearance_profile="time"))
    assert_same(problem, problem.initial_guess())


def test_a_singular_double_support_raises_as_numpy_does_in_both():
    """A step of 0.3 leg lengths puts gait 3's front heel behind the back toe: an exactly singular system."""
    problem = GaitProblem(ROBOTS["table3"], 3, 0.7)
    start = problem.initial_guess(KinematicShape(step=0.3))
    for choice in compiled.CHOICES:
        with pytest.raises(np.linalg.LinAlgError):
            evaluations(problem, start, choice)


@pytest.mark.parametrize("gait", range(1, 7))
def test_the_problem_reads_the_core_in_one_call_and_the_reference_without_it(gait):
    problem = GaitProblem(ROBOTS["phema"], gait, 0.8)
    y = problem.initial_guess()
    assert isinstance(problem.values(y), HalfStepValues) and isinstance(problem.derivatives(y), HalfStepValues)
    compiled.use("python")
    try:
        problem.use_grids(problem.grids)
        assert isinstance(problem.values(y), HalfStep) and isinstance(problem.derivatives(y), HalfStep)
    finally:
        compiled.use("compiled")


def test_the_one_call_refuses_parameters_of_another_gait():
    problem = GaitProblem(ROBOTS["table3"], 4, 0.8)
    half_step = CompiledHalfStep(problem.robot, 4, problem.options, problem.grids)
    x = problem.parameters(problem.initial_guess())
    with pytest.raises(ValueError, match="wrong length"):
        half_step(x[:-1])
    with pytest.raises(ValueError, match="one row per parameter"):
        half_step(x, np.eye(len(x))[:-1])


def test_a_half_step_model_with_a_missing_or_malformed_field_is_refused_saying_which():
    from biped_gaits.motion import _core
    from biped_gaits.motion.gaits import core_fields

    problem = GaitProblem(ROBOTS["table3"], 6, 0.8)
    fields = core_fields(problem.robot, 6, problem.options, problem.grids)
    del fields["toe_grid.3"]
    with pytest.raises(ValueError, match="no field toe_grid.3"):
        _core.HalfStep(problem.robot.model, fields)
    fields = core_fields(problem.robot, 6, problem.options, problem.grids)
    fields["leg_length"] = np.ones((2, 1))
    with pytest.raises(ValueError, match="leg_length is not a number"):
        _core.HalfStep(problem.robot.model, fields)
    fields = core_fields(problem.robot, 6, problem.options, problem.grids)
    fields["blocks.front_force"] = np.array([[41.0], [3.0]])
    with pytest.raises(ValueError, match="outside the parameter vector"):
        _core.HalfStep(problem.robot.model, fields)


@pytest.mark.parametrize("gait", [4, 6])
def test_the_core_evaluates_as_the_reference_on_a_refined_grid(gait):
    """Instants between the nodes, as a refinement adds them: the toe rotation reads them from its nodes' time law."""
    problem = GaitProblem(ROBOTS["table3"], gait, 0.8)
    grid = PhaseGrid.build(problem.options.samples, np.array([0.013, 0.37, 0.981]))
    problem.use_grids((grid,) * len(problem.grids))
    assert_same(problem, problem.initial_guess())


def test_where_the_one_call_hands_a_point_back_the_problem_reads_half_step(monkeypatch):
    """A singular held system makes the one call return None: that point is evaluated by ``half_step``."""
    problem = GaitProblem(ROBOTS["rabbit"], 6, 0.8)
    y = problem.initial_guess()
    one_call = evaluations(problem, y, "compiled")
    monkeypatch.setattr(CompiledHalfStep, "__call__", lambda self, x, tangents=None: None)
    handed_back = evaluations(problem, y, "compiled")
    assert isinstance(problem.values(y), HalfStep) and isinstance(problem.derivatives(y), HalfStep)
    for expected, actual in zip(one_call, handed_back, strict=True):
        np.testing.assert_array_less(np.abs(actual - expected), RELATIVE * np.maximum(1.0, np.abs(expected)))


def test_a_problem_pickles_after_an_evaluation_and_evaluates_the_same():
    """Its one call's core object is built again after unpickling (a problem crosses to other processes so)."""
    problem = GaitProblem(ROBOTS["table3"], 4, 0.8)
    y = problem.initial_guess()
    expected = evaluations(problem, y, "compiled")
    copy = pickle.loads(pickle.dumps(problem))
    for want, got in zip(expected, evaluations(copy, y, "compiled"), strict=True):
        np.testing.assert_array_equal(got, want)
