"""Finite-difference steps that respect the bounds.

The derivative evaluation itself lives in :mod:`optim.evaluator`, which evaluates all
missing derivatives at each perturbed point in one pass (objective, eq, ineq — the
same order as an ordinary evaluation, so callers can cache by ``x``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

FORWARD_REL_STEP = float(np.sqrt(np.finfo(float).eps))
CENTRAL_REL_STEP = float(np.cbrt(np.finfo(float).eps))


def forward_steps(x: FloatArray, lb: FloatArray, ub: FloatArray, rel_step: float) -> FloatArray:
    """Signed forward-difference steps ``h`` such that ``x + h e_j`` stays in bounds.

    Args:
        x: Point, inside the bounds.
        lb: Lower bounds.
        ub: Upper bounds.
        rel_step: Relative step; the step is ``rel_step * max(1, |x_j|)``.

    Returns:
        Steps of shape ``(n,)``; negative where a forward step would leave ``ub``.
        Where neither side has room for a full step, the larger side is used.

    """
    h = rel_step * np.maximum(1.0, np.abs(x))
    room_up = ub - x
    room_down = x - lb
    flip = (h > room_up) & (room_down > room_up)
    h = np.where(flip, -np.minimum(h, room_down), np.minimum(h, np.maximum(room_up, 0.0)))
    return h


def central_fits(x: FloatArray, lb: FloatArray, ub: FloatArray, h: FloatArray) -> NDArray[np.bool_]:
    """Which coordinates have room for a central difference ``x_j +- h_j``."""
    return (x + h <= ub) & (x - h >= lb)
