"""optim's compiled kernels (core/optim/linalg.cpp): NNLS against its optimality conditions and SciPy's, and
triangular solves against numpy."""

import numpy as np
import pytest
from biped_gaits.optim._linalg import nnls, solve_triangular
from scipy.optimize import nnls as scipy_nnls


def optimality(matrix, rhs, x):
    """The KKT conditions of NNLS at ``x``: x >= 0, the dual ``A'(b - Ax)`` <= 0 and zero where x > 0 (scaled)."""
    dual = matrix.T @ (rhs - matrix @ x)
    scale = np.linalg.norm(matrix, axis=0) * max(np.linalg.norm(rhs), 1.0)
    return float(x.min(initial=0.0)), float(np.max(dual / scale)), float(np.max(np.abs(dual[x > 0] / scale[x > 0]),
                                                                           initial=0.0))


def test_a_known_solution():
    x, rnorm = nnls(np.array([[1.0, 0.0], [1.0, 0.0], [0.0, 1.0]]), np.array([2.0, 1.0, -1.0]), 10)
    assert x == pytest.approx([1.5, 0.0]) and rnorm == pytest.approx(np.sqrt(0.5 + 1.0))


@pytest.mark.parametrize("rows, columns", [(6, 4), (17, 97), (40, 40), (30, 120), (107, 214)])
def test_random_problems_are_solved_to_optimality_and_as_scipy_does(rows, columns):
    rng = np.random.default_rng(rows * columns)
    for _ in range(5):
        matrix = rng.standard_normal((rows, columns))
        rhs = rng.standard_normal(rows)
        x, rnorm = nnls(matrix, rhs, 10 * max(rows, columns))
        negative, dual, complementarity = optimality(matrix, rhs, x)
        assert negative >= 0.0 and dual <= 1e-12 and complementarity <= 1e-12
        assert rnorm == pytest.approx(np.linalg.norm(matrix @ x - rhs), rel=1e-12, abs=1e-13)
        assert rnorm == pytest.approx(scipy_nnls(matrix, rhs, maxiter=10 * max(rows, columns))[1], rel=1e-9,
                                      abs=1e-12)


def test_nearly_parallel_columns_the_least_distance_qps_give():
    """Columns that differ in the 1e-9th digit, as the sampled constraints' rows of neighbouring instants do: the
    residual is SciPy's, and the solve ends (no cycling on roundoff dual values)."""
    rng = np.random.default_rng(3)
    base = rng.standard_normal((30, 12))
    matrix = np.repeat(base, 20, axis=1) + 1e-9 * rng.standard_normal((30, 240))
    matrix /= np.linalg.norm(matrix, axis=0)
    rhs = np.zeros(30)
    rhs[-1] = 1.0
    x, rnorm = nnls(matrix, rhs, 2400)
    assert x.min() >= 0.0
    assert rnorm == pytest.approx(scipy_nnls(matrix, rhs, maxiter=2400)[1], rel=1e-6)


def test_the_iteration_limit_and_non_finite_input_raise():
    rng = np.random.default_rng(1)
    matrix, rhs = rng.standard_normal((20, 30)), rng.standard_normal(20)
    with pytest.raises(RuntimeError, match="iteration limit"):
        nnls(matrix, rhs, 1)
    with pytest.raises(ValueError, match="finite"):
        nnls(matrix, np.full(20, np.nan), 100)


@pytest.mark.parametrize("lower", [True, False])
@pytest.mark.parametrize("transpose", [True, False])
@pytest.mark.parametrize("shape", [(5,), (5, 1), (5, 3)])
def test_triangular_solves_agree_with_numpy(lower, transpose, shape):
    rng = np.random.default_rng(7)
    full = rng.standard_normal((5, 5)) + 5.0 * np.eye(5)
    matrix = np.tril(full) if lower else np.triu(full)
    rhs = rng.standard_normal(shape)
    expected = np.linalg.solve(matrix.T if transpose else matrix, rhs)
    solution = np.reshape(solve_triangular(matrix, rhs, lower, transpose), shape)
    assert solution == pytest.approx(expected, rel=1e-12, abs=1e-14)
