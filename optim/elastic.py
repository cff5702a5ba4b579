"""Elastic (l1-penalized) QP subproblem for inconsistent linearizations.

With slacks ``p, q >= 0`` (equalities) and ``t >= 0`` (the *soft* inequalities) it solves::

    min  0.5 d'Bd + g'd + w (1'p + 1'q + 1't)
    s.t. Je d - p + q = -c,   Ji_S d - t <= -h_S,   Ji_H d <= -h_H,
         lb - x <= d <= ub - x,  p, q, t >= 0

Only inequalities that are violated or nearly active at the current point
(``h_i > -ELASTIC_MARGIN``, the set ``S``) get a slack; the others (``H``) stay
hard.  ``d = 0`` is then always feasible (iterates stay within the bounds), while
the QP has ``n + 2 m_eq + |S|`` variables instead of ``n + 2 m_eq + m_in`` — with
hundreds of sampled inequalities this is the difference between milliseconds and
seconds per dense QP solve.  With ``g = 0`` it is the feasibility (minimum
linearized violation) QP.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from optim.qp import DenseQP, QPSolution

FloatArray = NDArray[np.float64]

SLACK_REGULARIZATION = 1e-10
ELASTIC_MARGIN = 1e-6


@dataclass
class ElasticSolution:
    """Solution of the elastic QP restricted to the original variables.

    Attributes:
        qp: Solution with ``d``, ``y``, ``z``, ``zbox`` cut to the original sizes.
        linear_violation: ``1'p + 1'q + 1't``, the l1 violation of the linearization.

    """

    qp: QPSolution
    linear_violation: float


class ElasticQP:
    """Builds and solves the elastic QP.

    Args:
        n: Number of variables.
        m_eq: Number of equality constraints.
        m_in: Number of inequality constraints.
        solver: QP solver to use (separate from the normal-mode solver).

    """

    def __init__(self, n: int, m_eq: int, m_in: int, solver: DenseQP):
        self.n, self.m_eq, self.m_in = n, m_eq, m_in
        self.solver = solver

    def solve(self, b: FloatArray, g: FloatArray, je: FloatArray, ji: FloatArray, c: FloatArray,
              h: FloatArray, lbox: FloatArray, ubox: FloatArray, weight: float) -> ElasticSolution:
        """Solve the elastic QP for the scaled linearization ``(g, je, ji, c, h)``."""
        n, m_eq = self.n, self.m_eq
        soft = np.flatnonzero(h > -ELASTIC_MARGIN)
        big = n + 2 * m_eq + soft.size
        hess = np.zeros((big, big))
        hess[:n, :n] = b
        idx = np.arange(n, big)
        hess[idx, idx] = SLACK_REGULARIZATION
        grad = np.full(big, weight)
        grad[:n] = g
        a = np.zeros((m_eq, big))
        a[:, :n] = je
        a[:, n:n + m_eq] = -np.eye(m_eq)
        a[:, n + m_eq:n + 2 * m_eq] = np.eye(m_eq)
        cmat = np.zeros((self.m_in, big))
        cmat[:, :n] = ji
        cmat[soft, n + 2 * m_eq + np.arange(soft.size)] = -1.0
        lo = np.zeros(big)
        lo[:n] = lbox
        hi = np.full(big, np.inf)
        hi[:n] = ubox
        sol = self.solver.solve(hess, grad, a, -c, cmat, -h, lo, hi)
        if sol.infeasible:  # impossible (d = 0 is feasible): a bad warm start; retry cold
            self.solver.forget()
            sol = self.solver.solve(hess, grad, a, -c, cmat, -h, lo, hi)
        d = np.clip(sol.d[:n], lbox, ubox)
        # An inexact (iteration-limited) solution is still a usable step: its l1
        # linearized violation is measured directly instead of read off the slacks.
        usable = bool(sol.ok or (not sol.infeasible and np.all(np.isfinite(d))))
        linear = float(np.abs(c + je @ d).sum() + np.maximum(h + ji @ d, 0.0).sum()) if usable else np.inf
        cut = QPSolution(d=d, y=sol.y, z=sol.z, zbox=sol.zbox[:n], ok=usable, infeasible=sol.infeasible)
        return ElasticSolution(qp=cut, linear_violation=linear)
