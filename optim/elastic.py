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
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .qp import QPSolution, QPSolver, solve_qp

FloatArray = NDArray[np.float64]

SLACK_CURVATURE = 1e-2


def solve_elastic(bmat: FloatArray, g: FloatArray, je: FloatArray, c: FloatArray, gmat: FloatArray,
                  u: FloatArray, soft: NDArray[np.intp], eq_weights: FloatArray,
                  soft_weights: FloatArray, solver: QPSolver | None = None) -> QPSolution | None:
    """Solve the elastic QP.

    Args:
        bmat: Positive definite Hessian, ``(n, n)``.
        g: Gradient.
        je: Equality Jacobian; the linearized equalities are ``c + je d = 0``.
        c: Equality values.
        gmat: Inequality rows ``gmat d <= u`` (linearized inequalities, then bound rows).
        u: Their right-hand sides.
        soft: Indices of the rows of ``gmat`` that get a slack (those violated at ``d = 0``).
        eq_weights: Weights of the slacks ``p`` and ``q`` of each equality.
        soft_weights: Weights of the slacks of the rows ``soft``.
        solver: The QP engine (see ``optim.qp.solve_qp``).

    Returns:
        ``d`` with the multipliers of the original rows, or None if the
        least-distance solver failed numerically.

    """
    n, m_eq, m = g.size, c.size, u.size
    ns = 2 * m_eq + soft.size
    big = np.zeros((n + ns, n + ns))
    big[:n, :n] = bmat
    idx = np.arange(n, n + ns)
    weights = np.concatenate([eq_weights, eq_weights, soft_weights])
    big[idx, idx] = SLACK_CURVATURE * weights
    grad = np.concatenate([g, weights])
    a = np.hstack([je, -np.eye(m_eq), np.eye(m_eq), np.zeros((m_eq, soft.size))])
    rows = np.zeros((m + ns, n + ns))
    rows[:m, :n] = gmat
    rows[soft, n + 2 * m_eq + np.arange(soft.size)] = -1.0
    rows[m:, n:] = -np.eye(ns)
    sol = solve_qp(big, grad, a, -c, rows, np.concatenate([u, np.zeros(ns)]), solver)
    if sol is None:
        return None
    return QPSolution(d=sol.d[:n], y=sol.y, z=sol.z[:m])
