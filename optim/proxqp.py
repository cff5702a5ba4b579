"""Dense convex QP by proxsuite's ProxQP (primal-dual proximal augmented Lagrangian), the alternative engine.

Solves ``min 0.5 d'Bd + g'd  s.t.  A d = b,  G d <= u`` as :func:`optim.qp.least_distance_qp` does, for
``solve(..., qp_solver="proxsuite")``, in four steps:

1. Rows with a vanishing gradient (``|G_i|`` at roundoff) are taken out: they must hold at ``d = 0`` (within
   ``optim.qp.RANK_TOL``), else the QP is inconsistent. ProxQP cannot have them: its Ruiz equilibration of a
   zero row ``0 d <= 0`` makes the duals diverge (1e33 after 4 iterations) and ends in a false primal
   infeasibility certificate (gait 3 of table3 at 0.7 m/s: its first QP; gait 4 at 1.2 m/s: every QP).
2. Rows with a single nonzero ``c d_j <= u_i`` become box constraints on ``d_j`` (the SQP's bounds, the
   elastic slacks' ``s >= 0``): ProxQP's box constraints, not rows.
3. ProxQP solves the rest to ``eps_abs`` (from the SQP's tolerances), cold, or warm-started from a primal
   guess and the equality multipliers, not the inequality ones: with box constraints proxsuite 0.8.0 takes
   a warm-start ``z`` without its box part, and a solve so started (gait 1 of table3, its second working
   set) ran for minutes instead of a millisecond.
4. The solution is polished on its active set (one equality-constrained solve, the rows whose multiplier
   exceeds ``ACTIVE_MULTIPLIER`` held as equalities): when that point satisfies every row and its
   multipliers are non-negative, it is the exact solution (as the least-distance solver's) and replaces
   ProxQP's iterate; otherwise ProxQP's iterate is kept (it satisfies the rows to ``eps_abs``).

The polish also makes the solve reproducible. proxsuite's vectorized builds (AVX2, AVX512, the ones it loads
on x86) give results that depend on the addresses of its work arrays: the same QP solved twice in one
process, with other allocations in between, differs by 1e-13 to 1e-11 (12 of 12 gait QPs; 0 of 12 with
its plain build, which the package does not let one choose), and the SQP amplified that into different
paths (gait 3 of table3: 107, 39 and 42 iterations in three runs). The polished point is computed by NumPy
from the active set alone, which that noise does not change: the six headline gaits then take the same path
in every run. A QP whose polish fails still carries the noise.

A QP ProxQP does not solve within its budget (``MAX_ITER`` outer iterations of at most ``MAX_INNER_ITER`` inner
ones) is solved by the least-distance engine instead: it is not inconsistent (only a primal infeasibility
certificate says that), and ProxQP's time on it is unbounded in practice. Its inner iterations had been bounded
only by proxsuite's 1500 per outer one: on gait 4 of table3 at 1.2 m/s one elastic feasibility QP (107
variables, 250 rows) took 136535 inner iterations in 131 outer ones, 80 to 110 s, where the QPs it solves take
at most 9 inner iterations per outer one; the vectorized builds' noise decides which QPs of a solve turn hard,
so the same call took 9.6, 27 and 72 s in three runs, and in one process the flat-foot start alone 173 s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from proxsuite import proxqp

from .qp import RANK_TOL, QPSolution, compiled_least_distance_qp
from .rows import FEASIBILITY_TOL, violated

FloatArray = NDArray[np.float64]

MAX_ITER = 300
"""ProxQP's outer iteration limit; a QP not solved within it counts as failed (None). On gait 6 of table3 at
1.2 m/s the 75 QPs ProxQP solved took at most 156 outer iterations; one it did not took all of 1000 (48 s)."""
MAX_INNER_ITER = 20
"""ProxQP's inner (semi-smooth Newton) iterations per outer one (proxsuite's default: 1500). The gait QPs ProxQP
solves take at most 9 (the six headline gaits from their kinematic start); see the module for one it does not."""
UNBOUNDED = 1e20
"""Bound given to ProxQP for the sides of rows and variables that have none (proxsuite's infinity)."""
ACTIVE_MULTIPLIER = 100.0
"""Rows whose ProxQP multiplier exceeds this times ``eps_abs`` times ``max(1, max z)`` form the active set
that is polished. With ``z > 0`` instead, the polish failed on 9 QPs out of 10 of the gait problems (ProxQP
leaves multipliers of 1e-77 on inactive rows); with this, on about 1 in 100."""


class _Failed:
    """ProxQP did not solve a QP (its budget ran out, or it reported another failure)."""


FAILED = _Failed()


@dataclass(frozen=True)
class ProxQP:
    """ProxQP with the accuracy the SQP needs; a :data:`optim.qp.QPSolver`.

    Attributes:
        eps_abs: Absolute primal and dual residual at which ProxQP stops (``eps_rel`` is 0).
        eps_infeasible: ProxQP's primal and dual infeasibility thresholds. proxsuite's default
            ``eps_primal_inf = 1e-4`` reports feasible QPs infeasible on warm re-solves; 1e-9 does not
            (DESIGN.md).

    """

    eps_abs: float
    eps_infeasible: float

    def __call__(self, bmat: FloatArray, g: FloatArray, a: FloatArray, b: FloatArray, gmat: FloatArray,
                 u: FloatArray, warm: QPSolution | None = None) -> QPSolution | None:
        """Solve the QP; None when it is inconsistent; the least-distance engine's solution where ProxQP fails.

        Args:
            bmat: Positive definite Hessian ``B``, ``(n, n)``.
            g: Gradient, ``(n,)``.
            a: Equality matrix ``(m_e, n)``.
            b: Equality right-hand side ``(m_e,)``.
            gmat: Inequality matrix ``(m, n)``.
            u: Inequality right-hand side ``(m,)``.
            warm: A primal guess and equality multipliers (its ``z`` is not used, see the module).

        Returns:
            The solution (multipliers with the sign conventions of ``optim.qp``), or None.

        """
        n, m = g.size, u.size
        norms = np.max(np.abs(gmat), axis=1, initial=0.0)
        constant = norms <= RANK_TOL * max(1.0, float(np.max(norms, initial=0.0)))
        if np.any(u[constant] < -RANK_TOL * (1.0 + np.abs(u[constant]))):
            return None
        single = ~constant & (np.count_nonzero(gmat, axis=1) == 1)
        rows = np.flatnonzero(~constant & ~single)
        box = _Boxes(gmat, u, np.flatnonzero(single), n)
        solved = self._proxqp(bmat, g, a, b, gmat[rows], u[rows], box, warm)
        if solved is None:
            return None
        if isinstance(solved, _Failed):
            return compiled_least_distance_qp(bmat, g, a, b, gmat, u)
        d, y, z_rows, z_box = solved
        z = np.zeros(m)
        z[rows] = np.maximum(z_rows, 0.0)
        z[box.rows] = box.row_multipliers(z_box)
        active = np.flatnonzero(z > ACTIVE_MULTIPLIER * self.eps_abs * max(1.0, float(np.max(z, initial=0.0))))
        return _polished(bmat, g, a, b, gmat, u, active, QPSolution(d=d, y=y, z=z))

    def _proxqp(self, bmat: FloatArray, g: FloatArray, a: FloatArray, b: FloatArray, gmat: FloatArray,
                u: FloatArray, box: _Boxes, warm: QPSolution | None
                ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray] | _Failed | None:
        """ProxQP's ``(d, y, z of the rows, z of the boxes)``, or None, or ``FAILED``.

        None on a primal infeasibility certificate, ``FAILED`` unless ProxQP reports the QP solved (with finite
        values).
        """
        n, m_eq, m_in = g.size, b.size, u.size
        qp = proxqp.dense.QP(n, m_eq, m_in, box.any)
        settings = qp.settings
        settings.eps_abs = self.eps_abs
        settings.eps_rel = 0.0
        settings.eps_primal_inf = self.eps_infeasible
        settings.eps_dual_inf = self.eps_infeasible
        settings.max_iter = MAX_ITER
        settings.max_iter_in = MAX_INNER_ITER
        settings.initial_guess = (proxqp.InitialGuess.WARM_START if warm is not None
                                  else proxqp.InitialGuess.EQUALITY_CONSTRAINED_INITIAL_GUESS)
        rows = (gmat, np.full(m_in, -UNBOUNDED), u) if m_in else (None, None, None)
        if box.any:
            qp.init(bmat, g, a if m_eq else None, b if m_eq else None, *rows, box.lower, box.upper)
        else:
            qp.init(bmat, g, a if m_eq else None, b if m_eq else None, *rows)
        if warm is not None:
            qp.solve(warm.d, warm.y if m_eq else None, None)
        else:
            qp.solve()
        if qp.results.info.status == proxqp.PROXQP_PRIMAL_INFEASIBLE:
            return None
        if qp.results.info.status != proxqp.PROXQP_SOLVED:
            return FAILED
        d = np.array(qp.results.x)
        y = np.array(qp.results.y) if m_eq else np.zeros(0)
        z = np.array(qp.results.z) if m_in or box.any else np.zeros(0)
        if not (np.all(np.isfinite(d)) and np.all(np.isfinite(y)) and np.all(np.isfinite(z))):
            return FAILED
        return d, y, z[:m_in], z[m_in:] if box.any else np.zeros(n)


class _Boxes:
    """The single-nonzero rows ``c d_j <= u_i`` of ``G d <= u`` as bounds ``lower <= d <= upper``.

    Args:
        gmat: Inequality matrix.
        u: Its right-hand side.
        rows: The rows with one nonzero.
        n: Number of variables.

    """

    def __init__(self, gmat: FloatArray, u: FloatArray, rows: NDArray[np.intp], n: int):
        self.rows = rows
        self.any = rows.size > 0
        self.column = np.argmax(gmat[rows] != 0.0, axis=1)
        self.coefficient = gmat[rows, self.column]
        self.bound = u[rows] / self.coefficient
        self.bounds_above = self.coefficient > 0.0
        """Whether each row bounds its variable from above (``c > 0``) or from below."""
        above = self.bounds_above
        self.upper = np.full(n, UNBOUNDED)
        self.lower = np.full(n, -UNBOUNDED)
        np.minimum.at(self.upper, self.column[above], self.bound[above])
        np.maximum.at(self.lower, self.column[~above], self.bound[~above])

    def row_multipliers(self, z_box: FloatArray) -> FloatArray:
        """Multipliers of the rows from ProxQP's box multipliers ``z_box`` (positive on an active upper bound).

        A bound's multiplier goes to the first row that sets it (``z_i c_i = z_box_j``); other rows get 0.
        """
        column, above = self.column, self.bounds_above
        value = np.where(above, z_box[column], -z_box[column])
        limit = np.where(above, self.upper[column], self.lower[column])
        setting = np.flatnonzero((value > 0.0) & (self.bound == limit))
        _, first = np.unique(2 * column[setting] + above[setting], return_index=True)
        chosen = setting[first]
        z = np.zeros(self.rows.size)
        z[chosen] = z_box[column[chosen]] / self.coefficient[chosen]
        return z


def _polished(bmat: FloatArray, g: FloatArray, a: FloatArray, b: FloatArray, gmat: FloatArray, u: FloatArray,
              active: NDArray[np.intp], sol: QPSolution) -> QPSolution:
    """``sol`` polished on the rows ``active`` (held as equalities), when that gives a solution.

    The equality-constrained QP's KKT system is solved by least squares (a degenerate active set, more
    rows than variables, has a singular one); its point replaces ``sol`` when it violates no row (to
    ``optim.rows.FEASIBILITY_TOL``), solves that system to the same tolerance and has non-negative
    multipliers: then it satisfies the KKT conditions of the whole QP exactly, with exact complementarity.
    """
    n, m_eq = g.size, b.size
    rows = np.vstack([a, gmat[active]])
    size = n + rows.shape[0]
    kkt = np.zeros((size, size))
    kkt[:n, :n] = bmat
    kkt[:n, n:] = rows.T
    kkt[n:, :n] = rows
    rhs = np.concatenate([-g, b, u[active]])
    solution = np.linalg.lstsq(kkt, rhs, rcond=None)[0]
    d, y, z_active = solution[:n], solution[n:n + m_eq], solution[n + m_eq:]
    residual = float(np.max(np.abs(kkt @ solution - rhs), initial=0.0))
    if (not residual <= FEASIBILITY_TOL * (1.0 + float(np.max(np.abs(rhs), initial=0.0)))
            or np.any(z_active < 0.0) or np.any(violated(gmat, u, d))):
        return sol
    z = np.zeros(u.size)
    z[active] = z_active
    return QPSolution(d=d, y=y, z=z)
