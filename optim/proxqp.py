"""Dense convex QP by proxsuite's ProxQP (primal-dual proximal augmented Lagrangian), the alternative backend.

Solves ``min 0.5 d'Bd + g'd  s.t.  A d = b,  G d <= u`` as ``optim.qp`` does, for ``solve(...,
qp_solver="proxsuite")``. ProxQP is iterative: its solutions satisfy the rows to ``EPS_ABS`` (not exactly, as
the least-distance solver does), its multipliers are accurate to the same order, and infeasibility is a
certificate found to ``EPS_PRIMAL_INF``. proxsuite's default ``eps_primal_inf = 1e-4`` reports feasible QPs
infeasible on warm re-solves; ``1e-9`` does not (DESIGN.md).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from proxsuite import proxqp

from optim.qp import QPSolution

FloatArray = NDArray[np.float64]

EPS_ABS = 1e-12
"""Absolute primal and dual residual at which ProxQP stops."""
EPS_PRIMAL_INF = 1e-9
"""ProxQP's primal infeasibility threshold."""
MAX_ITER = 1000
"""ProxQP iteration limit; a QP not solved within it counts as failed (None)."""
UNBOUNDED = 1e20
"""Lower bound given to ProxQP for the one-sided rows ``G d <= u``."""


def solve_proxqp(bmat: FloatArray, g: FloatArray, a: FloatArray, b: FloatArray, gmat: FloatArray, u: FloatArray,
                 warm: QPSolution | None = None) -> QPSolution | None:
    """Solve the QP with ProxQP, warm-started from ``warm`` when given; None unless ProxQP reports it solved.

    Args:
        bmat: Positive definite Hessian ``B``, ``(n, n)``.
        g: Gradient, ``(n,)``.
        a: Equality matrix ``(m_e, n)``.
        b: Equality right-hand side ``(m_e,)``.
        gmat: Inequality matrix ``(m, n)``.
        u: Inequality right-hand side ``(m,)``.
        warm: A primal-dual guess of the same dimensions.

    Returns:
        The solution (multipliers with the sign conventions of ``optim.qp``), or None.

    """
    n, m_eq, m_in = g.size, b.size, u.size
    qp = proxqp.dense.QP(n, m_eq, m_in)
    qp.settings.eps_abs = EPS_ABS
    qp.settings.eps_rel = 0.0
    qp.settings.eps_primal_inf = EPS_PRIMAL_INF
    qp.settings.max_iter = MAX_ITER
    qp.settings.initial_guess = (proxqp.InitialGuess.WARM_START if warm is not None
                                 else proxqp.InitialGuess.EQUALITY_CONSTRAINED_INITIAL_GUESS)
    qp.init(bmat, g, a if m_eq else None, b if m_eq else None, gmat if m_in else None,
            np.full(m_in, -UNBOUNDED) if m_in else None, u if m_in else None)
    if warm is not None:
        qp.solve(warm.d, warm.y, warm.z)
    else:
        qp.solve()
    if qp.results.info.status != proxqp.PROXQP_SOLVED:
        return None
    d = np.array(qp.results.x)
    y = np.array(qp.results.y) if m_eq else np.zeros(0)
    z = np.maximum(np.array(qp.results.z), 0.0) if m_in else np.zeros(0)
    if not (np.all(np.isfinite(d)) and np.all(np.isfinite(y)) and np.all(np.isfinite(z))):
        return None
    return QPSolution(d=d, y=y, z=z)
