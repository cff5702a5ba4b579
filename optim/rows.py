"""The inequality rows ``G d <= u`` of a QP, with what every QP on the same rows reuses.

One SQP iteration solves several QPs on the same rows: the step, its second-order corrections, the elastic QPs
of the steering loop and the feasibility QPs (only ``u`` and the objective differ). On the gait problems ``G`` is
some 2000 × 40; its magnitude ``|G|`` (the rounding bound of ``violated``) and its row norms (the working-set
screening of ``optim.qp.solve_qp``) are computed once per ``Rows``, on first use, not once per QP.
"""

from __future__ import annotations

from functools import cached_property

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

FEASIBILITY_TOL = 1e-8
"""Violation of a row of ``G d <= u``, relative to ``1 + |u_i| + |G_i| |d|``, above which a
computed solution counts as infeasible."""


class Rows:
    """A matrix of inequality rows ``G`` (m, n), read-only, with ``|G|`` and its row norms computed once.

    Args:
        matrix: ``G``; not copied, and not to be changed while this object is in use.

    """

    def __init__(self, matrix: FloatArray):
        self.matrix = matrix

    @property
    def count(self) -> int:
        """The number of rows ``m``."""
        return int(self.matrix.shape[0])

    @cached_property
    def magnitude(self) -> FloatArray:
        """``|G|``, elementwise."""
        return np.abs(self.matrix)

    @cached_property
    def norms(self) -> FloatArray:
        """The Euclidean norm of each row, ``(m,)``."""
        return np.linalg.norm(self.matrix, axis=1)

    def violated(self, u: FloatArray, d: FloatArray) -> NDArray[np.bool_]:
        """Rows of ``G d <= u`` violated by more than ``FEASIBILITY_TOL`` relative to the size of their terms.

        Roundoff in ``G d`` grows with ``|G| |d|``; a (nearly) inconsistent system can pass the NNLS residual
        test with a "solution" that violates the constraints, which this test catches.
        """
        return self.matrix @ d - u > FEASIBILITY_TOL * (1.0 + np.abs(u) + self.magnitude @ np.abs(d))


def violated(gmat: FloatArray, u: FloatArray, d: FloatArray) -> NDArray[np.bool_]:
    """``Rows(gmat).violated(u, d)``: the rows of ``gmat d <= u`` that ``d`` violates (beyond rounding)."""
    return Rows(gmat).violated(u, d)
