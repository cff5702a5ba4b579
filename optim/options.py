"""Options of :func:`optim.solve` with their defaults and validation."""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

from numpy.typing import ArrayLike

from .errors import OptionError

QP_SOLVERS = ("nnls", "proxsuite")


@dataclass(frozen=True)
class Options:
    """Solver options; see :func:`optim.solve` for the meaning of each field."""

    tol: float = 1e-8
    max_iter: int = 500
    feasibility_tol: float = 1e-8
    infeasibility_tol: float = 1e-9
    verbose: bool = False
    scaling: bool = True
    scaling_max_gradient: float = 100.0
    objective_scale: float | None = None
    eq_scale: ArrayLike | None = None
    ineq_scale: ArrayLike | None = None
    finite_difference: str = "forward"
    fd_step: float | None = None
    second_order_correction: bool = True
    max_backtracks: int = 30
    armijo: float = 1e-4
    elastic_weight: float = 100.0
    max_penalty: float = 1e12
    hessian_scaling: bool = True
    qp_solver: str = "nnls"

    @classmethod
    def build(cls, tol: float, max_iter: int, extra: dict[str, Any]) -> Options:
        """Create validated options from ``solve``'s arguments.

        Raises:
            OptionError: Unknown option name or invalid value.

        """
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(extra) - known)
        if unknown:
            raise OptionError(f"unknown option(s) {unknown}; known options are {sorted(known - {'tol', 'max_iter'})}.")
        opts = cls(tol=tol, max_iter=max_iter, **extra)
        opts._validate()
        return opts

    def _validate(self) -> None:
        positive = ("tol", "feasibility_tol", "infeasibility_tol", "scaling_max_gradient",
                    "elastic_weight", "max_penalty")
        for name in positive:
            value = getattr(self, name)
            if not value > 0:
                raise OptionError(f"{name} must be > 0; got {value!r}.")
        if int(self.max_iter) != self.max_iter or self.max_iter < 0:
            raise OptionError(f"max_iter must be a non-negative integer; got {self.max_iter!r}.")
        if self.finite_difference not in ("forward", "central"):
            raise OptionError(f"finite_difference must be 'forward' or 'central'; got {self.finite_difference!r}.")
        if self.fd_step is not None and not self.fd_step > 0:
            raise OptionError(f"fd_step must be > 0 or None; got {self.fd_step!r}.")
        if self.qp_solver not in QP_SOLVERS:
            raise OptionError(f"qp_solver must be one of {QP_SOLVERS}; got {self.qp_solver!r}.")
        if self.max_backtracks < 1 or not 0 < self.armijo < 0.5:
            raise OptionError("max_backtracks must be >= 1 and armijo in (0, 0.5).")
