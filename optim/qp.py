"""Dense strictly convex QP by Lawson–Hanson least-distance programming (as in Kraft's SLSQP).

Solves ``min 0.5 d'Bd + g'd  s.t.  A d = b,  G d <= u`` with ``B`` positive definite.
The equalities are eliminated by a QR factorization of ``A'`` (``d = d_p + Z v``); with
the Cholesky factor ``L L' = Z'BZ`` and ``w = L'v + L^{-1} Z'(g + B d_p)`` the problem is
the least-distance program ``min ||w||  s.t.  E w >= f``, whose solution follows from one
non-negative least-squares problem ``min ||[E'; f'] y - e||, y >= 0`` (Lawson & Hanson,
*Solving Least Squares Problems*, ch. 23).  The active-set NNLS returns exact
multipliers ``z >= 0`` with exact complementarity, also when the active rows are
degenerate (more active rows than variables), and reports inconsistent constraints
reliably (zero NNLS residual) — an iterative ALM/interior QP solver gives neither on
the nearly-parallel sampled constraints of trajectory problems.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from ._linalg import least_distance_qp as _compiled_least_distance_qp
from ._linalg import nnls, solve_triangular
from .rows import Rows, violated

FloatArray = NDArray[np.float64]

RANK_TOL = 1e-10
"""Equality Jacobians with ``|R_ii| <= RANK_TOL * max |R_jj|`` count as rank deficient."""
INCONSISTENT_TOL = 1e-10
"""``1 - f'y`` of the NNLS solution below this: the constraints are inconsistent."""
NNLS_ITER_FACTOR = 10
"""NNLS iteration limit, in multiples of the number of constraint rows."""
LSQ_TOL = 1e-14
"""Tolerance of the bounded-variable least squares that replaces a wrong NNLS solution."""
WORKING_ROWS = 2
"""Rows of the first working set, in multiples of the number of variables (see ``solve_qp``)."""
SOLVED, NO_SOLUTION = 0, 1
"""Outcomes of the compiled ``least_distance_qp`` (core/optim/least_distance.hpp); the third, 2, asks for the
reference."""


@dataclass
class QPSolution:
    """Primal-dual solution of one QP.

    Attributes:
        d: Primal solution.
        y: Multipliers of ``A d = b`` (any sign).
        z: Multipliers of ``G d <= u`` (non-negative).

    """

    d: FloatArray
    y: FloatArray
    z: FloatArray


class QPSolver(Protocol):
    """A QP engine: :func:`least_distance_qp` or :class:`optim.proxqp.ProxQP`."""

    def __call__(self, bmat: FloatArray, g: FloatArray, a: FloatArray, b: FloatArray, gmat: FloatArray,
                 u: FloatArray, warm: QPSolution | None = None) -> QPSolution | None:
        """The solution of ``min 0.5 d'Bd + g'd  s.t.  A d = b,  G d <= u``, or None (inconsistent, or failed)."""


def _null_space(a: FloatArray, b: FloatArray, n: int) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray] | None:
    """Particular solution, null-space basis and QR factors of ``A d = b``; None if rank deficient."""
    m = a.shape[0]
    if m == 0:
        return np.zeros(n), np.eye(n), np.zeros((n, 0)), np.zeros((0, 0))
    if m > n:
        return None
    q, r = np.linalg.qr(a.T, mode="complete")
    r = r[:m]
    diag = np.abs(np.diag(r))
    if diag.min() <= RANK_TOL * max(diag.max(), 1.0):
        return None
    q1 = q[:, :m]
    dp = q1 @ _triangular(r, b, lower=False, transpose=True)
    return dp, q[:, m:], q1, r


def _triangular(matrix: NDArray[np.floating], rhs: NDArray[np.floating], lower: bool,
                transpose: bool = False) -> FloatArray:
    """``matrix⁻¹ rhs``, or ``matrix⁻ᵀ rhs`` with ``transpose``, for a triangular ``matrix``; ``rhs`` (k,) or (k, m)."""
    return np.reshape(solve_triangular(matrix, rhs, lower, transpose), rhs.shape)


def _least_distance(e: FloatArray, f: FloatArray) -> tuple[FloatArray, FloatArray] | None:
    """``min ||w||  s.t.  E w >= f`` by NNLS: ``(w, multipliers)``, or None if inconsistent.

    ``f`` is normalized first: the NNLS residual ``1 - f'y = 1 / (1 + ||w||^2)`` would
    otherwise look like an inconsistency for long steps. SciPy's ``nnls`` can stop at a point that is not
    optimal when its passive columns become numerically dependent (condition 1e16; gait 1 at 1.1 m/s from the
    kinematic start, an elastic QP of 100 variables and 983 rows: 549 rows violated by up to 1e4), and so can
    any Lawson–Hanson NNLS (``optim._linalg``, compiled: core/optim/linalg.cpp); its solution is checked against
    the rows and, when wrong, recomputed by the bounded-variable least squares of ``scipy.optimize.lsq_linear``
    (imported there: the only use of SciPy in optim).
    """
    k = e.shape[1]
    size = max(1.0, float(np.max(np.abs(f))))
    f = f / size
    mat = np.vstack([e.T, f[None, :]])
    rhs = np.zeros(k + 1)
    rhs[k] = 1.0
    try:
        y, _ = nnls(mat, rhs, NNLS_ITER_FACTOR * max(mat.shape))
    except RuntimeError:
        y = None
    if y is None or not _solves_least_distance(e, f, y):
        from scipy.optimize import lsq_linear

        y = lsq_linear(mat, rhs, bounds=(0.0, np.inf), method="bvls", tol=LSQ_TOL).x
    denom = 1.0 - float(f @ y)
    if denom <= INCONSISTENT_TOL:
        return None
    return e.T @ y * (size / denom), y * (size / denom)


def _solves_least_distance(e: FloatArray, f: FloatArray, y: FloatArray) -> bool:
    """Whether the NNLS solution ``y`` gives ``w`` with ``E w >= f`` or says inconsistent.

    ``E w >= f`` to ``optim.rows.FEASIBILITY_TOL``.
    """
    denom = 1.0 - float(f @ y)
    if denom <= INCONSISTENT_TOL:
        return True
    return not np.any(violated(-e, -f, e.T @ y / denom))


def solve_qp(bmat: FloatArray, g: FloatArray, a: FloatArray, b: FloatArray, gmat: FloatArray | Rows,
             u: FloatArray, solver: QPSolver | None = None) -> QPSolution | None:
    """Solve the QP by constraint generation; None when it is inconsistent (or ``Z'BZ`` is not positive definite).

    Sampled trajectory constraints give QPs with far more rows than variables (gait 4: 1809 rows, 32
    variables, about 20 active), and the NNLS work grows with the rows. The QP is first solved on a working
    set: the rows violated at ``d = 0`` and the ``WORKING_ROWS * n`` rows nearest to ``d = 0`` (slack over row
    norm); the rows its solution violates join the set until none does. A solution of the relaxed QP that
    satisfies every row solves the whole QP, with zero multipliers on the rows left out; an inconsistent
    working set makes the whole QP inconsistent. On the gait QPs this takes one or two solves of at most
    ~100 rows, ten times faster than the whole.

    Args:
        bmat: Positive definite Hessian ``B``, ``(n, n)``.
        g: Gradient, ``(n,)``.
        a: Equality matrix ``(m_e, n)``.
        b: Equality right-hand side ``(m_e,)``.
        gmat: Inequality matrix ``(m, n)``, or its ``Rows`` (shared by the QPs of one linearization).
        u: Inequality right-hand side ``(m,)``.
        solver: The engine of each working set's QP, warm-started on each enlarged working set from the previous
            solution; the compiled least-distance solver (``compiled_least_distance_qp``) by default.

    Returns:
        The solution, or None.

    """
    rows = gmat if isinstance(gmat, Rows) else Rows(gmat)
    m, width = u.size, WORKING_ROWS * g.size
    solver = solver or compiled_least_distance_qp
    if m <= 2 * width:
        return solver(bmat, g, a, b, rows.matrix, u)
    distance = u / np.maximum(rows.norms, np.finfo(float).tiny)
    working = u <= 0.0
    working[np.argpartition(distance, width)[:width]] = True
    warm = None
    while True:
        chosen = np.flatnonzero(working)
        sol = solver(bmat, g, a, b, rows.matrix[chosen], u[chosen], warm)
        if sol is None:
            return None
        z = np.zeros(m)
        z[chosen] = sol.z
        missed = rows.violated(u, sol.d) & ~working
        if not missed.any():
            return QPSolution(d=sol.d, y=sol.y, z=z)
        working |= missed
        warm = QPSolution(d=sol.d, y=sol.y, z=z[working])


def least_distance_qp(bmat: FloatArray, g: FloatArray, a: FloatArray, b: FloatArray, gmat: FloatArray,
                       u: FloatArray, warm: QPSolution | None = None) -> QPSolution | None:
    """Solve the QP on all its rows; None when they are inconsistent (or ``Z'BZ`` is not positive definite).

    Args:
        bmat: Positive definite Hessian ``B``, ``(n, n)``.
        g: Gradient, ``(n,)``.
        a: Equality matrix ``(m_e, n)``.
        b: Equality right-hand side ``(m_e,)``.
        gmat: Inequality matrix ``(m, n)``.
        u: Inequality right-hand side ``(m,)``.
        warm: Not used: the least-distance solution is direct (the backends share one signature).

    Returns:
        The solution, or None.

    """
    n = g.size
    basis = _null_space(a, b, n)
    if basis is None:
        return None
    dp, zb, q1, r = basis
    gz = gmat @ zb
    slack = u - gmat @ dp
    if zb.shape[1] == 0:
        if np.any(slack < -RANK_TOL * (1.0 + np.abs(u))):
            return None
        z = np.zeros(u.size)
        v = np.zeros(0)
    else:
        try:
            chol = np.linalg.cholesky(zb.T @ bmat @ zb)
        except np.linalg.LinAlgError:
            return None
        q = zb.T @ (g + bmat @ dp)
        lq = _triangular(chol, q, lower=True)
        e = -_triangular(chol, gz.T, lower=True).T
        f = e @ lq - slack
        # Rows constant on the null space (negligible next to the largest row: a row of roundoff is as constant
        # as a zero one, and would get a multiplier of 1e15) are dropped (they must hold at d_p); the others
        # are equilibrated (does not change the feasible set; multipliers rescale back).
        norms = np.linalg.norm(e, axis=1)
        largest = float(np.max(np.linalg.norm(gmat, axis=1), initial=0.0))
        live = np.linalg.norm(gz, axis=1) > RANK_TOL * max(1.0, largest)
        if np.any(slack[~live] < -RANK_TOL * (1.0 + np.abs(u[~live]))):
            return None
        scale = 1.0 / norms[live]
        es, fs = e[live] * scale[:, None], f[live] * scale
        z = np.zeros(u.size)
        w = np.zeros(zb.shape[1])
        if fs.size:
            ldp = _least_distance(es, fs)
            if ldp is None:
                return None
            w, z[live] = ldp[0], ldp[1] * scale
        v = _triangular(chol, w - lq, lower=True, transpose=True)
    d = dp + zb @ v
    if np.any(violated(gmat, u, d)):
        return None
    yeq = np.zeros(a.shape[0])
    if a.shape[0]:
        grad = bmat @ d + g + gmat.T @ z
        yeq = -_triangular(r, q1.T @ grad, lower=False)
    if not (np.all(np.isfinite(d)) and np.all(np.isfinite(z)) and np.all(np.isfinite(yeq))):
        return None
    return QPSolution(d=d, y=yeq, z=z)


def compiled_least_distance_qp(bmat: FloatArray, g: FloatArray, a: FloatArray, b: FloatArray, gmat: FloatArray,
                               u: FloatArray, warm: QPSolution | None = None) -> QPSolution | None:
    """``least_distance_qp`` compiled (core/optim/least_distance.cpp, the same steps in Eigen): the default engine.

    Its arguments and result are ``least_distance_qp``'s (``warm`` unused). Where its NNLS solution does not solve
    the least-distance problem (see ``_least_distance``), the reference solves the QP again, with its bounded least
    squares.
    """
    outcome, d, y, z = _compiled_least_distance_qp(bmat, g, a, b, gmat, u)
    if outcome == SOLVED:
        return QPSolution(d=d, y=y, z=z)
    if outcome == NO_SOLUTION:
        return None
    return least_distance_qp(bmat, g, a, b, gmat, u)
