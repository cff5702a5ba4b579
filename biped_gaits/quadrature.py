"""Quadrature weights on the uniform phase grids."""

from __future__ import annotations

from functools import cache

import numpy as np
from scipy.integrate import simpson


@cache
def simpson_weights(points: int) -> np.ndarray:
    """Weights ``w`` with ``∫₀¹ f dτ ≈ w @ f(τ)`` on ``points`` evenly spaced nodes (composite Simpson).

    Read-only: the array is shared between callers.
    """
    weights = simpson(np.eye(points), dx=1.0 / (points - 1), axis=0)
    weights.setflags(write=False)
    return weights
