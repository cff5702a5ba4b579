"""The SQP loop: QP step (normal or elastic), l1 merit line search with SOC, BFGS."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from optim.bfgs import DampedBFGS
from optim.elastic import ElasticQP
from optim.evaluator import Evaluator, Point
from optim.kkt import kkt_error, max_violation
from optim.merit import l1_violation, merit, predicted_reduction, update_penalty
from optim.options import Options
from optim.problem import Problem
from optim.qp import DenseQP, QPSolution
from optim.result import IterationRecord, Multipliers, Result
from optim.scaling import Scaling, compute_scaling

FloatArray = NDArray[np.float64]
Callback = Callable[[IterationRecord], bool | None]

STEERING_FRACTION = 0.1
STEERING_GROWTH = 10.0
MAX_STEERING = 6
ROUNDOFF = 10.0 * float(np.finfo(float).eps)
LS_FAILURE_INFEASIBLE = 1e-6
NOISE_FRACTION = 0.1
MAX_SOC = 3
NORMAL_QP_MAX_ITER = 150
ELASTIC_QP_MU = 1e-4
CONSISTENT_FRACTION = 1e-10
MAX_NORMAL_MULTIPLIER = 1e4


@dataclass
class _Scaled:
    """Scaled linearization at the current point."""

    f: float
    g: FloatArray
    c: FloatArray
    h: FloatArray
    je: FloatArray
    ji: FloatArray
    violation: float


@dataclass
class _Step:
    """A QP step with its multipliers and linearized violation."""

    qp: QPSolution
    elastic: bool
    linear_violation: float
    feasibility_reduction: float


def _max_multiplier(sol: QPSolution) -> float:
    """Largest equality/inequality multiplier magnitude of a QP solution."""
    return max(float(np.max(np.abs(sol.y), initial=0.0)), float(np.max(sol.z, initial=0.0)))


def solve(problem: Problem, x0: ArrayLike, tol: float = 1e-8, max_iter: int = 500,
          callback: Callback | None = None, **options: Any) -> Result:
    """Minimize ``problem`` from ``x0`` by SQP with damped BFGS and proxsuite QPs.

    Each iteration solves a QP for the scaled problem (elastic l1 version when the
    linearization is inconsistent), picks the l1 penalty from the multipliers,
    and runs a backtracking line search on the l1 merit function with one
    second-order correction to avoid the Maratos effect.

    Convergence (``"optimal"``) requires, at the same point, the scaled KKT error
    (see :func:`optim.kkt.kkt_error`, with the QP multipliers) ``<= tol`` and the
    unscaled ``max_violation <= feasibility_tol``.

    Args:
        problem: The problem.
        x0: Starting point; it is clipped into the bounds.
        tol: KKT tolerance (scaled units).
        max_iter: Maximum number of SQP iterations.
        callback: Called with an :class:`~optim.result.IterationRecord` every
            iteration; returning True stops the solve (status ``"failed"``,
            message ``"stopped by callback"``).
        **options: Extra options (see :class:`~optim.options.Options`):
            ``feasibility_tol`` (1e-8, absolute, unscaled constraint units),
            ``infeasibility_tol`` (1e-9: relative achievable l1-violation decrease
            below which a violated point counts as a stationary point of the
            violation), ``verbose`` (False), ``scaling`` (True),
            ``scaling_max_gradient`` (100), ``objective_scale`` / ``eq_scale`` /
            ``ineq_scale`` (explicit factors, override automatic scaling),
            ``finite_difference`` ("forward" or "central"), ``fd_step`` (relative
            step), ``second_order_correction`` (True), ``max_backtracks`` (30),
            ``armijo`` (1e-4), ``initial_penalty`` (1), ``max_penalty`` (1e12),
            ``qp_tol`` (proxsuite eps_abs and eps_rel, default min(1e-9, tol/100)),
            ``qp_max_iter`` (300, proxsuite outer iterations).

    Returns:
        The result.

    Raises:
        ShapeError: Inconsistent array shapes.
        NonFiniteError: NaN/inf in x0 or in the functions at x0.
        BoundsError: ``lb > ub``.
        OptionError: Unknown or invalid option.

    """
    start = time.perf_counter()
    opts = Options.build(tol, max_iter, options)
    ev = Evaluator(problem, x0, opts.finite_difference, opts.fd_step)
    point = ev.start()
    assert point.g is not None and point.je is not None and point.ji is not None
    scaling = compute_scaling(point.g, point.je, point.ji, opts.scaling, opts.scaling_max_gradient,
                              opts.objective_scale, opts.eq_scale, opts.ineq_scale)
    return _SQP(ev, scaling, opts, callback, start).run(point)


class _SQP:
    """State of one SQP solve."""

    def __init__(self, ev: Evaluator, scaling: Scaling, opts: Options, callback: Callback | None,
                 start: float):
        self.ev = ev
        self.sc = scaling
        self.opts = opts
        self.callback = callback
        self.start = start
        self.bfgs = DampedBFGS(ev.n)
        # A normal QP that does not converge quickly is usually (nearly) inconsistent:
        # the elastic QP, which is always feasible, is then the cheaper way forward.
        self.normal = DenseQP(opts.qp_eps, min(opts.qp_max_iter, NORMAL_QP_MAX_ITER))
        self.elastic = ElasticQP(ev.n, ev.m_eq, ev.m_in, DenseQP(opts.qp_eps, opts.qp_max_iter, ELASTIC_QP_MU))
        self.penalty = opts.initial_penalty
        self.history: list[IterationRecord] = []
        self.finite_lb = np.isfinite(ev.lb)
        self.finite_ub = np.isfinite(ev.ub)

    # ------------------------------------------------------------ helpers
    def scaled(self, p: Point) -> _Scaled:
        assert p.g is not None and p.je is not None and p.ji is not None
        c = self.sc.eq * p.c
        h = self.sc.ineq * p.h
        return _Scaled(f=self.sc.objective * p.f, g=self.sc.objective * p.g, c=c, h=h,
                       je=self.sc.eq[:, None] * p.je, ji=self.sc.ineq[:, None] * p.ji,
                       violation=l1_violation(c, h))

    def merit_at(self, p: Point) -> float:
        if not (np.isfinite(p.f) and np.all(np.isfinite(p.c)) and np.all(np.isfinite(p.h))):
            return np.inf
        viol = l1_violation(self.sc.eq * p.c, self.sc.ineq * p.h)
        return merit(self.sc.objective * p.f, viol, self.penalty)

    def violation(self, p: Point) -> float:
        return max_violation(p.c, p.h, p.x, self.ev.lb, self.ev.ub)

    def clean_box(self, zbox: FloatArray) -> FloatArray:
        z = zbox.copy()
        z[(z > 0) & ~self.finite_ub] = 0.0
        z[(z < 0) & ~self.finite_lb] = 0.0
        return z

    # --------------------------------------------------------------- step
    def compute_step(self, s: _Scaled, x: FloatArray) -> _Step | None:
        b = self.bfgs.matrix
        lbox = self.ev.lb - x
        ubox = self.ev.ub - x
        sol = self.normal.solve(b, s.g, s.je, -s.c, s.ji, -s.h, lbox, ubox)
        if sol.ok and _max_multiplier(sol) <= MAX_NORMAL_MULTIPLIER:
            return _Step(qp=sol, elastic=False, linear_violation=0.0, feasibility_reduction=s.violation)
        # Infeasible, unsolved, or a nearly inconsistent linearization (huge
        # multipliers, which would blow up the l1 penalty): take the elastic step.
        el = self.elastic.solve(b, s.g, s.je, s.ji, s.c, s.h, lbox, ubox, self.penalty)
        if not el.qp.ok:
            return None
        if el.linear_violation <= CONSISTENT_FRACTION * max(1.0, s.violation):
            # proxsuite wrongly gave up on a consistent linearization: a normal step.
            return _Step(qp=el.qp, elastic=False, linear_violation=0.0, feasibility_reduction=s.violation)
        reduction = s.violation
        if el.linear_violation > 0.0:
            zero = np.zeros_like(s.g)
            feas = self.elastic.solve(b, zero, s.je, s.ji, s.c, s.h, lbox, ubox, self.penalty)
            if feas.qp.ok:
                reduction = max(s.violation - feas.linear_violation, 0.0)
                for _ in range(MAX_STEERING):
                    if (s.violation - el.linear_violation >= STEERING_FRACTION * reduction
                            or self.penalty >= self.opts.max_penalty):
                        break
                    self.penalty = min(self.penalty * STEERING_GROWTH, self.opts.max_penalty)
                    trial = self.elastic.solve(b, s.g, s.je, s.ji, s.c, s.h, lbox, ubox, self.penalty)
                    if not trial.qp.ok:
                        break
                    el = trial
        return _Step(qp=el.qp, elastic=True, linear_violation=el.linear_violation,
                     feasibility_reduction=reduction)

    # -------------------------------------------------------- line search
    def line_search(self, p: Point, s: _Scaled, step: _Step) -> tuple[Point, float, bool] | None:
        """Backtracking on the l1 merit with one second-order correction.

        Returns:
            ``(new point, step length, used SOC)`` or None when no acceptable step was found.

        """
        d = step.qp.d
        b = self.bfgs.matrix
        gd = float(s.g @ d)
        dbd = float(d @ b @ d)
        pred = predicted_reduction(gd, dbd, self.penalty, s.violation, step.linear_violation)
        phi0 = merit(s.f, s.violation, self.penalty)
        slack = ROUNDOFF * max(1.0, abs(phi0))
        lb, ub = self.ev.lb, self.ev.ub
        alpha = 1.0
        for _ in range(self.opts.max_backtracks):
            trial = self.ev.values(np.clip(p.x + alpha * d, lb, ub))
            phi = self.merit_at(trial)
            if phi <= phi0 - self.opts.armijo * alpha * pred + slack or self.feasible_decrease(
                    p, trial, s.f, alpha * gd + 0.5 * alpha * alpha * dbd):
                return trial, alpha, False
            if alpha == 1.0 and self.opts.second_order_correction and not step.elastic and np.isfinite(phi):
                corrected: Point | None = trial
                for _ in range(MAX_SOC):
                    assert corrected is not None
                    corrected = self.second_order_correction(p, s, corrected.x - p.x, corrected)
                    if corrected is None:
                        break
                    if self.merit_at(corrected) <= phi0 - self.opts.armijo * pred + slack:
                        return corrected, 1.0, True
            if np.isfinite(phi):
                denom = 2.0 * (phi - phi0 + alpha * pred)
                new = alpha * alpha * pred / denom if denom > 0 else 0.5 * alpha
                alpha = float(np.clip(new, 0.1 * alpha, 0.5 * alpha))
            else:
                alpha *= 0.1
        return None

    def feasible_decrease(self, p: Point, trial: Point, f0: float, model: float) -> bool:
        """Objective-only Armijo test used when both points are feasible to within noise.

        Near a solution the l1 merit is dominated by QP-accuracy noise in the
        violation; when both points violate the constraints by less than
        ``NOISE_FRACTION * feasibility_tol`` the step is judged on the objective alone.
        """
        noise = NOISE_FRACTION * self.opts.feasibility_tol
        if self.violation(p) > noise or not np.isfinite(trial.f) or self.violation(trial) > noise:
            return False
        f1 = self.sc.objective * trial.f
        return f1 <= f0 + self.opts.armijo * model + ROUNDOFF * max(1.0, abs(f0))

    def second_order_correction(self, p: Point, s: _Scaled, d: FloatArray, trial: Point) -> Point | None:
        c_t = self.sc.eq * trial.c
        h_t = self.sc.ineq * trial.h
        sol = self.normal.solve(self.bfgs.matrix, s.g, s.je, s.je @ d - c_t, s.ji, s.ji @ d - h_t,
                                self.ev.lb - p.x, self.ev.ub - p.x)
        if not sol.ok:
            return None
        return self.ev.values(np.clip(p.x + sol.d, self.ev.lb, self.ev.ub))

    # --------------------------------------------------------------- loop
    def run(self, p: Point) -> Result:
        opts = self.opts
        s = self.scaled(p)
        best = p
        best_violation = self.violation(p)
        last_alpha, last_norm, last_soc = 0.0, 0.0, False
        status, message = "iteration_limit", f"iteration limit ({opts.max_iter}) reached"
        mult: tuple[FloatArray, FloatArray, FloatArray] = (np.zeros(self.ev.m_eq), np.zeros(self.ev.m_in),
                                                           np.zeros(self.ev.n))
        kkt = np.inf
        nit = 0
        was_elastic = False
        for k in range(opts.max_iter + 1):
            step = self.compute_step(s, p.x)
            if step is None:
                if not self.bfgs.fresh:
                    self.bfgs.reset()
                    continue
                tiny = last_norm <= LS_FAILURE_INFEASIBLE * (1.0 + float(np.max(np.abs(p.x))))
                if was_elastic and self.violation(p) > opts.feasibility_tol and tiny:
                    status = "infeasible"
                    message = "elastic iterations stalled at a (near) stationary point of the constraint violation"
                else:
                    status, message = "failed", "QP subproblem could not be solved even in elastic mode"
                break
            was_elastic = step.elastic
            zbox = self.clean_box(step.qp.zbox)
            kkt = kkt_error(s.g, s.je, s.ji, s.h, p.x, self.ev.lb, self.ev.ub, step.qp.y, step.qp.z, zbox)
            mult = (step.qp.y, step.qp.z, zbox)
            viol = self.violation(p)
            record = IterationRecord(iteration=k, x=p.x.copy(), fun=p.f, max_violation=viol, kkt_error=kkt,
                                     step_norm=last_norm, step_size=last_alpha, penalty=self.penalty,
                                     elastic=step.elastic, second_order_correction=last_soc, nfev=self.ev.nfev)
            self.history.append(record)
            if opts.verbose:
                print(f"{k:4d} f={p.f: .10e} viol={viol:.2e} kkt={kkt:.2e} |d|={last_norm:.2e} "
                      f"a={last_alpha:.3f} nu={self.penalty:.2e}{' E' if step.elastic else ''}"
                      f"{' S' if last_soc else ''}")
            if viol <= opts.feasibility_tol and kkt <= opts.tol:
                status, message = "optimal", "KKT conditions satisfied to the requested tolerance"
                break
            if (step.elastic and viol > opts.feasibility_tol
                    and step.feasibility_reduction <= opts.infeasibility_tol * max(1.0, s.violation)):
                status = "infeasible"
                message = "converged to a stationary point of the constraint violation"
                break
            if self.callback is not None and self.callback(record):
                status, message = "failed", "stopped by callback"
                break
            if k == opts.max_iter:
                break
            if not step.elastic:  # in elastic mode the steering rule sets the penalty
                self.penalty = update_penalty(
                    self.penalty, _max_multiplier(step.qp),
                    float(s.g @ step.qp.d), float(step.qp.d @ self.bfgs.matrix @ step.qp.d),
                    s.violation, step.linear_violation, opts.max_penalty)
            found = self.line_search(p, s, step)
            if found is None:
                if not self.bfgs.fresh:
                    self.bfgs.reset()
                    continue
                stalled = step.feasibility_reduction <= LS_FAILURE_INFEASIBLE * max(1.0, s.violation)
                if step.elastic and viol > opts.feasibility_tol and stalled:
                    status = "infeasible"
                    message = "line search stalled at a (near) stationary point of the constraint violation"
                else:
                    status = "failed"
                    message = (f"line search found no merit decrease after {opts.max_backtracks} backtracks "
                               f"(KKT error {kkt:.2e}, violation {viol:.2e})")
                break
            new, last_alpha, last_soc = found
            self.ev.derivatives(new)
            s_new = self.scaled(new)
            y, z = step.qp.y, step.qp.z
            grad_diff = s_new.g - s.g + (s_new.je - s.je).T @ y + (s_new.ji - s.ji).T @ z
            dx = new.x - p.x
            last_norm = float(np.max(np.abs(dx)))
            self.bfgs.update(dx, grad_diff)
            p, s = new, s_new
            nit += 1
            v = self.violation(p)
            if v < best_violation:
                best, best_violation = p, v
        if status == "infeasible" and best_violation < self.violation(p):
            p = best
        return self.result(p, status, message, nit, kkt, mult)

    def result(self, p: Point, status: str, message: str, nit: int, kkt: float,
               mult: tuple[FloatArray, FloatArray, FloatArray]) -> Result:
        sf = self.sc.objective
        y, z, zbox = mult
        multipliers = Multipliers(eq=y * self.sc.eq / sf, ineq=z * self.sc.ineq / sf, bounds=zbox / sf)
        return Result(x=p.x.copy(), fun=float(p.f), success=status == "optimal", status=status,
                      message=message, nit=nit, nfev=self.ev.nfev, max_violation=self.violation(p),
                      kkt_error=float(kkt), multipliers=multipliers, time_s=time.perf_counter() - self.start,
                      history=self.history)
