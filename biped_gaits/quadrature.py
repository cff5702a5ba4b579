"""Quadrature weights on the uniform phase grids."""

from __future__ import annotations

from functools import cache

import numpy as np
from scipy.integrate import simpson
from scipy.interpolate import CubicSpline


@cache
def simpson_weights(points: int) -> np.ndarray:
    """Weights ``w`` with ``∫₀¹ f dτ ≈ w @ f(τ)`` on ``points`` evenly spaced nodes (composite Simpson).

    Read-only: the array is shared between callers.
    """
    weights = simpson(np.eye(points), dx=1.0 / (points - 1), axis=0)
    weights.setflags(write=False)
    return weights


@cache
def cumulative_weights(points: int) -> np.ndarray:
    """Matrix ``C`` with ``∫₀^{τ_i} f dτ ≈ (C @ f(τ))[i]`` on ``points`` evenly spaced nodes of [0, 1].

    The integral of the not-a-knot cubic spline through the samples (error O(h⁴)). Read-only.
    """
    tau = np.linspace(0.0, 1.0, points)
    columns = [CubicSpline(tau, unit).antiderivative()(tau) for unit in np.eye(points)]
    weights = np.column_stack(columns)
    weights.setflags(write=False)
    return weights
