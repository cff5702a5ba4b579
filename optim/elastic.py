"""Elastic (l1-penalized) QP subproblem for inconsistent linearizations.

With slacks ``p, q >= 0`` (equalities) and ``t >= 0`` (inequalities) it solves::

    min  0.5 d'Bd + g'd + w (1'p + 1'q + 1't)
    s.t. Je d - p + q = -c,   Ji d - t <= -h,   lb - x <= d <= ub - x,  p, q, t >= 0

which is always feasible (bounds on ``x`` are kept hard; iterates stay within them).
With ``g = 0`` it is the feasibility (minimum linearized violation) QP.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from optim.qp import DenseQP, QPSolution

FloatArray = NDArray[np.float64]

SLACK_REGULARIZATION = 1e-10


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
    """Builds and solves the elastic QP, re-using its matrices between iterations.

    Args:
        n: Number of variables.
        m_eq: Number of equality constraints.
        m_in: Number of inequality constraints.
        solver: QP solver to use (separate from the normal-mode solver).

    """

    def __init__(self, n: int, m_eq: int, m_in: int, solver: DenseQP):
        self.n, self.m_eq, self.m_in = n, m_eq, m_in
        big = n + 2 * m_eq + m_in
        self.solver = solver
        self.h = np.zeros((big, big))
        idx = np.arange(n, big)
        self.h[idx, idx] = SLACK_REGULARIZATION
        self.g = np.zeros(big)
        self.a = np.zeros((m_eq, big))
        self.a[:, n:n + m_eq] = -np.eye(m_eq)
        self.a[:, n + m_eq:n + 2 * m_eq] = np.eye(m_eq)
        self.c = np.zeros((m_in, big))
        self.c[:, n + 2 * m_eq:] = -np.eye(m_in)
        self.lbox = np.zeros(big)
        self.ubox = np.full(big, np.inf)

    def solve(self, b: FloatArray, g: FloatArray, je: FloatArray, ji: FloatArray, c: FloatArray,
              h: FloatArray, lbox: FloatArray, ubox: FloatArray, weight: float) -> ElasticSolution:
        """Solve the elastic QP for the scaled linearization ``(g, je, ji, c, h)``."""
        n = self.n
        self.h[:n, :n] = b
        self.g[:n] = g
        self.g[n:] = weight
        self.a[:, :n] = je
        self.c[:, :n] = ji
        self.lbox[:n] = lbox
        self.ubox[:n] = ubox
        sol = self.solver.solve(self.h, self.g, self.a, -c, self.c, -h, self.lbox, self.ubox)
        slack = np.maximum(sol.d[n:], 0.0)
        cut = QPSolution(d=sol.d[:n], y=sol.y, z=sol.z, zbox=sol.zbox[:n], ok=sol.ok,
                         infeasible=sol.infeasible)
        return ElasticSolution(qp=cut, linear_violation=float(slack.sum()))
