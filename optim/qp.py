"""Thin wrapper around ``proxsuite.proxqp.dense.QP`` with object re-use and warm starts.

Solves ``min 0.5 d'Hd + g'd  s.t.  A d = b,  C d <= u,  lbox <= d <= ubox``.
The proxsuite object is kept and updated (warm-started from its previous solution)
while the dimensions stay the same.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import proxsuite
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

_SOLVED = proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED
_MAX_ITER = proxsuite.proxqp.QPSolverOutput.PROXQP_MAX_ITER_REACHED
_INFEASIBLE = proxsuite.proxqp.QPSolverOutput.PROXQP_PRIMAL_INFEASIBLE
INFINITY = 1e20
MAX_INNER_ITER = 100
ACCEPTABLE_FACTOR = 1e3
# proxsuite's default 1e-4 reports feasible but degenerate QPs infeasible.
PRIMAL_INFEASIBILITY_EPS = 1e-9


@dataclass
class QPSolution:
    """Primal-dual solution of one QP.

    Attributes:
        d: Primal solution.
        y: Multipliers of ``A d = b``.
        z: Multipliers of ``C d <= u`` (non-negative).
        zbox: Box multipliers (positive at upper, negative at lower bound).
        ok: Whether proxsuite reported the QP solved.
        infeasible: Whether proxsuite reported it primal infeasible.

    """

    d: FloatArray
    y: FloatArray
    z: FloatArray
    zbox: FloatArray
    ok: bool
    infeasible: bool


class DenseQP:
    """Re-usable proxsuite dense QP solver.

    Args:
        eps_abs: Absolute accuracy asked from proxsuite.
        max_iter: Iteration limit of proxsuite.
        mu: Initial proximal penalty ``default_mu_in``/``default_mu_eq`` of proxsuite, or
            None for its default; 1e-4 is much faster on the LP-like elastic QPs.

    """

    def __init__(self, eps_abs: float, max_iter: int, mu: float | None = None):
        self.eps_abs = eps_abs
        self.max_iter = max_iter
        self.mu = mu
        self._qp: proxsuite.proxqp.dense.QP | None = None
        self._dims: tuple[int, int, int] = (-1, -1, -1)
        self._lower = np.zeros(0)

    def _fresh(self, n: int, n_eq: int, n_in: int) -> proxsuite.proxqp.dense.QP:
        qp = proxsuite.proxqp.dense.QP(n, n_eq, n_in, True)
        st = qp.settings
        # Absolute *and* relative accuracy: the scaled SQP data have entries up to
        # ~100, and a purely absolute 1e-10 test is below what proxsuite's ALM reaches
        # on degenerate sampled constraints (it then runs to max_iter at seconds per
        # solve).  The duality-gap test is off for the same reason; complementarity
        # is checked by the SQP's own KKT test.
        st.eps_abs = self.eps_abs
        st.eps_rel = self.eps_abs
        st.eps_primal_inf = PRIMAL_INFEASIBILITY_EPS
        st.eps_dual_inf = PRIMAL_INFEASIBILITY_EPS
        st.max_iter = self.max_iter
        st.max_iter_in = MAX_INNER_ITER
        st.check_duality_gap = False
        if self.mu is not None:
            st.default_mu_in = self.mu
            st.default_mu_eq = self.mu
        st.verbose = False
        self._lower = np.full(n_in, -INFINITY)
        return qp

    def solve(self, h: FloatArray, g: FloatArray, a: FloatArray, b: FloatArray, c: FloatArray,
              u: FloatArray, lbox: FloatArray, ubox: FloatArray) -> QPSolution:
        """Solve the QP; warm-start from the previous solution when dimensions match."""
        dims = (g.size, b.size, u.size)
        a_ = a if b.size else None
        b_ = b if b.size else None
        c_ = c if u.size else None
        u_ = u if u.size else None
        if self._qp is None or dims != self._dims:
            self._qp = self._fresh(*dims)
            self._dims = dims
            l_ = self._lower if u.size else None
            self._qp.init(h, g, a_, b_, c_, l_, u_, lbox, ubox)
        else:
            self._qp.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
            l_ = self._lower if u.size else None
            self._qp.update(h, g, a_, b_, c_, l_, u_, lbox, ubox)
        self._qp.solve()
        r = self._qp.results
        status = r.info.status
        acceptable = self.eps_abs * ACCEPTABLE_FACTOR
        ok = (status == _SOLVED or (status == _MAX_ITER and r.info.pri_res <= acceptable
                                    and r.info.dua_res <= acceptable)) and np.all(np.isfinite(r.x))
        n_in = u.size
        return QPSolution(d=np.array(r.x), y=np.array(r.y), z=np.maximum(np.array(r.z[:n_in]), 0.0),
                          zbox=np.array(r.z[n_in:]), ok=bool(ok), infeasible=status == _INFEASIBLE)

    def forget(self) -> None:
        """Drop the stored proxsuite object (next solve starts cold)."""
        self._qp = None
        self._dims = (-1, -1, -1)
