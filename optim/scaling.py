"""Automatic gradient-based scaling of objective and constraints.

Following IPOPT's ``gradient-based`` scaling, each function is multiplied by
``min(1, max_gradient / ||its gradient at x0||_inf)``: functions whose gradient at
x0 is larger than ``max_gradient`` (default 100) are scaled down so that it equals
``max_gradient``; others are left alone.  User-provided factors override this.
The SQP works with the scaled functions; the stationarity and complementarity
parts of the KKT test are measured in scaled units, feasibility in unscaled units.
Variables are not scaled.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import OptionError

FloatArray = NDArray[np.float64]

MIN_SCALE = 1e-8


@dataclass(frozen=True)
class Scaling:
    """Positive multipliers applied to the objective and to each constraint.

    Attributes:
        objective: Factor for the objective.
        eq: Factors for the equality constraints, shape ``(m_eq,)``.
        ineq: Factors for the inequality constraints, shape ``(m_in,)``.

    """

    objective: float
    eq: FloatArray
    ineq: FloatArray


def _factor(row_norms: FloatArray, max_gradient: float) -> FloatArray:
    out = np.ones_like(row_norms)
    big = row_norms > max_gradient
    out[big] = max_gradient / row_norms[big]
    return np.maximum(out, MIN_SCALE)


def _override(value: ArrayLike | None, default: FloatArray, name: str) -> FloatArray:
    if value is None:
        return default
    arr = np.broadcast_to(np.asarray(value, dtype=float), default.shape).copy()
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise OptionError(f"{name} must contain finite positive scale factors.")
    return arr


def compute_scaling(
    g: FloatArray,
    je: FloatArray,
    ji: FloatArray,
    enabled: bool,
    max_gradient: float,
    objective_scale: float | None = None,
    eq_scale: ArrayLike | None = None,
    ineq_scale: ArrayLike | None = None,
) -> Scaling:
    """Compute scale factors from the derivatives at x0.

    Args:
        g: Objective gradient at x0.
        je: Equality Jacobian at x0.
        ji: Inequality Jacobian at x0.
        enabled: If False, automatic factors are all 1.
        max_gradient: Target bound on scaled gradient norms.
        objective_scale: Explicit objective factor (overrides automatic).
        eq_scale: Explicit equality factors, scalar or ``(m_eq,)``.
        ineq_scale: Explicit inequality factors, scalar or ``(m_in,)``.

    Returns:
        The scaling.

    """
    if enabled:
        fs = _factor(np.array([np.max(np.abs(g), initial=0.0)]), max_gradient)
        es = _factor(np.max(np.abs(je), axis=1, initial=0.0), max_gradient)
        is_ = _factor(np.max(np.abs(ji), axis=1, initial=0.0), max_gradient)
    else:
        fs, es, is_ = np.ones(1), np.ones(je.shape[0]), np.ones(ji.shape[0])
    fs = _override(objective_scale, fs, "objective_scale")
    return Scaling(objective=float(fs[0]), eq=_override(eq_scale, es, "eq_scale"),
                   ineq=_override(ineq_scale, is_, "ineq_scale"))
