"""Phase grids: the instants where a phase is evaluated, in its own parameter, and the quadratures on them.

The two rules are SciPy's, written out in numpy so that a phase's import costs no SciPy (issue 30):
``simpson_weights`` is ``scipy.integrate.simpson`` on evenly spaced nodes, ``spline_integrals`` the integral of
``scipy.interpolate.CubicSpline``'s default (not-a-knot) spline; ``tests/test_quadrature.py`` holds them to SciPy.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np

COINCIDENT = 1e-12
"""Instants closer than this (in the phase's parameter) are one instant of a grid."""


@cache
def simpson_weights(points: int) -> np.ndarray:
    """Weights ``w`` with ``∫₀¹ f dτ ≈ w @ f(τ)`` on ``points`` (≥ 2) evenly spaced nodes (composite Simpson).

    With ``h = 1/(points − 1)``: Simpson's ``h/3 (f₀ + 4 f₁ + f₂)`` on each pair of intervals. An odd number of
    intervals (an even ``points`` ≥ 4) ends with Cartwright's correction for the last one,
    ``h/12 (−f₋₃ + 8 f₋₂ + 5 f₋₁)`` (the parabola through the last three nodes, integrated over the last
    interval); two points are the trapezoid. The same weights as ``scipy.integrate.simpson(np.eye(points),
    dx=h, axis=0)`` (SciPy ≥ 1.11). Read-only: the array is shared between callers.
    """
    h = 1.0 / (points - 1)
    weights = np.zeros(points)
    if points == 2:
        weights[:] = h / 2.0
    else:
        paired = points - 1 - (points - 1) % 2  # the intervals that Simpson's pairs cover
        weights[0:paired:2] += h / 3.0
        weights[1:paired:2] += 4.0 * h / 3.0
        weights[2:paired + 1:2] += h / 3.0
        if paired < points - 1:
            weights[-3:] += np.array([-1.0, 8.0, 5.0]) * h / 12.0
    weights.setflags(write=False)
    return weights


@cache
def _spline_slopes(points: int) -> np.ndarray:
    """``S`` (points, points), 1/unit of τ: the slopes ``f'(τ_i) = (S @ f(τ))_i`` of the not-a-knot spline.

    The spline through samples on ``points`` evenly spaced nodes of [0, 1] in its Hermite form: its value and
    slope at each node. Its slopes solve the continuity of its curvature at the inner nodes,
    ``s_{i−1} + 4 s_i + s_{i+1} = 3 (f_{i+1} − f_{i−1})/h``, and not-a-knot at either end (one cubic on the first
    two intervals, and on the last two): ``s₀ + 2 s₁ = (−5 f₀ + 4 f₁ + f₂)/(2h)`` and its mirror image. Two
    nodes are the line through them; for three, not-a-knot's two conditions are one, and the spline is the
    parabola through them. As ``scipy.interpolate.CubicSpline``. Read-only.
    """
    h = 1.0 / (points - 1)
    if points == 2:
        slopes = np.array([[-1.0, 1.0], [-1.0, 1.0]]) / h
    elif points == 3:
        slopes = np.array([[-3.0, 4.0, -1.0], [-1.0, 0.0, 1.0], [1.0, -4.0, 3.0]]) / (2.0 * h)
    else:
        system, rhs = np.zeros((points, points)), np.zeros((points, points))
        inner = np.arange(1, points - 1)
        system[inner, inner - 1] = system[inner, inner + 1] = 1.0
        system[inner, inner] = 4.0
        rhs[inner, inner - 1], rhs[inner, inner + 1] = -3.0 / h, 3.0 / h
        system[0, :2], rhs[0, :3] = (1.0, 2.0), np.array([-5.0, 4.0, 1.0]) / (2.0 * h)
        system[-1, -2:], rhs[-1, -3:] = (2.0, 1.0), np.array([-1.0, -4.0, 5.0]) / (2.0 * h)
        slopes = np.linalg.solve(system, rhs)
    slopes.setflags(write=False)
    return slopes


def spline_integrals(points: int, at: np.ndarray) -> np.ndarray:
    """Matrix ``C`` (len(at), points) with ``∫₀^{at_j} f dτ ≈ (C @ f(τ))[j]``.

    ``f`` is sampled on ``points`` (≥ 2) evenly spaced nodes of [0, 1]; the integral is that of the not-a-knot
    cubic spline through the samples (``_spline_slopes``; error O(h⁴)), exact on each of its cubics. ``at`` (m,)
    in [0, 1]; outside, the end cubics go on.
    """
    at = np.asarray(at, dtype=float)
    h = 1.0 / (points - 1)
    nodes = np.linspace(0.0, 1.0, points)
    slopes, values = _spline_slopes(points), np.eye(points)
    # A whole interval's integral: the trapezoid and the Hermite cubic's correction h²/12 (s_i − s_{i+1}).
    whole = h / 2.0 * (values[:-1] + values[1:]) + h * h / 12.0 * (slopes[:-1] - slopes[1:])
    before = np.concatenate([np.zeros((1, points)), np.cumsum(whole, axis=0)])
    interval = np.clip(np.searchsorted(nodes, at, side="right") - 1, 0, points - 2)
    u = ((at - nodes[interval]) / h)[:, None]  # the fraction of the interval, 0 to 1
    # ∫₀ᵘ of the Hermite basis: the values' 2u³ − 3u² + 1 and 3u² − 2u³, the slopes' u³ − 2u² + u and u³ − u².
    first, second = u - u**3 + u**4 / 2.0, u**3 - u**4 / 2.0
    first_slope, second_slope = u**2 / 2.0 - 2.0 * u**3 / 3.0 + u**4 / 4.0, u**4 / 4.0 - u**3 / 3.0
    return (before[interval] + h * (first * values[interval] + second * values[interval + 1])
            + h * h * (first_slope * slopes[interval] + second_slope * slopes[interval + 1]))


@cache
def cumulative_weights(points: int) -> np.ndarray:
    """``spline_integrals`` at the nodes themselves: ``∫₀^{τ_i} f dτ ≈ (C @ f(τ))[i]``. Read-only."""
    weights = spline_integrals(points, np.linspace(0.0, 1.0, points))
    weights.setflags(write=False)
    return weights


@dataclass(frozen=True)
class PhaseGrid:
    """Where a phase is evaluated, in its own parameter (``τ = t/T``, or a toe rotation's path parameter ``s``).

    The optimizer's evenly spaced nodes, and other instants, with two quadratures.

    The nodes carry the discretized dynamics: a toe rotation integrates its time law ``ṡ(s)`` on them (eqs.
    (22), (23)) and reads it at the other instants from the integral of the cubic spline through the nodes
    (``law``), so that adding instants adds samples of the same motion. The criterion's quadrature
    (``weights``) is on the nodes or on another set of evenly spaced instants (``quadrature``).

    Attributes:
        points: (N,) sorted instants in [0, 1], 0 and 1 included.
        weights: (N,) ``∫₀¹ f dτ ≈ weights @ f(points)``; 0 at the instants outside the quadrature.
        nodes: (n,) positions in ``points`` of the n evenly spaced nodes.
        law: (N, n) ``∫₀^{points_i} f dτ ≈ (law @ f(points[nodes]))_i`` (``spline_integrals``).
        quadrature: positions in ``points`` of the quadrature's evenly spaced instants.
    """

    points: np.ndarray
    weights: np.ndarray
    nodes: np.ndarray
    law: np.ndarray
    quadrature: np.ndarray

    @classmethod
    def even(cls, nodes: int) -> PhaseGrid:
        """The ``nodes`` evenly spaced nodes alone, Simpson's rule on them (the optimizer's grid)."""
        return _even(nodes)

    @classmethod
    def build(cls, nodes: int, instants: np.ndarray | None = None, quadrature: int | None = None) -> PhaseGrid:
        """``nodes`` evenly spaced nodes and the ``instants`` (each in (0, 1)).

        The criterion is Simpson's rule on ``quadrature`` evenly spaced instants (added too), on the nodes by
        default.
        """
        base = np.linspace(0.0, 1.0, nodes)
        even = np.linspace(0.0, 1.0, quadrature) if quadrature is not None else base
        points = np.concatenate([base, even, np.empty(0) if instants is None else np.asarray(instants, dtype=float)])
        order = np.argsort(points, kind="stable")
        # An instant within COINCIDENT of an earlier one (a node first) is that one.
        first = np.ones(len(points), dtype=bool)
        first[1:] = np.diff(points[order]) > COINCIDENT
        position = np.cumsum(first) - 1
        where = np.empty(len(points), dtype=int)
        where[order] = position
        merged = points[order[first]]
        node_positions, quadrature_positions = where[:nodes], where[nodes:nodes + len(even)]
        merged[node_positions] = base  # a node stands for the instants that coincide with it
        weights = np.zeros(len(merged))
        weights[quadrature_positions] = simpson_weights(len(even))
        return cls(merged, weights, node_positions, spline_integrals(nodes, merged), quadrature_positions)

    @property
    def instants(self) -> np.ndarray:
        """The instants that are neither nodes nor in the quadrature (the rows a refinement added)."""
        extra = np.ones(len(self.points), dtype=bool)
        extra[self.nodes] = extra[self.quadrature] = False
        return self.points[extra]


@cache
def _even(nodes: int) -> PhaseGrid:
    positions = np.arange(nodes)
    return PhaseGrid(np.linspace(0.0, 1.0, nodes), simpson_weights(nodes), positions, cumulative_weights(nodes),
                     positions)
