"""The compiled least-distance QP (core/optim/least_distance.cpp) against its Python reference
(optim.qp.least_distance_qp), on random QPs with and without equalities, with degenerate and inconsistent rows."""

import re
from pathlib import Path

import numpy as np
import pytest
from biped_gaits.optim import qp, rows
from biped_gaits.optim._linalg import least_distance_qp as compiled
from biped_gaits.optim.qp import compiled_least_distance_qp, least_distance_qp


def random_qp(rng, n, me, m, feasible=True):
    a = rng.standard_normal((n, n))
    bmat = a @ a.T + 0.1 * np.eye(n)
    g = 10.0 * rng.standard_normal(n)
    amat = rng.standard_normal((me, n))
    gmat = rng.standard_normal((m, n))
    x = rng.standard_normal(n)  # a point that satisfies every row when feasible
    b = amat @ x
    u = gmat @ x + (rng.uniform(0.0, 1.0, m) if feasible else -rng.uniform(0.5, 1.0, m))
    return bmat, g, amat, b, gmat, u


def assert_same(first, second):
    assert (first is None) == (second is None)
    if first is not None:
        scale = 1.0 + np.abs(second.d).max()
        assert np.allclose(first.d, second.d, rtol=1e-10, atol=1e-10 * scale)
        assert np.allclose(first.y, second.y, rtol=1e-8, atol=1e-8 * (1.0 + np.abs(second.y).max(initial=0.0)))
        assert np.allclose(first.z, second.z, rtol=1e-8, atol=1e-8 * (1.0 + np.abs(second.z).max(initial=0.0)))


@pytest.mark.parametrize("n, me, m", [(2, 0, 3), (6, 0, 40), (6, 2, 40), (43, 1, 90), (20, 20, 10), (12, 3, 200)])
def test_random_qps_have_the_reference_solution(n, me, m):
    rng = np.random.default_rng(100 * n + 10 * me + m)
    binding = 0
    for _ in range(10):
        problem = random_qp(rng, n, me, m)
        reference = least_distance_qp(*problem)
        assert reference is not None
        binding += int(np.abs(problem[4] @ reference.d - problem[5]).min() < 1e-8)
        assert_same(compiled_least_distance_qp(*problem), reference)
    assert binding > 0 or me == n  # the rows matter, unless the equalities alone fix d


def test_inconsistent_rows_have_no_solution_in_both():
    rng = np.random.default_rng(5)
    bmat, g, amat, b, gmat, u = random_qp(rng, 5, 1, 10)
    gmat = np.vstack([gmat, gmat[:1], -gmat[:1]])
    u = np.concatenate([u, [u[0] - 2.0], [-u[0] - 2.0]])  # g'd <= u0 - 2 and -g'd <= -u0 - 2: empty
    assert least_distance_qp(bmat, g, amat, b, gmat, u) is None
    assert compiled_least_distance_qp(bmat, g, amat, b, gmat, u) is None


def test_rank_deficient_equalities_and_constant_rows():
    rng = np.random.default_rng(6)
    bmat, g, amat, b, gmat, u = random_qp(rng, 6, 2, 20)
    twice = np.vstack([amat, amat[:1]]), np.concatenate([b, b[:1]])
    assert least_distance_qp(bmat, g, *twice, gmat, u) is None
    assert compiled_least_distance_qp(bmat, g, *twice, gmat, u) is None
    # a zero row that holds is dropped, one that does not makes the QP inconsistent
    held = np.vstack([gmat, np.zeros((1, 6))]), np.concatenate([u, [1.0]])
    assert_same(compiled_least_distance_qp(bmat, g, amat, b, *held), least_distance_qp(bmat, g, amat, b, *held))
    broken = np.vstack([gmat, np.zeros((1, 6))]), np.concatenate([u, [-1.0]])
    assert compiled_least_distance_qp(bmat, g, amat, b, *broken) is None


def test_an_indefinite_reduced_hessian_has_no_solution():
    bmat = np.diag([1.0, -1.0])
    args = np.ones(2), np.zeros((0, 2)), np.zeros(0), np.eye(2), np.ones(2)
    assert least_distance_qp(bmat, *args) is None
    assert compiled_least_distance_qp(bmat, *args) is None


def test_nearly_parallel_rows_as_the_sampled_constraints_give():
    """Rows of neighbouring instants differ in the 1e-9th digit: same step, multipliers summing alike."""
    rng = np.random.default_rng(8)
    bmat, g, amat, b, gmat, u = random_qp(rng, 10, 1, 12)
    gmat = np.repeat(gmat, 15, axis=0) + 1e-9 * rng.standard_normal((180, 10))
    u = np.repeat(u, 15)
    first, second = compiled_least_distance_qp(bmat, g, amat, b, gmat, u), least_distance_qp(bmat, g, amat, b,
                                                                                           gmat, u)
    assert first is not None and second is not None
    assert np.allclose(first.d, second.d, atol=1e-7)
    assert np.allclose(gmat.T @ first.z, gmat.T @ second.z, atol=1e-6 * (1.0 + np.abs(gmat.T @ second.z).max()))


def test_the_constants_are_the_references():
    """The compiled kernel repeats optim's tolerances (least_distance.cpp): they must not drift apart."""
    source = (Path(__file__).parents[2] / "core/optim/least_distance.cpp").read_text()
    constants = {name: float(value) for name, value in re.findall(r"constexpr \w+ (\w+) = ([0-9.e+-]+);", source)}
    assert constants == {"RANK_TOL": qp.RANK_TOL, "INCONSISTENT_TOL": qp.INCONSISTENT_TOL,
                         "FEASIBILITY_TOL": rows.FEASIBILITY_TOL, "NNLS_ITER_FACTOR": qp.NNLS_ITER_FACTOR}


def test_the_raw_kernel_refuses_inconsistent_shapes():
    with pytest.raises(ValueError, match="inconsistent shapes"):
        compiled(np.eye(2), np.ones(3), np.zeros((0, 2)), np.zeros(0), np.eye(2), np.ones(2))
