"""KKT error (scaled), least-squares multiplier estimate and constraint violation (unscaled)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ._linalg import nnls

FloatArray = NDArray[np.float64]

MULTIPLIER_NORMALIZATION = 100.0
ACTIVE_TOL = 1e-3
"""Near-active tolerance of :func:`least_squares_multipliers` (scaled units, see there)."""
EQ_RANK_TOL = 1e-10
"""Singular values of the equality Jacobian below this (relative) are treated as zero."""
NNLS_ITER_FACTOR = 10
"""NNLS iteration limit, in multiples of the larger matrix dimension."""


def max_violation(c: FloatArray, h: FloatArray, x: FloatArray, lb: FloatArray, ub: FloatArray) -> float:
    """Largest violation of ``c == 0``, ``h <= 0`` and ``lb <= x <= ub`` (own units)."""
    v = max(float(np.max(np.abs(c), initial=0.0)), float(np.max(h, initial=0.0)))
    return max(v, float(np.max(lb - x, initial=0.0)), float(np.max(x - ub, initial=0.0)))


def kkt_error(g: FloatArray, je: FloatArray, ji: FloatArray, h: FloatArray, x: FloatArray,
              lb: FloatArray, ub: FloatArray, y: FloatArray, z: FloatArray, zbox: FloatArray, *,
              ji_magnitude: FloatArray | None = None) -> float:
    """Scaled KKT error: max of stationarity and complementarity.

    Stationarity is ``||g + je'y + ji'z + zbox||_inf`` and complementarity
    ``max(z_i |h_i|, |zbox_i| * distance to its bound)``, both divided by
    ``s_d = max(1, min(mean(|multipliers|), T, ||g||_inf) / 100)``, so that large
    multipliers do not make the test unreachable.  IPOPT uses the mean alone; the largest
    term ``T = ||(|je|'|y| + |ji|'|z| + |zbox|)||_inf`` of the stationarity sum bounds it
    so that a huge multiplier of a row with a vanishing gradient (degenerate active sets:
    such multipliers cost nothing in the sum) cannot loosen the test; and the gradient's
    own size bounds it so that huge multipliers of nearly dependent rows, which cancel one
    another in the sum, cannot either (at a KKT point the multipliers' sum balances ``g``;
    a least-squares estimate on a degenerate active set reached 1e15 and had scaled a
    residual of 38, with ``||g|| = 180``, to 4e-10 at a point that was no optimum).  All
    inputs are in scaled units.

    Args:
        g: Scaled objective gradient.
        je: Scaled equality Jacobian.
        ji: Scaled inequality Jacobian.
        h: Scaled inequality values.
        x: Point.
        lb: Lower bounds.
        ub: Upper bounds.
        y: Equality multipliers.
        z: Inequality multipliers (non-negative).
        zbox: Bound multipliers (zero where the bound is infinite).
        ji_magnitude: ``|ji|``, when the caller has it (else computed here).

    Returns:
        The KKT error.

    """
    r = g + je.T @ y + ji.T @ z + zbox
    count = y.size + z.size + zbox.size
    mean = (np.abs(y).sum() + z.sum() + np.abs(zbox).sum()) / count
    magnitude = np.abs(ji) if ji_magnitude is None else ji_magnitude
    terms = float(np.max(np.abs(je).T @ np.abs(y) + magnitude.T @ np.abs(z) + np.abs(zbox), initial=0.0))
    sd = max(1.0, min(mean, terms, float(np.max(np.abs(g), initial=0.0))) / MULTIPLIER_NORMALIZATION)
    comp = float(np.max(z * np.abs(h), initial=0.0))
    dist = np.where(zbox > 0, ub - x, x - lb)
    active = zbox != 0
    if active.any():
        comp = max(comp, float(np.max(np.abs(zbox[active]) * dist[active])))
    return max(float(np.max(np.abs(r), initial=0.0)), comp) / sd


def least_squares_multipliers(g: FloatArray, je: FloatArray, ji: FloatArray, h: FloatArray, x: FloatArray,
                              lb: FloatArray, ub: FloatArray, *, ji_magnitude: FloatArray | None = None,
                              ) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Least-squares multiplier estimate at ``x``: the best KKT certificate over a near-active set.

    The QP multipliers certify stationarity only as well as the QP step is small, and on
    degenerate active sets (more near-active rows than variables, nearly dependent or
    vanishing-gradient rows) they are neither unique nor small.  This estimate instead
    solves, at the point itself,

        min  ||P (g + J_A' lam)||^2 + sum_i (lam_i h_i)^2 + sum_j (lam_j dist_j)^2,   lam >= 0,

    with one NNLS.  ``A`` holds the near-active inequalities and bounds; ``P`` is
    the orthogonal projector onto the null space of ``je`` (it eliminates the free
    equality multipliers, recovered afterwards as ``mu = -(je')^+ (g + J_A' lam)``); the
    second and third sums weigh complementarity against stationarity, so a row of ``A``
    that is not quite active only gets a multiplier when that pays off in both parts of
    :func:`kkt_error`.  Near-active means, in scaled units, ``h_i >= -ACTIVE_TOL *
    max(1, ||grad h_i||_inf)`` (the row's value, or its linearized distance to the
    boundary times the gradient, within ``ACTIVE_TOL``), and for a bound a distance
    ``<= ACTIVE_TOL * max(1, |bound|)``.  Any multipliers with ``lam >= 0`` give a valid
    KKT error, so the result may be combined with the QP's by taking the smaller error.

    Args:
        g: Scaled objective gradient.
        je: Scaled equality Jacobian.
        ji: Scaled inequality Jacobian.
        h: Scaled inequality values.
        x: Point.
        lb: Lower bounds.
        ub: Upper bounds.
        ji_magnitude: ``|ji|``, when the caller has it (else computed here).

    Returns:
        ``(y, z, zbox)`` in the layout of :func:`kkt_error`.

    """
    n = g.size
    magnitude = np.abs(ji) if ji_magnitude is None else ji_magnitude
    rows = np.flatnonzero(h >= -ACTIVE_TOL * np.maximum(1.0, np.max(magnitude, axis=1, initial=0.0)))
    dist_up = ub - x
    dist_lo = x - lb
    up = np.flatnonzero(np.isfinite(ub) & (dist_up <= ACTIVE_TOL * np.maximum(1.0, np.abs(ub))))
    lo = np.flatnonzero(np.isfinite(lb) & (dist_lo <= ACTIVE_TOL * np.maximum(1.0, np.abs(lb))))
    eye = np.eye(n)
    cols = np.vstack([ji[rows], eye[up], -eye[lo]]).T
    gaps = np.abs(np.concatenate([h[rows], dist_up[up], dist_lo[lo]]))
    if je.shape[0]:
        basis, sv, _ = np.linalg.svd(je.T, full_matrices=False)
        basis = basis[:, sv > EQ_RANK_TOL * max(float(sv.max(initial=0.0)), 1.0)]
        proj = eye - basis @ basis.T
    else:
        proj = eye
    lam = np.zeros(cols.shape[1])
    if lam.size:
        mat = np.vstack([proj @ cols, np.diag(gaps)])
        rhs = np.concatenate([-(proj @ g), np.zeros(lam.size)])
        try:
            lam, _ = nnls(mat, rhs, NNLS_ITER_FACTOR * max(mat.shape))
        except RuntimeError:
            lam = np.zeros(cols.shape[1])
    y = np.asarray(np.linalg.lstsq(je.T, -(g + cols @ lam), rcond=None)[0], dtype=float)
    z = np.zeros(h.size)
    z[rows] = lam[:rows.size]
    zbox = np.zeros(n)
    zbox[up] = lam[rows.size:rows.size + up.size]
    zbox[lo] = -lam[rows.size + up.size:]
    return y, z, zbox
