"""Structured quasi-Newton matrix: a given objective Hessian approximation plus an SR1 estimate of the rest."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

EIGENVALUE_FLOOR = 1e-2
"""Smallest eigenvalue of the matrix handed to the QP (scaled units): it keeps the QP strictly convex where
the estimate is singular or indefinite, and bounds the step along those directions."""
SR1_SKIP = 1e-8
"""An SR1 update is skipped when ``|r's| < SR1_SKIP |r| |s|`` (Nocedal & Wright, eq. (6.26))."""


class StructuredSR1:
    """``B = eig_floor(H(x) + A)``: the user's ``H`` (Gauss–Newton, say) and a symmetric rank-one estimate ``A``.

    ``A`` learns what ``H`` misses of the Lagrangian's Hessian — constraint curvature times multipliers, the
    second-order terms of a least-squares objective — from the structured secant pairs ``(s, y - H(x+) s)``
    (Dennis & Schnabel, ch. 11). That remainder is indefinite in general: a damped BFGS estimate of it, which
    must stay positive definite, overestimates the curvature wherever the remainder is negative and makes the
    SQP converge linearly (gait 4 of table3: 57 iterations against 31). SR1 may go indefinite; the eigenvalues
    of the sum are floored at ``EIGENVALUE_FLOOR`` instead.

    Args:
        n: Dimension.

    """

    def __init__(self, n: int):
        self.remainder = np.zeros((n, n))
        self.identity = True
        """True while ``A`` is zero (fresh or just reset), as ``DampedBFGS.identity``."""
        self._combined: tuple[FloatArray, FloatArray] | None = None
        """The last ``(H, combined(H))``: the step, its line search and its corrections share one eigensolve."""

    def reset(self) -> None:
        """Forget the estimate: ``A = 0``."""
        self.remainder[...] = 0.0
        self.identity = True
        self._combined = None

    def combined(self, hessian: FloatArray) -> FloatArray:
        """``H + A`` with its eigenvalues floored at ``EIGENVALUE_FLOOR``.

        Where the sum is not finite or its eigenvalues do not converge (``H`` overflows at a point far outside
        the feasible set), the estimate is forgotten, and then ``H`` too: the floor times the identity.
        """
        if self._combined is not None and self._combined[0] is hessian:
            return self._combined[1]
        result = self._floored(hessian)
        self._combined = hessian, result
        return result

    def _floored(self, hessian: FloatArray) -> FloatArray:
        for matrix in (hessian + self.remainder, hessian):
            if np.all(np.isfinite(matrix)):
                try:
                    values, vectors = np.linalg.eigh(matrix)
                except np.linalg.LinAlgError:
                    pass
                else:
                    floored: FloatArray = (vectors * np.maximum(values, EIGENVALUE_FLOOR)) @ vectors.T
                    return floored
            self.reset()
        return EIGENVALUE_FLOOR * np.eye(len(hessian))

    def update(self, s: FloatArray, y: FloatArray, hessian: FloatArray) -> None:
        """SR1 update of ``A`` for the step ``s``, Lagrangian gradient change ``y`` and ``H`` at the new point.

        Skipped when ``r = y - (H + A) s`` is not finite or (nearly) orthogonal to ``s``, ``r = 0`` included.
        """
        r = y - hessian @ s - self.remainder @ s
        rs = float(r @ s)
        if not np.all(np.isfinite(r)) or abs(rs) <= SR1_SKIP * float(np.linalg.norm(r) * np.linalg.norm(s)):
            return
        self.remainder += np.outer(r, r / rs)
        self.identity = False
        self._combined = None
