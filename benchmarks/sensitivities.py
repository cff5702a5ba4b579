"""Do the sensitivities predict what relaxing a limit buys? Predicted against re-solved cost changes.

For each case (three robots, six gaits) the gait is optimized (``optimize``'s defaults), its binding limits are
explained (``biped_gaits.explain``: the envelope theorem on the multipliers at the optimum), and the three
adjustable limits with the largest |relative| sensitivity are each relaxed by 1 % of their value and the gait
solved again from the optimum on the same grid (``explanations.resolve_with_limit``). The obtained cost change
must match the predicted one (sensitivity times the change) within 10 % of the change, or within 0.05 % of the
cost where the change is smaller than that.

    python benchmarks/sensitivities.py
"""

from __future__ import annotations

import time
import warnings

from biped_gaits import optimize
from biped_gaits.errors import BipedGaitsWarning
from biped_gaits.solve.explanations import explain_problem, problem_of, resolve_with_limit

CASES = [("table3", 1, 0.5), ("table3", 3, 0.7), ("table3", 4, 1.2), ("table3", 6, 1.2),
         ("rabbit", 1, 0.6), ("rabbit", 2, 0.5), ("rabbit", 4, 1.0), ("rabbit", 5, 0.8),
         ("phema", 2, 0.6), ("phema", 3, 0.6), ("phema", 4, 0.8), ("phema", 6, 1.0)]
"""(robot, gait, speed m/s): every gait, every robot, speeds all three reach optimally in docs/study."""
RELAX = 0.01
"""Each limit relaxed by this fraction of its value."""
TOP = 3
"""The binding limits tried per case, largest |relative| first."""
RELATIVE_TOLERANCE = 0.10
"""Of the obtained cost change."""
COST_TOLERANCE = 5e-4
"""Of the cost, where the change is tiny."""
LOCAL = 0.1
"""Where a relaxation is outside the tolerance, it is tried again this many times smaller (a first-order prediction
holds until another limit starts to bind)."""


def main() -> None:
    """Print one row per relaxed limit and the count within tolerance."""
    began = time.perf_counter()
    print(f"{'case':20} {'limit':30} {'value':>10} {'rel %/%':>8} {'predicted':>11} {'obtained':>11} "
          f"{'error':>8}  verdict")
    within = total = 0
    for robot, gait, speed in CASES:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", BipedGaitsWarning)
            result = optimize(robot, gait, speed)
        case = f"{robot} {gait} {speed:g}"
        if not result.optimal:
            print(f"{case:20} {result.status}: no optimum to explain")
            continue
        problem, y = problem_of(result)
        explanation = explain_problem(problem, y)
        chosen = [b for b in explanation.bindings if b.limit.adjustable and b.limit.value][:TOP]
        for binding in chosen:
            limit = binding.limit
            assert limit.value is not None and binding.sensitivity is not None and binding.relative is not None
            change = RELAX * abs(limit.value) * limit.relax
            status, cost = resolve_with_limit(problem, y, limit.key, limit.value + change)
            predicted, obtained = binding.sensitivity * change, cost - explanation.cost
            tolerance = max(RELATIVE_TOLERANCE * abs(obtained), COST_TOLERANCE * explanation.cost)
            ok = status == "optimal" and abs(obtained - predicted) <= tolerance
            within, total = within + ok, total + 1
            error = abs(obtained - predicted) / max(abs(obtained), 1e-12)
            tiny = abs(obtained - predicted) > RELATIVE_TOLERANCE * abs(obtained)
            verdict = (("within 0.05 % of the cost (a tiny change)" if tiny else "within") if ok
                       else f"OUTSIDE (re-solve {status})" if status != "optimal" else "OUTSIDE")
            if not ok and status == "optimal":  # is the derivative right, and the 1 % beyond an active-set change?
                closer = change * LOCAL
                _, nearer = resolve_with_limit(problem, y, limit.key, limit.value + closer)
                verdict += (f"; at {100 * RELAX * LOCAL:g} % obtained/predicted "
                            f"{(nearer - explanation.cost) / (binding.sensitivity * closer):.3f}")
            print(f"{case:20} {limit.name[:30]:30} {limit.value:10.4g} {binding.relative:+8.3f} {predicted:+11.4g} "
                  f"{obtained:+11.4g} {100 * error:7.2f}%  {verdict}")
    print(f"{within} of {total} within tolerance (10 % of the change, or 0.05 % of the cost); "
          f"{time.perf_counter() - began:.0f} s")


if __name__ == "__main__":
    main()
