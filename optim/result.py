"""Result and per-iteration record returned by :func:`optim.solve`."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

STATUSES = ("optimal", "infeasible", "iteration_limit", "failed")


@dataclass(frozen=True)
class Multipliers:
    """Lagrange multipliers in the problem's own (unscaled) units.

    They satisfy, at a KKT point,
    ``grad f + eq_jacobian.T @ eq + ineq_jacobian.T @ ineq + bounds = 0``.

    Attributes:
        eq: Multipliers of ``eq(x) == 0``, shape ``(m_eq,)``, any sign.
        ineq: Multipliers of ``ineq(x) <= 0``, shape ``(m_in,)``, non-negative.
        bounds: Bound multipliers, shape ``(n,)``: positive where the upper bound is
            active, negative where the lower bound is active, zero otherwise.

    """

    eq: FloatArray
    ineq: FloatArray
    bounds: FloatArray


@dataclass(frozen=True)
class IterationRecord:
    """State of one SQP iteration, passed to the callback and stored in the history.

    Attributes:
        iteration: Iteration number, 0 for the starting point.
        x: Current iterate (a copy).
        fun: Objective value at ``x``.
        max_violation: Largest constraint/bound violation at ``x`` (unscaled units).
        kkt_error: Scaled KKT error (stationarity and complementarity) at ``x``.
        step_norm: Infinity norm of the accepted step taken from ``x`` (0 if none yet).
        step_size: Line-search step length of that step.
        penalty: Penalty parameter of the l1 merit function.
        elastic: Whether the QP of this iteration was solved in elastic mode.
        second_order_correction: Whether that step used a second-order correction.
        nfev: Objective evaluations so far.

    """

    iteration: int
    x: FloatArray
    fun: float
    max_violation: float
    kkt_error: float
    step_norm: float
    step_size: float
    penalty: float
    elastic: bool
    second_order_correction: bool
    nfev: int


@dataclass(frozen=True)
class Result:
    """Outcome of :func:`optim.solve`.

    Attributes:
        x: Final point. For ``status == "infeasible"`` it is the point with the
            smallest constraint violation found.
        fun: Objective value at ``x``.
        success: ``status == "optimal"``.
        status: One of ``"optimal"``, ``"infeasible"``, ``"iteration_limit"``,
            ``"failed"``.
        message: Human-readable explanation of the status.
        nit: Number of SQP iterations (accepted steps).
        nfev: Number of objective evaluations (finite differences included).
        max_violation: Largest violation of equalities, inequalities and bounds at
            ``x``, in the constraints' own units.
        kkt_error: Scaled KKT error at ``x`` (see :func:`optim.solve`).
        multipliers: Lagrange multipliers at ``x`` (unscaled).
        time_s: Wall-clock time of the solve in seconds.
        qp_time_s: Wall-clock time spent in the QP engine (``qp_solver``), in seconds.
        history: One :class:`IterationRecord` per iteration.

    """

    x: FloatArray
    fun: float
    success: bool
    status: str
    message: str
    nit: int
    nfev: int
    max_violation: float
    kkt_error: float
    multipliers: Multipliers
    time_s: float
    qp_time_s: float = 0.0
    history: list[IterationRecord] = field(default_factory=list)
