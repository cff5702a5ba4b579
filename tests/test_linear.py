import numpy as np
import pytest

from biped_gaits import linear


def test_solve_solves_for_a_vector_and_for_columns():
    rng = np.random.default_rng(3)
    matrix = rng.normal(size=(9, 9))
    rhs = rng.normal(size=(9, 4))
    np.testing.assert_allclose(matrix @ linear.solve(matrix, rhs[:, 0]), rhs[:, 0], atol=1e-12)
    np.testing.assert_allclose(matrix @ linear.solve(matrix, rhs), rhs, atol=1e-12)


def test_a_singular_matrix_raises_linalgerror():
    matrix = np.ones((3, 3))
    with pytest.raises(np.linalg.LinAlgError, match="Singular matrix"):
        linear.solve(matrix, np.ones(3))
