"""Validated, counted evaluation of a :class:`~optim.problem.Problem`.

The evaluator checks shapes, counts objective evaluations and fills in missing
derivatives by finite differences.  Per point it always calls the user's functions
in the order objective, eq, ineq (then gradient, eq_jacobian, ineq_jacobian), so a
caller computing everything together can cache by ``x``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import BoundsError, NonFiniteError, ShapeError
from .finite_diff import CENTRAL_REL_STEP, FORWARD_REL_STEP, central_fits, forward_steps
from .problem import Problem

FloatArray = NDArray[np.float64]


@dataclass
class Point:
    """Function values (and, once computed, derivatives) at one point, unscaled."""

    x: FloatArray
    f: float
    c: FloatArray
    h: FloatArray
    g: FloatArray | None = None
    je: FloatArray | None = None
    ji: FloatArray | None = None
    hess: FloatArray | None = None
    """The user's objective Hessian approximation, symmetrized (``Problem.hessian``)."""


def _bounds(value: ArrayLike | None, n: int, fill: float, name: str) -> FloatArray:
    if value is None:
        return np.full(n, fill)
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        return np.full(n, float(arr))
    if arr.shape != (n,):
        raise ShapeError(f"{name} has shape {arr.shape}; expected ({n},) to match x0.")
    if np.isnan(arr).any():
        raise NonFiniteError(f"{name} contains NaN; use -inf/inf for absent bounds.")
    return arr.copy()


class Evaluator:
    """Evaluates a problem with shape checks, evaluation counting and finite differences.

    Args:
        problem: The problem.
        x0: Starting point, shape ``(n,)``.
        finite_difference: ``"forward"`` or ``"central"``.
        fd_step: Relative finite-difference step, or ``None`` for the default
            (``sqrt(eps)`` forward, ``cbrt(eps)`` central).

    Raises:
        ShapeError: x0 is not a 1-D array, or bounds do not match it.
        NonFiniteError: x0 contains NaN/inf.
        BoundsError: ``lb > ub`` somewhere, or a bound excludes every real value.

    """

    def __init__(self, problem: Problem, x0: ArrayLike, finite_difference: str, fd_step: float | None):
        x = np.asarray(x0, dtype=float)
        if x.ndim != 1 or x.size == 0:
            raise ShapeError(f"x0 must be a non-empty 1-D array; got shape {x.shape}.")
        if not np.all(np.isfinite(x)):
            bad = np.flatnonzero(~np.isfinite(x))
            raise NonFiniteError(f"x0 contains NaN or inf at indices {bad.tolist()}; pass finite values.")
        n = x.size
        self.problem = problem
        self.n = n
        self.lb = _bounds(problem.lb, n, -np.inf, "lb")
        self.ub = _bounds(problem.ub, n, np.inf, "ub")
        bad = np.flatnonzero(self.lb > self.ub)
        if bad.size:
            raise BoundsError(f"lb > ub at indices {bad.tolist()}; every lb[i] must be <= ub[i].")
        if np.any(self.lb == np.inf) or np.any(self.ub == -np.inf):
            raise BoundsError("lb = +inf or ub = -inf leaves no feasible value; use -inf/inf for no bound.")
        self.x0 = np.clip(x, self.lb, self.ub)
        self.central = finite_difference == "central"
        default = CENTRAL_REL_STEP if self.central else FORWARD_REL_STEP
        self.rel_step = default if fd_step is None else float(fd_step)
        self._default_step = fd_step is None
        self.nfev = 0
        self.m_eq = 0
        self.m_in = 0
        self.m_eq = self._vector(problem.eq, self.x0, -1, "eq").size
        self.m_in = self._vector(problem.ineq, self.x0, -1, "ineq").size

    # ----------------------------------------------------------------- values
    def _vector(self, fun: object, x: FloatArray, m: int, name: str) -> FloatArray:
        if fun is None:
            return np.zeros(0)
        v: FloatArray = np.asarray(fun(x), dtype=np.float64)  # type: ignore[operator]
        if v.ndim == 0:
            v = v.reshape(1)
        if v.ndim != 1 or (m >= 0 and v.shape[0] != m):
            want = "a 1-D array" if m < 0 else f"shape ({m},)"
            raise ShapeError(f"{name}(x) returned shape {v.shape}; expected {want}.")
        return v

    def _objective(self, x: FloatArray) -> float:
        self.nfev += 1
        v = np.asarray(self.problem.objective(x), dtype=float)
        if v.size != 1:
            raise ShapeError(f"objective(x) must return a scalar; got shape {v.shape}.")
        return float(v.reshape(()))

    def values(self, x: FloatArray) -> Point:
        """Evaluate objective, eq and ineq at ``x`` (in that order)."""
        f = self._objective(x)
        c = self._vector(self.problem.eq, x, self.m_eq, "eq")
        h = self._vector(self.problem.ineq, x, self.m_in, "ineq")
        return Point(x=x, f=f, c=c, h=h)

    def start(self) -> Point:
        """Evaluate values and derivatives at the (bound-projected) x0 and validate them.

        Raises:
            NonFiniteError: Some value or derivative at x0 is NaN/inf.

        """
        p = self.values(self.x0.copy())
        self.derivatives(p)
        for name, arr in (("objective", p.f), ("eq", p.c), ("ineq", p.h), ("gradient", p.g),
                          ("eq_jacobian", p.je), ("ineq_jacobian", p.ji), ("hessian", p.hess)):
            if arr is not None and not np.all(np.isfinite(np.asarray(arr))):
                raise NonFiniteError(f"{name} is NaN or inf at x0 (after clipping x0 into the bounds); "
                                     "start from a point where the functions are defined.")
        return p

    # ------------------------------------------------------------ derivatives
    def _matrix(self, fun: object, x: FloatArray, m: int, name: str) -> FloatArray:
        jac: FloatArray = np.asarray(fun(x), dtype=np.float64)  # type: ignore[operator]
        if m == 1 and jac.shape == (self.n,):
            jac = jac.reshape(1, self.n)
        if jac.shape != (m, self.n):
            raise ShapeError(f"{name}(x) returned shape {jac.shape}; expected ({m}, {self.n}).")
        return jac

    def derivatives(self, p: Point) -> None:
        """Fill ``p.g``, ``p.je`` and ``p.ji`` (analytic where given, else finite differences), and ``p.hess``."""
        pr = self.problem
        x = p.x
        if pr.gradient is not None:
            g = np.asarray(pr.gradient(x), dtype=float)
            if g.shape != (self.n,):
                raise ShapeError(f"gradient(x) returned shape {g.shape}; expected ({self.n},).")
            p.g = g
        if self.m_eq == 0:
            p.je = np.zeros((0, self.n))
        elif pr.eq_jacobian is not None:
            p.je = self._matrix(pr.eq_jacobian, x, self.m_eq, "eq_jacobian")
        if self.m_in == 0:
            p.ji = np.zeros((0, self.n))
        elif pr.ineq_jacobian is not None:
            p.ji = self._matrix(pr.ineq_jacobian, x, self.m_in, "ineq_jacobian")
        if p.g is None or p.je is None or p.ji is None:
            self._finite_differences(p)
        if pr.hessian is not None:
            hess = self._matrix(pr.hessian, x, self.n, "hessian")
            p.hess = 0.5 * (hess + hess.T)

    @property
    def forward_differences(self) -> bool:
        """True while some derivative is approximated by forward differences."""
        pr = self.problem
        analytic = pr.gradient is not None and (self.m_eq == 0 or pr.eq_jacobian is not None) and (
            self.m_in == 0 or pr.ineq_jacobian is not None)
        return not (analytic or self.central)

    def use_central(self) -> None:
        """Switch to central differences (and, unless ``fd_step`` was given, their step)."""
        self.central = True
        if self._default_step:
            self.rel_step = CENTRAL_REL_STEP

    def _finite_differences(self, p: Point) -> None:
        need_g, need_e, need_i = p.g is None, p.je is None, p.ji is None
        n = self.n
        g = np.zeros(n)
        je = np.zeros((self.m_eq, n))
        ji = np.zeros((self.m_in, n))
        h = forward_steps(p.x, self.lb, self.ub, self.rel_step)
        central = central_fits(p.x, self.lb, self.ub, np.abs(h)) if self.central else np.zeros(n, bool)
        xt = p.x.copy()

        def evaluate(xj: FloatArray) -> tuple[float, FloatArray, FloatArray]:
            f = self._objective(xj) if need_g else 0.0
            c = self._vector(self.problem.eq, xj, self.m_eq, "eq") if need_e else p.c
            hh = self._vector(self.problem.ineq, xj, self.m_in, "ineq") if need_i else p.h
            return f, c, hh

        for j in range(n):
            if h[j] == 0.0:
                continue
            step = abs(h[j]) if central[j] else h[j]
            xt[j] = p.x[j] + step
            f1, c1, h1 = evaluate(xt.copy())
            if central[j]:
                xt[j] = p.x[j] - step
                f0, c0, h0 = evaluate(xt.copy())
                denom = 2.0 * step
            else:
                f0, c0, h0 = p.f, p.c, p.h
                denom = step
            xt[j] = p.x[j]
            g[j] = (f1 - f0) / denom
            je[:, j] = (c1 - c0) / denom
            ji[:, j] = (h1 - h0) / denom
        if need_g:
            p.g = g
        if need_e:
            p.je = je
        if need_i:
            p.ji = ji
