"""Powell-damped BFGS approximation of the Lagrangian Hessian."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

DAMPING_THRESHOLD = 0.2
MAX_DIAGONAL = 1e12
MIN_DIAGONAL = 1e-12
MAX_CONDITION = 1e8
"""Condition number above which the matrix restarts: beyond it the steps follow the few
stiff eigen-directions only (and the least-distance QPs lose accuracy)."""


class DampedBFGS:
    """Positive-definite quasi-Newton matrix with Powell's damping.

    The matrix starts as the identity; the first update after a (re)start sets it to
    ``(|y| / |s|) I`` before applying the BFGS formula.  Damping replaces ``y`` by
    ``theta*y + (1-theta)*B s`` whenever ``s'y < 0.2 s'Bs``, which keeps ``B`` positive
    definite.  When the update makes ``B`` ill-conditioned (condition number above
    ``MAX_CONDITION``) it restarts from the scaled identity ``(|y| / |s|) I`` of the
    latest (damped) pair.

    The scale ``|y| / |s|`` is the geometric mean of the curvature along the step,
    ``s'y / s's``, and the Shanno–Phua ``y'y / s'y``, the largest curvature the step
    sees (Cauchy–Schwarz puts it between the two).  Damping lets an update lower the
    curvature along ``s`` only by the factor 0.2, while raising it is unrestricted: with
    Shanno–Phua the few stiff directions of a constrained Lagrangian (constraint
    curvature times large multipliers) put every eigenvalue up there and shrink all
    steps for hundreds of iterations; the Rayleigh quotient alone goes to the other
    extreme when ``s'y`` is nearly zero (long steps that the line search cuts down).

    With ``scaled`` false the matrix starts, and restarts, as the identity and is never rescaled (as Kraft's
    SLSQP): with exact derivatives on the gait problems this takes 3 to 5 times fewer iterations (gait 1 of
    table3: 37 instead of 179), the scaled start suits finite-difference noise and the HS library.

    Args:
        n: Dimension.
        scaled: Rescale the identity by ``|y| / |s|`` at the first update after each (re)start.

    """

    def __init__(self, n: int, scaled: bool = True):
        self.matrix = np.eye(n)
        self.scaled = scaled
        self.fresh = scaled
        self.identity = True
        self._bs = np.empty(n)

    def reset(self, scale: float = 1.0) -> None:
        """Return to ``scale`` times the identity (the identity when not ``scaled``)."""
        scale = scale if self.scaled else 1.0
        self.matrix[...] = 0.0
        np.fill_diagonal(self.matrix, scale)
        self.fresh = self.scaled
        self.identity = scale == 1.0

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
                self.reset(float(np.clip(np.sqrt(yy / ss), MIN_DIAGONAL, MAX_DIAGONAL)))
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
        if not np.all(np.isfinite(b)):
            self.reset()
            return
        eig = np.linalg.eigvalsh(b)
        if eig[0] <= MIN_DIAGONAL or eig[-1] > MAX_DIAGONAL or eig[-1] > MAX_CONDITION * eig[0]:
            self.reset(float(np.clip(np.sqrt(float(y @ y) / ss), MIN_DIAGONAL, MAX_DIAGONAL)))
            return
        self.fresh = False
        self.identity = False
