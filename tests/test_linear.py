import numpy as np
import pytest

from biped_gaits import linear


def test_solve_and_inverse_agree_with_numpy():
    rng = np.random.default_rng(3)
    matrix = rng.normal(size=(9, 9))
    rhs = rng.normal(size=9)
    np.testing.assert_allclose(linear.solve(matrix, rhs), np.linalg.solve(matrix, rhs), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(linear.inverse(matrix) @ matrix, np.eye(9), atol=1e-12)


def test_a_singular_matrix_raises_as_numpy_does():
    matrix = np.ones((3, 3))
    with pytest.raises(np.linalg.LinAlgError, match="singular"):
        linear.solve(matrix, np.ones(3))
