"""Elastic QP subproblem for inconsistent linearizations.

With slacks ``p, q >= 0`` (equalities) and ``t >= 0`` (the inequalities violated at the
current point, set ``V``) it solves::

    min  0.5 d'Bd + g'd + sum_k w_k (s_k + SLACK_CURVATURE s_k^2 / 2)   over slacks s = (p, q, t)
    s.t. c + Je d = p - q,   h_V + Ji_V d <= t,   h_S + Ji_S d <= 0,
         lb - x <= d <= ub - x,  p, q, t >= 0

``d = 0`` with slacks equal to the current violations is feasible by construction,
so the QP is always consistent.  The small quadratic slack term keeps the Hessian
positive definite for the least-distance solver; otherwise the penalty is the
exact l1 penalty ``sum w_k s_k`` (SNOPT's elastic mode), with per-row weights so
that the QP minimizes the model of the SQP's per-constraint l1 merit function.
With ``g = 0`` and large weights it is the feasibility (minimum linearized
violation) QP.

The constraints do not depend on the weights: an ``ElasticQP`` builds them once per linearization, and the
SQP's feasibility QPs and steering loop (up to ten solves an iteration) change only the objective.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .qp import QPSolution, QPSolver, solve_qp
from .rows import Rows

FloatArray = NDArray[np.float64]

SLACK_CURVATURE = 1e-2


class ElasticQP:
    """The elastic QP's constraints at one linearization, for solves with any weights and gradient.

    Args:
        je: Equality Jacobian; the linearized equalities are ``c + je d = 0``.
        c: Equality values.
        rows: Inequality rows ``G d <= u`` (linearized inequalities, then bound rows).
        u: Their right-hand sides.
        soft: Indices of the rows of ``G`` that get a slack (those violated at ``d = 0``).

    """

    def __init__(self, je: FloatArray, c: FloatArray, rows: Rows, u: FloatArray, soft: NDArray[np.intp]):
        n, m_eq, m = je.shape[1], c.size, u.size
        ns = 2 * m_eq + soft.size
        self.n, self.m, self.slacks = n, m, ns
        self.a = np.hstack([je, -np.eye(m_eq), np.eye(m_eq), np.zeros((m_eq, soft.size))])
        self.b = -c
        matrix = np.zeros((m + ns, n + ns))
        matrix[:m, :n] = rows.matrix
        matrix[soft, n + 2 * m_eq + np.arange(soft.size)] = -1.0
        matrix[m:, n:] = -np.eye(ns)
        self.rows = Rows(matrix)
        self.u = np.concatenate([u, np.zeros(ns)])

    def solve(self, bmat: FloatArray, g: FloatArray, eq_weights: FloatArray, soft_weights: FloatArray,
              solver: QPSolver | None = None) -> QPSolution | None:
        """Solve the elastic QP with the Hessian ``bmat`` and gradient ``g`` of ``d``, and these slack weights.

        Args:
            bmat: Positive definite Hessian, ``(n, n)``.
            g: Gradient.
            eq_weights: Weights of the slacks ``p`` and ``q`` of each equality.
            soft_weights: Weights of the slacks of the rows ``soft``.
            solver: The QP engine (see ``optim.qp.solve_qp``).

        Returns:
            ``d`` with the multipliers of the original rows, or None if the
            least-distance solver failed numerically.

        """
        n = self.n
        big = np.zeros((n + self.slacks, n + self.slacks))
        big[:n, :n] = bmat
        idx = np.arange(n, n + self.slacks)
        weights = np.concatenate([eq_weights, eq_weights, soft_weights])
        big[idx, idx] = SLACK_CURVATURE * weights
        sol = solve_qp(big, np.concatenate([g, weights]), self.a, self.b, self.rows, self.u, solver)
        if sol is None:
            return None
        return QPSolution(d=sol.d[:n], y=sol.y, z=sol.z[:self.m])
