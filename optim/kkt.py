"""KKT error (scaled) and constraint violation (unscaled)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

MULTIPLIER_NORMALIZATION = 100.0


def max_violation(c: FloatArray, h: FloatArray, x: FloatArray, lb: FloatArray, ub: FloatArray) -> float:
    """Largest violation of ``c == 0``, ``h <= 0`` and ``lb <= x <= ub`` (own units)."""
    v = max(float(np.max(np.abs(c), initial=0.0)), float(np.max(h, initial=0.0)))
    return max(v, float(np.max(lb - x, initial=0.0)), float(np.max(x - ub, initial=0.0)))


def kkt_error(g: FloatArray, je: FloatArray, ji: FloatArray, h: FloatArray, x: FloatArray,
              lb: FloatArray, ub: FloatArray, y: FloatArray, z: FloatArray, zbox: FloatArray) -> float:
    """Scaled KKT error: max of stationarity and complementarity.

    Stationarity is ``||g + je'y + ji'z + zbox||_inf`` and complementarity
    ``max(z_i |h_i|, |zbox_i| * distance to its bound)``, both divided by
    ``s_d = max(1, mean(|multipliers|) / 100)`` as in IPOPT, so that large
    multipliers do not make the test unreachable.  All inputs are in scaled units.

    Args:
        g: Scaled objective gradient.
        je: Scaled equality Jacobian.
        ji: Scaled inequality Jacobian.
        h: Scaled inequality values.
        x: Point.
        lb: Lower bounds.
        ub: Upper bounds.
        y: Equality multipliers.
        z: Inequality multipliers (non-negative).
        zbox: Bound multipliers (zero where the bound is infinite).

    Returns:
        The KKT error.

    """
    r = g + je.T @ y + ji.T @ z + zbox
    count = y.size + z.size + zbox.size
    mean = (np.abs(y).sum() + z.sum() + np.abs(zbox).sum()) / count
    sd = max(1.0, mean / MULTIPLIER_NORMALIZATION)
    comp = float(np.max(z * np.abs(h), initial=0.0))
    dist = np.where(zbox > 0, ub - x, x - lb)
    active = zbox != 0
    if active.any():
        comp = max(comp, float(np.max(np.abs(zbox[active]) * dist[active])))
    return max(float(np.max(np.abs(r), initial=0.0)), comp) / sd
