"""The SQP loop: QP step (normal or elastic), l1 merit line search with SOC, BFGS."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .bfgs import DampedBFGS
from .elastic import ElasticQP
from .evaluator import Evaluator, Point
from .kkt import kkt_error, least_squares_multipliers, max_violation
from .merit import Penalties, l1_violation
from .options import Options
from .problem import Problem
from .qp import QPSolution, QPSolver, compiled_least_distance_qp, solve_qp
from .result import IterationRecord, Multipliers, Result
from .rows import Rows
from .scaling import Scaling, compute_scaling
from .structured import StructuredSR1

FloatArray = NDArray[np.float64]
Callback = Callable[[IterationRecord], bool | None]

STEERING_FRACTION = 0.1
STEERING_GROWTH = 10.0
MAX_STEERING = 6
FEASIBILITY_WEIGHT = 1e6
FEASIBILITY_WEIGHT_STEP = 100.0
ROUNDOFF = 10.0 * float(np.finfo(float).eps)
LS_FAILURE_INFEASIBLE = 1e-6
NOISE_FRACTION = 0.1
MAX_SOC = 3
SOC_MERIT_RATIO = 1.0
"""Largest merit increase of the full step, in multiples of the predicted decrease, that is
still worth second-order corrections: the Maratos effect raises the merit by about as much
as the (second-order) decrease the step predicts, a far worse full step needs a shorter one."""
INFEASIBLE_STALL = 3
"""Consecutive elastic iterations with (near) zero achievable violation reduction before
``"infeasible"``: one feasibility-QP estimate, e.g. at x0, is not a certificate."""
CENTRAL_SWITCH_STEP = 1e-6
"""Largest last step (inf-norm) at a feasible non-stationary point that switches
forward to central differences (once), as SNOPT does near an optimum."""
CENTRAL_SWITCH_FLAT = 5
"""Consecutive steps that changed the scaled objective by at most ``tol * max(1, |f|)``
(SLSQP's stop test) after which a nearly feasible, non-stationary point also switches
to central differences: the forward-difference error is then the likely KKT floor."""
CENTRAL_SWITCH_VIOLATION = 100.0
"""Largest violation, in multiples of ``feasibility_tol``, of a "nearly feasible" point."""
MIN_BACKTRACK = 0.1
MAX_BACKTRACK = 0.5
HESSIAN_MULTIPLIER_CAP = 1e3
QP_ACCURACY = 1e-2
"""An iterative QP engine's residual tolerance, in multiples of the smaller of ``tol`` and ``feasibility_tol``."""


@dataclass
class _Scaled:
    """Scaled linearization at the current point.

    ``rows`` are the QPs' inequality rows, the scaled inequality Jacobian ``ji`` (a view of its first rows) then
    the finite bounds' unit rows, built once per point and shared by every QP and KKT test there.
    """

    f: float
    g: FloatArray
    c: FloatArray
    h: FloatArray
    je: FloatArray
    ji: FloatArray
    rows: Rows
    violation: float
    hess: FloatArray | None = None

    @property
    def ji_magnitude(self) -> FloatArray:
        """``|ji|``, from ``rows``."""
        return self.rows.magnitude[:self.ji.shape[0]]


@dataclass
class _Step:
    """A QP step with its multipliers.

    ``feasibility_reduction`` is the largest achievable reduction of the linearized
    l1 violation (the current violation for a normal step).
    """

    d: FloatArray
    y: FloatArray
    z: FloatArray
    zbox: FloatArray
    elastic: bool
    feasibility_reduction: float


def _linear_violation(s: _Scaled, d: FloatArray) -> float:
    """l1 violation of the linearized constraints after the step ``d``."""
    return l1_violation(s.c + s.je @ d, s.h + s.ji @ d)


def solve(problem: Problem, x0: ArrayLike, tol: float = 1e-8, max_iter: int = 500,
          callback: Callback | None = None, **options: Any) -> Result:
    """Minimize ``problem`` from ``x0`` by SQP with damped BFGS and least-distance (NNLS) or ProxQP QPs.

    Each iteration solves a QP for the scaled problem (elastic l1 version when the
    linearization is inconsistent; its Hessian is damped BFGS, or, when the problem gives an objective
    Hessian approximation, that plus an SR1 estimate of the rest, :class:`~optim.structured.StructuredSR1`),
    updates the per-constraint l1 penalties from the
    multipliers (Powell),
    and runs a backtracking line search on the l1 merit function with second-order
    corrections of a rejected full step that increased the violation (Maratos effect).
    Forward differences switch to central ones once the point is (nearly) feasible but
    the steps or the objective changes have become negligible.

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
            ``armijo`` (1e-4), ``elastic_weight`` (100, initial elastic slack weight),
            ``max_penalty`` (1e12, cap of the merit and elastic weights),
            ``hessian_scaling`` (True: rescale the BFGS identity by ``|y|/|s|`` at each
            (re)start, :class:`~optim.bfgs.DampedBFGS`), ``qp_solver`` ("nnls": the
            least-distance QP of :mod:`optim.qp`; "proxsuite": ProxQP to ``QP_ACCURACY``
            times ``min(tol, feasibility_tol)``, polished on its active set,
            :class:`~optim.proxqp.ProxQP`; ``Result.qp_time_s`` is the time spent in it).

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


def _qp_engine(opts: Options) -> QPSolver:
    """The QP engine of ``opts.qp_solver``; ProxQP's accuracy is ``QP_ACCURACY`` times the SQP's tolerances."""
    if opts.qp_solver == "proxsuite":
        from .proxqp import ProxQP

        return ProxQP(eps_abs=QP_ACCURACY * min(opts.tol, opts.feasibility_tol), eps_infeasible=opts.infeasibility_tol)
    return compiled_least_distance_qp


class _TimedQP:
    """A QP engine that adds up the wall-clock time of its calls (``Result.qp_time_s``)."""

    def __init__(self, engine: QPSolver):
        self.engine = engine
        self.seconds = 0.0

    def __call__(self, bmat: FloatArray, g: FloatArray, a: FloatArray, b: FloatArray, gmat: FloatArray,
                 u: FloatArray, warm: QPSolution | None = None) -> QPSolution | None:
        began = time.perf_counter()
        try:
            return self.engine(bmat, g, a, b, gmat, u, warm)
        finally:
            self.seconds += time.perf_counter() - began


class _SQP:
    """State of one SQP solve."""

    def __init__(self, ev: Evaluator, scaling: Scaling, opts: Options, callback: Callback | None,
                 start: float):
        self.ev = ev
        self.sc = scaling
        self.opts = opts
        self.callback = callback
        self.start = start
        self.quasi_newton: DampedBFGS | StructuredSR1 = (DampedBFGS(ev.n, scaled=opts.hessian_scaling)
                                                 if ev.problem.hessian is None else StructuredSR1(ev.n))
        self.penalties = Penalties(ev.m_eq, ev.m_in, opts.max_penalty)
        self.weight = opts.elastic_weight
        self.history: list[IterationRecord] = []
        self.upper = np.flatnonzero(np.isfinite(ev.ub))
        self.lower = np.flatnonzero(np.isfinite(ev.lb))
        eye = np.eye(ev.n)
        self.box_rows = np.vstack([eye[self.upper], -eye[self.lower]])
        self.qp = _TimedQP(_qp_engine(opts))

    # ------------------------------------------------------------ helpers
    def scaled(self, p: Point) -> _Scaled:
        assert p.g is not None and p.je is not None and p.ji is not None
        c = self.sc.eq * p.c
        h = self.sc.ineq * p.h
        m = h.size
        matrix = np.empty((m + self.box_rows.shape[0], self.ev.n))
        np.multiply(self.sc.ineq[:, None], p.ji, out=matrix[:m])
        matrix[m:] = self.box_rows
        return _Scaled(f=self.sc.objective * p.f, g=self.sc.objective * p.g, c=c, h=h,
                       je=self.sc.eq[:, None] * p.je, ji=matrix[:m], rows=Rows(matrix),
                       violation=l1_violation(c, h),
                       hess=None if p.hess is None else self.sc.objective * p.hess)

    def matrix(self, s: _Scaled) -> FloatArray:
        """The QP's Hessian at the linearization ``s``."""
        if isinstance(self.quasi_newton, StructuredSR1):
            assert s.hess is not None
            return self.quasi_newton.combined(s.hess)
        return self.quasi_newton.matrix

    def merit_at(self, p: Point) -> float:
        if not (np.isfinite(p.f) and np.all(np.isfinite(p.c)) and np.all(np.isfinite(p.h))):
            return np.inf
        return self.penalties.merit(self.sc.objective * p.f, self.sc.eq * p.c, self.sc.ineq * p.h)

    def violation(self, p: Point) -> float:
        return max_violation(p.c, p.h, p.x, self.ev.lb, self.ev.ub)

    def rows(self, s: _Scaled, x: FloatArray, h: FloatArray) -> tuple[Rows, FloatArray]:
        """Inequality rows ``G d <= u`` of the QP: linearized constraints, then finite bounds."""
        u = np.concatenate([-h, self.ev.ub[self.upper] - x[self.upper], x[self.lower] - self.ev.lb[self.lower]])
        return s.rows, u

    def split(self, z: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Inequality multipliers and signed bound multipliers from the QP row multipliers."""
        m, nu = self.ev.m_in, self.upper.size
        zbox = np.zeros(self.ev.n)
        zbox[self.upper] += z[m:m + nu]
        zbox[self.lower] -= z[m + nu:]
        return z[:m], zbox

    # --------------------------------------------------------------- step
    def compute_step(self, s: _Scaled, x: FloatArray) -> _Step | None:
        """Normal QP step, or the relaxed (elastic) step when the linearization is inconsistent."""
        b = self.matrix(s)
        gmat, u = self.rows(s, x, s.h)
        sol = solve_qp(b, s.g, s.je, -s.c, gmat, u, self.qp)
        if sol is not None:
            z, zbox = self.split(sol.z)
            return _Step(d=sol.d, y=sol.y, z=z, zbox=zbox, elastic=False, feasibility_reduction=s.violation)
        soft = np.flatnonzero(s.h > 0.0)
        elastic = ElasticQP(s.je, s.c, gmat, u, soft)
        achievable = self.achievable_reduction(s, b, elastic, soft)
        if achievable is None:
            return None
        el = None
        for _ in range(MAX_STEERING + 1):
            w_eq = np.maximum(self.penalties.eq, self.weight)
            w_soft = np.maximum(self.penalties.ineq[soft], self.weight)
            trial = elastic.solve(b, s.g, w_eq, w_soft, self.qp)
            if trial is None:
                # Larger weights only make the least-distance problem worse conditioned.
                break
            el, eq_w, soft_w = trial, w_eq, w_soft
            if s.violation - _linear_violation(s, el.d) >= STEERING_FRACTION * achievable:
                break
            if self.weight >= self.opts.max_penalty:
                break
            self.weight = min(self.weight * STEERING_GROWTH, self.opts.max_penalty)
        if el is None:
            return None
        # The merit function gets the weights the elastic QP minimized (descent direction).
        self.penalties.raise_to(eq_w, soft, soft_w)
        z, zbox = self.split(el.z)
        return _Step(d=el.d, y=el.y, z=z, zbox=zbox, elastic=True, feasibility_reduction=achievable)

    def achievable_reduction(self, s: _Scaled, b: FloatArray, elastic: ElasticQP,
                             soft: NDArray[np.intp]) -> float | None:
        """Reduction of the linearized l1 violation achieved by the feasibility (``g = 0``) elastic QP.

        The slack weight ``FEASIBILITY_WEIGHT`` makes the QP nearly the l1 violation
        minimization, but it also makes the least-distance problem ill-conditioned
        (relative errors ~ weight * eps * condition), and its primal check may then
        reject the solution.  The weight is then lowered by ``FEASIBILITY_WEIGHT_STEP``
        down to ``elastic_weight``: any solved weight gives a valid (lower) estimate.
        None when no weight gives a solution.
        """
        weight = FEASIBILITY_WEIGHT
        while True:
            feas = elastic.solve(b, np.zeros_like(s.g), np.full(s.c.size, weight), np.full(soft.size, weight),
                                 self.qp)
            if feas is not None:
                return max(s.violation - _linear_violation(s, feas.d), 0.0)
            if weight <= self.opts.elastic_weight:
                return None
            weight = max(weight / FEASIBILITY_WEIGHT_STEP, self.opts.elastic_weight)

    # -------------------------------------------------------- line search
    def line_search(self, p: Point, s: _Scaled, step: _Step) -> tuple[Point, float, bool] | None:
        """Backtracking on the l1 merit with second-order corrections of the full step.

        Returns:
            ``(new point, step length, used SOC)`` or None when no acceptable step was found.

        """
        d = step.d
        gd = float(s.g @ d)
        weighted = self.penalties.weighted_violation(s.c, s.h)
        slope = gd + self.penalties.weighted_violation(s.c + s.je @ d, s.h + s.ji @ d) - weighted
        dbd = float(d @ self.matrix(s) @ d)
        phi0 = s.f + weighted
        slack = ROUNDOFF * max(1.0, abs(phi0))
        descent = min(slope, 0.0)
        lb, ub = self.ev.lb, self.ev.ub
        alpha = 1.0
        for _ in range(self.opts.max_backtracks):
            trial = self.ev.values(np.clip(p.x + alpha * d, lb, ub))
            phi = self.merit_at(trial)
            if phi <= phi0 + self.opts.armijo * alpha * descent + slack or self.feasible_decrease(
                    p, trial, s.f, alpha * gd + 0.5 * alpha * alpha * dbd):
                return trial, alpha, False
            if (alpha == 1.0 and self.opts.second_order_correction and not step.elastic and np.isfinite(phi)
                    and phi - phi0 <= -SOC_MERIT_RATIO * descent):
                corrected = self.corrections(p, s, trial, phi0 + self.opts.armijo * descent + slack, slack)
                if corrected is not None:
                    return corrected, 1.0, True
            if np.isfinite(phi):
                curvature = phi - phi0 - alpha * slope
                new = -slope * alpha * alpha / (2.0 * curvature) if curvature > 0 and slope < 0 else 0.5 * alpha
                alpha = float(np.clip(new, MIN_BACKTRACK * alpha, MAX_BACKTRACK * alpha))
            else:
                alpha *= MIN_BACKTRACK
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

    def corrections(self, p: Point, s: _Scaled, trial: Point, target: float, noise: float) -> Point | None:
        """Up to ``MAX_SOC`` second-order corrections of a rejected full step; the first with merit ``<= target``.

        A correction only helps against the Maratos effect, where the step is spoiled by the
        curvature of the constraints: it is tried only when the (scaled l1) violation at the
        trial point exceeds the current one by more than ``noise``, and another one only
        while each correction reduces the violation of the point it corrects.  With linear
        constraints, or when the full step was rejected for the objective's sake, no
        evaluation is spent on it.
        """
        previous = l1_violation(self.sc.eq * trial.c, self.sc.ineq * trial.h)
        if not previous > s.violation + noise:
            return None
        for _ in range(MAX_SOC):
            corrected = self.second_order_correction(p, s, trial.x - p.x, trial)
            if corrected is None:
                return None
            if self.merit_at(corrected) <= target:
                return corrected
            violation = l1_violation(self.sc.eq * corrected.c, self.sc.ineq * corrected.h)
            if not violation < previous:
                return None
            trial, previous = corrected, violation
        return None

    def second_order_correction(self, p: Point, s: _Scaled, d: FloatArray, trial: Point) -> Point | None:
        """Step of the QP whose constraints are shifted by the trial point's linearization error."""
        c_t = self.sc.eq * trial.c
        h_t = self.sc.ineq * trial.h
        gmat, u = self.rows(s, p.x, h_t - s.ji @ d)
        sol = solve_qp(self.matrix(s), s.g, s.je, s.je @ d - c_t, gmat, u, self.qp)
        if sol is None:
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
        stall = 0
        flat = 0
        for k in range(opts.max_iter + 1):
            step = self.compute_step(s, p.x)
            if step is None:
                if not self.quasi_newton.identity:
                    self.quasi_newton.reset()
                    continue
                tiny = last_norm <= LS_FAILURE_INFEASIBLE * (1.0 + float(np.max(np.abs(p.x))))
                if was_elastic and self.violation(p) > opts.feasibility_tol and tiny:
                    status = "infeasible"
                    message = "elastic iterations stalled at a (near) stationary point of the constraint violation"
                else:
                    status, message = "failed", "QP subproblem could not be solved even in elastic mode"
                break
            was_elastic = step.elastic
            kkt = kkt_error(s.g, s.je, s.ji, s.h, p.x, self.ev.lb, self.ev.ub, step.y, step.z, step.zbox,
                            ji_magnitude=s.ji_magnitude)
            mult = (step.y, step.z, step.zbox)
            viol = self.violation(p)
            if viol <= opts.feasibility_tol and kkt > opts.tol:
                # Degenerate active sets: the QP multipliers may be a poor certificate.
                ls = least_squares_multipliers(s.g, s.je, s.ji, s.h, p.x, self.ev.lb, self.ev.ub,
                                               ji_magnitude=s.ji_magnitude)
                kkt_ls = kkt_error(s.g, s.je, s.ji, s.h, p.x, self.ev.lb, self.ev.ub, *ls, ji_magnitude=s.ji_magnitude)
                if opts.verbose:
                    print(f"     least-squares KKT {kkt_ls:.2e}")
                if kkt_ls < kkt:
                    kkt, mult = kkt_ls, ls
            stalled_near_optimum = (viol <= opts.feasibility_tol and last_norm <= CENTRAL_SWITCH_STEP) or (
                viol <= CENTRAL_SWITCH_VIOLATION * opts.feasibility_tol and flat >= CENTRAL_SWITCH_FLAT)
            if kkt > opts.tol and k > 0 and stalled_near_optimum and self.ev.forward_differences:
                # (Nearly) feasible, no progress, yet not stationary: forward-difference noise
                # (O(sqrt(eps)) relative) is the likely floor; refine the derivatives.
                self.ev.use_central()
                self.ev.derivatives(p)
                s = self.scaled(p)
                continue
            if not step.elastic:
                self.penalties.update(step.y, step.z)
            record = IterationRecord(iteration=k, x=p.x.copy(), fun=p.f, max_violation=viol, kkt_error=kkt,
                                     step_norm=last_norm, step_size=last_alpha, penalty=self.penalties.largest,
                                     elastic=step.elastic, second_order_correction=last_soc, nfev=self.ev.nfev)
            self.history.append(record)
            if opts.verbose:
                print(f"{k:4d} f={p.f: .10e} viol={viol:.2e} kkt={kkt:.2e} |d|={last_norm:.2e} "
                      f"a={last_alpha:.3f} rho={self.penalties.largest:.2e}"
                      f"{' E' if step.elastic else ''}{' S' if last_soc else ''}")
            if viol <= opts.feasibility_tol and kkt <= opts.tol:
                status, message = "optimal", "KKT conditions satisfied to the requested tolerance"
                break
            stationary = step.feasibility_reduction <= opts.infeasibility_tol * max(1.0, s.violation)
            stall = stall + 1 if step.elastic and viol > opts.feasibility_tol and stationary else 0
            if stall >= INFEASIBLE_STALL:
                status = "infeasible"
                message = "converged to a stationary point of the constraint violation"
                break
            if self.callback is not None and self.callback(record):
                status, message = "failed", "stopped by callback"
                break
            if k == opts.max_iter:
                break
            found = self.line_search(p, s, step)
            if found is None:
                if not self.quasi_newton.identity:
                    self.quasi_newton.reset()
                    continue
                stalled = step.feasibility_reduction <= LS_FAILURE_INFEASIBLE * max(1.0, s.violation)
                if step.elastic and viol > opts.feasibility_tol and stalled and k >= INFEASIBLE_STALL:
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
            # Multipliers of degenerate (nearly dependent or vanishing-gradient) active rows
            # reach 1e6-1e9; times finite-difference Jacobian noise they would swamp the
            # Lagrangian gradient difference, so the Hessian update uses capped ones.
            y = np.clip(step.y, -HESSIAN_MULTIPLIER_CAP, HESSIAN_MULTIPLIER_CAP)
            z = np.minimum(step.z, HESSIAN_MULTIPLIER_CAP)
            grad_diff = s_new.g - s.g + (s_new.je - s.je).T @ y + (s_new.ji.T @ z - s.ji.T @ z)
            dx = new.x - p.x
            last_norm = float(np.max(np.abs(dx)))
            flat = flat + 1 if abs(s_new.f - s.f) <= opts.tol * max(1.0, abs(s.f)) else 0
            if isinstance(self.quasi_newton, StructuredSR1):
                assert s_new.hess is not None
                self.quasi_newton.update(dx, grad_diff, s_new.hess)
            else:
                self.quasi_newton.update(dx, grad_diff)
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
                      qp_time_s=self.qp.seconds,
                      history=self.history)
