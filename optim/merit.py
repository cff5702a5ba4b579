"""l1 merit function with Powell's per-constraint penalties (scaled units), as in SLSQP.

``phi(x) = f + sum_i rho_i |c_i| + sum_j rho_j max(h_j, 0)``; after every QP the
penalties follow Powell's rule ``rho <- max(|lambda|, (rho + |lambda|) / 2)`` with the QP
multipliers ``lambda``.  Since ``rho_i >= |lambda_i|`` the QP step is a descent direction
of ``phi``, and penalties driven up by the huge multipliers of a nearly inconsistent
linearization come back down geometrically once the multipliers do.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


def l1_violation(c: FloatArray, h: FloatArray) -> float:
    """``||c||_1 + ||max(h, 0)||_1`` for (scaled) equality values ``c`` and inequalities ``h``."""
    return float(np.abs(c).sum() + np.maximum(h, 0.0).sum())


class Penalties:
    """Per-constraint penalty weights of the l1 merit function.

    Args:
        m_eq: Number of equality constraints.
        m_in: Number of inequality constraints.
        max_penalty: Upper limit of every weight.

    """

    def __init__(self, m_eq: int, m_in: int, max_penalty: float):
        self.eq = np.zeros(m_eq)
        self.ineq = np.zeros(m_in)
        self.max_penalty = max_penalty

    def update(self, y: FloatArray, z: FloatArray) -> None:
        """Powell's update with equality multipliers ``y`` and inequality multipliers ``z``."""
        for rho, lam in ((self.eq, np.abs(y)), (self.ineq, np.abs(z))):
            np.minimum(np.maximum(lam, 0.5 * (rho + lam)), self.max_penalty, out=rho)

    def raise_to(self, eq: FloatArray, rows: NDArray[np.intp], ineq: FloatArray) -> None:
        """Raise the equality weights to ``eq`` and the weights of inequalities ``rows`` to ``ineq``."""
        np.maximum(self.eq, eq, out=self.eq)
        self.ineq[rows] = np.maximum(self.ineq[rows], ineq)

    def weighted_violation(self, c: FloatArray, h: FloatArray) -> float:
        """``sum rho_i |c_i| + sum rho_j max(h_j, 0)``."""
        return float(self.eq @ np.abs(c) + self.ineq @ np.maximum(h, 0.0))

    def merit(self, f: float, c: FloatArray, h: FloatArray) -> float:
        """Merit value at a point with (scaled) objective ``f`` and constraint values ``c``, ``h``."""
        return f + self.weighted_violation(c, h)

    @property
    def largest(self) -> float:
        """Largest weight (for the iteration log)."""
        return float(max(np.max(self.eq, initial=0.0), np.max(self.ineq, initial=0.0)))
