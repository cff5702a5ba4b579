"""The :class:`Problem` definition: objective, constraints, derivatives, bounds."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]
ScalarFunction = Callable[[FloatArray], float]
VectorFunction = Callable[[FloatArray], ArrayLike]
MatrixFunction = Callable[[FloatArray], ArrayLike]


@dataclass(frozen=True)
class Problem:
    """A smooth nonlinear program.

    minimize ``objective(x)`` subject to ``eq(x) == 0``, ``ineq(x) <= 0`` and
    ``lb <= x <= ub``.  Any derivative left as ``None`` is approximated by finite
    differences (see the ``finite_difference`` option of :func:`optim.solve`).

    Attributes:
        objective: ``f(x) -> float``.
        gradient: ``g(x) -> (n,)`` or ``None``.
        eq: ``c(x) -> (m_eq,)`` or ``None`` for no equality constraints.
        eq_jacobian: ``(m_eq, n)`` dense Jacobian of ``eq`` or ``None``.
        ineq: ``h(x) -> (m_in,)`` or ``None``; feasible where ``h(x) <= 0``.
        ineq_jacobian: ``(m_in, n)`` dense Jacobian of ``ineq`` or ``None``.
        lb: Lower bounds, shape ``(n,)`` (``-inf`` for none) or ``None``.
        ub: Upper bounds, shape ``(n,)`` (``+inf`` for none) or ``None``.
        hessian: ``H(x) -> (n, n)``, a symmetric positive semidefinite approximation of the objective's
            Hessian (the Gauss–Newton matrix ``2 J'J`` of a least-squares objective ``|r(x)|²``), or ``None``.
            The SQP's matrix is then ``H(x)`` plus a symmetric rank-one estimate of the rest of the
            Lagrangian's curvature (a structured quasi-Newton method, :class:`~optim.structured.StructuredSR1`).

    """

    objective: ScalarFunction
    gradient: VectorFunction | None = None
    eq: VectorFunction | None = None
    eq_jacobian: VectorFunction | None = None
    ineq: VectorFunction | None = None
    ineq_jacobian: VectorFunction | None = None
    lb: ArrayLike | None = None
    ub: ArrayLike | None = None
    hessian: MatrixFunction | None = None
