"""Phase grids: the instants where a phase is evaluated, in its own parameter, and the quadratures on them."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
from scipy.integrate import simpson
from scipy.interpolate import CubicSpline

COINCIDENT = 1e-12
"""Instants closer than this (in the phase's parameter) are one instant of a grid."""


@cache
def simpson_weights(points: int) -> np.ndarray:
    """Weights ``w`` with ``∫₀¹ f dτ ≈ w @ f(τ)`` on ``points`` evenly spaced nodes (composite Simpson).

    Read-only: the array is shared between callers.
    """
    weights = simpson(np.eye(points), dx=1.0 / (points - 1), axis=0)
    weights.setflags(write=False)
    return weights


def spline_integrals(points: int, at: np.ndarray) -> np.ndarray:
    """Matrix ``C`` (len(at), points) with ``∫₀^{at_j} f dτ ≈ (C @ f(τ))[j]``.

    ``f`` is sampled on ``points`` evenly spaced nodes of [0, 1]; the integral is that of the not-a-knot cubic
    spline through the samples (error O(h⁴)).
    """
    nodes = np.linspace(0.0, 1.0, points)
    return CubicSpline(nodes, np.eye(points), axis=0).antiderivative()(np.asarray(at, dtype=float))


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
