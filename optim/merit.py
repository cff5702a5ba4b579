"""l1 exact-penalty merit function and its penalty-parameter rule (scaled units)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

MULTIPLIER_MARGIN = 1.1
PENALTY_GROWTH = 1.5
DESCENT_FRACTION = 0.1


def l1_violation(c: FloatArray, h: FloatArray) -> float:
    """``||c||_1 + ||max(h, 0)||_1`` for (scaled) equality values ``c`` and inequalities ``h``."""
    return float(np.abs(c).sum() + np.maximum(h, 0.0).sum())


def merit(f: float, violation: float, penalty: float) -> float:
    """l1 merit value ``f + penalty * violation``."""
    return f + penalty * violation


def predicted_reduction(gd: float, dbd: float, penalty: float, violation: float, linear_violation: float) -> float:
    """Reduction of the merit model ``f + g'd + d'Bd/2 + penalty*linearized violation``."""
    return -(gd + 0.5 * dbd) + penalty * (violation - linear_violation)


def update_penalty(penalty: float, max_multiplier: float, gd: float, dbd: float,
                   violation: float, linear_violation: float, max_penalty: float) -> float:
    """Increase the penalty when needed (never decreases it).

    The penalty must exceed the largest constraint multiplier (exactness of the l1
    merit), and the model must predict a reduction of at least ``DESCENT_FRACTION``
    of ``penalty * (violation - linear_violation)`` (Byrd–Nocedal rule).

    Args:
        penalty: Current penalty.
        max_multiplier: ``max |multiplier|`` of the equality/inequality constraints.
        gd: ``g'd``.
        dbd: ``d'Bd``.
        violation: l1 violation at the current point.
        linear_violation: l1 violation of the linearization after the step.
        max_penalty: Upper limit.

    Returns:
        The new penalty.

    """
    required = MULTIPLIER_MARGIN * max_multiplier
    decrease = violation - linear_violation
    if decrease > 0.0:
        required = max(required, (gd + 0.5 * dbd) / ((1.0 - DESCENT_FRACTION) * decrease))
    if penalty < required:
        penalty = max(required, PENALTY_GROWTH * penalty)
    return min(penalty, max_penalty)
