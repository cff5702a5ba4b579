"""The phase grids' two rules against SciPy's, whose rules they write out in numpy (issue 30)."""

import numpy as np
import pytest
from scipy.integrate import simpson
from scipy.interpolate import CubicSpline

from biped_gaits.motion.quadrature import cumulative_weights, simpson_weights, spline_integrals

AGREEMENT = 1e-13
"""Largest absolute difference from SciPy's weights (they are of order 1/points; observed ≤ 3e-16)."""
EXACT = 1e-13
"""Largest error of a rule on a polynomial it integrates exactly (roundoff)."""
POINTS = range(2, 42)
DENSE = (200, 210)
"""The dense check's quadratures (``refinement.DENSE_SAMPLES`` and 10 × a 21-node grid)."""


def cubic(tau):
    return 2.0 - 3.0 * tau + 5.0 * tau**2 - 7.0 * tau**3


def cubic_integral(tau):
    return 2.0 * tau - 1.5 * tau**2 + 5.0 / 3.0 * tau**3 - 1.75 * tau**4


def quadratic(tau):
    return 1.0 + 4.0 * tau - 6.0 * tau**2


@pytest.mark.parametrize("points", [*POINTS, *DENSE])
def test_simpson_weights_are_scipys(points):
    reference = simpson(np.eye(points), dx=1.0 / (points - 1), axis=0)
    assert np.abs(simpson_weights(points) - reference).max() <= AGREEMENT


@pytest.mark.parametrize("points", POINTS)
def test_spline_integrals_are_scipys_at_the_nodes_and_between(points):
    rng = np.random.default_rng(points)
    nodes = np.linspace(0.0, 1.0, points)
    at = np.concatenate([nodes, rng.uniform(0.0, 1.0, 60)])
    reference = CubicSpline(nodes, np.eye(points), axis=0).antiderivative()(at)
    assert np.abs(spline_integrals(points, at) - reference).max() <= AGREEMENT
    assert np.abs(cumulative_weights(points) - reference[:points]).max() <= AGREEMENT


@pytest.mark.parametrize("points", [3, 5, 9, 21, 41])
def test_simpson_is_exact_on_a_cubic_with_an_even_number_of_intervals(points):
    tau = np.linspace(0.0, 1.0, points)
    assert abs(simpson_weights(points) @ cubic(tau) - cubic_integral(1.0)) <= EXACT


@pytest.mark.parametrize("points", [4, 6, 20, 40])
def test_simpson_with_cartwrights_last_interval_is_exact_on_a_parabola(points):
    tau = np.linspace(0.0, 1.0, points)
    exact = 1.0 + 2.0 - 2.0  # ∫₀¹ 1 + 4τ − 6τ² dτ
    assert abs(simpson_weights(points) @ quadratic(tau) - exact) <= EXACT
    assert abs(simpson(quadratic(tau), dx=1.0 / (points - 1)) - exact) <= EXACT


@pytest.mark.parametrize("points", [4, 5, 7, 20, 41])
def test_the_spline_integrates_a_cubic_exactly_as_scipys_does(points):
    rng = np.random.default_rng(7)
    nodes = np.linspace(0.0, 1.0, points)
    at = np.concatenate([nodes, rng.uniform(0.0, 1.0, 40)])
    ours = spline_integrals(points, at) @ cubic(nodes)
    scipys = CubicSpline(nodes, cubic(nodes)).antiderivative()(at)
    assert np.abs(ours - cubic_integral(at)).max() <= EXACT
    assert np.abs(scipys - cubic_integral(at)).max() <= EXACT


def test_two_and_three_nodes_are_the_line_and_the_parabola():
    at = np.linspace(0.0, 1.0, 11)
    line = spline_integrals(2, at) @ np.array([1.0, 3.0])  # f = 1 + 2τ
    assert np.abs(line - (at + at**2)).max() <= EXACT
    parabola = spline_integrals(3, at) @ quadratic(np.linspace(0.0, 1.0, 3))
    assert np.abs(parabola - (at + 2.0 * at**2 - 2.0 * at**3)).max() <= EXACT


def test_the_cached_weights_are_shared_and_read_only():
    assert simpson_weights(9) is simpson_weights(9)
    assert cumulative_weights(9) is cumulative_weights(9)
    for weights in (simpson_weights(9), cumulative_weights(9)):
        with pytest.raises(ValueError, match="read-only"):
            weights[0] = 1.0
