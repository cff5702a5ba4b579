"""Powell-damped BFGS approximation of the Lagrangian Hessian."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

DAMPING_THRESHOLD = 0.2
MAX_DIAGONAL = 1e12
MIN_DIAGONAL = 1e-12


class DampedBFGS:
    """Positive-definite quasi-Newton matrix with Powell's damping.

    The matrix starts as the identity; the first update rescales it by
    ``y'y / s'y`` (Shanno–Phua) before applying the BFGS formula.  Damping replaces
    ``y`` by ``theta*y + (1-theta)*B s`` whenever ``s'y < 0.2 s'Bs``, which keeps
    ``B`` positive definite.

    Args:
        n: Dimension.

    """

    def __init__(self, n: int):
        self.matrix = np.eye(n)
        self.fresh = True
        self._bs = np.empty(n)

    def reset(self) -> None:
        """Return to the (unscaled) identity."""
        self.matrix[...] = 0.0
        np.fill_diagonal(self.matrix, 1.0)
        self.fresh = True

    def update(self, s: FloatArray, y: FloatArray) -> None:
        """Apply the damped BFGS update for step ``s`` and gradient change ``y``.

        Tiny steps are skipped; a non-finite or badly scaled result triggers a reset.
        """
        ss = float(s @ s)
        if ss <= 1e-30 or not np.all(np.isfinite(y)):
            return
        b = self.matrix
        if self.fresh:
            sy = float(s @ y)
            yy = float(y @ y)
            if sy > 1e-12 * np.sqrt(ss * yy):
                b *= np.clip(yy / sy, MIN_DIAGONAL, MAX_DIAGONAL)
        np.dot(b, s, out=self._bs)
        bs = self._bs
        sbs = float(s @ bs)
        sy = float(s @ y)
        if sbs <= 0.0:
            self.reset()
            return
        if sy < DAMPING_THRESHOLD * sbs:
            theta = (1.0 - DAMPING_THRESHOLD) * sbs / (sbs - sy)
            y = theta * y + (1.0 - theta) * bs
            sy = float(s @ y)
        b += np.outer(y, y / sy) - np.outer(bs, bs / sbs)
        b += b.T
        b *= 0.5
        diag = np.diagonal(b)
        if not np.all(np.isfinite(diag)) or diag.min() <= MIN_DIAGONAL or diag.max() > MAX_DIAGONAL:
            self.reset()
            return
        self.fresh = False
