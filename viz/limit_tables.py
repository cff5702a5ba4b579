"""The study report's two tables of limits, from the binding sets the result files record (``limits.binding``).

What stops each gait's largest speed (the limits binding there, ranked by what 1 % of each is worth), and what
each limit costs at the headline speeds. Nothing is computed here: a result optimized before the files recorded
their binding set shows as such.
"""

from __future__ import annotations

from typing import Any

from biped_gaits.solve.result import GaitResult
from biped_gaits.study.sweeps import largest_optimal_speeds

from .sweep_figures import GAIT_LABELS

HEADLINE_SPEEDS = {1: 0.5, 2: 0.4, 3: 0.7, 4: 1.2, 5: 1.2, 6: 1.2}
"""m/s: the paper's six headline cases (``benchmarks/paper_cases.py``), one speed per gait."""
RANKED = 3
"""Binding limits shown per result."""
VIOLATIONS = "largest violations: "
"""Where a result's message that is not optimal names its most violated limits (``optimize``)."""
UNRECORDED = "not recorded (optimized before the result files recorded their binding limits)"


def _binding(result: GaitResult) -> list[dict[str, Any]] | None:
    """The recorded binding limits of ``result``, most expensive first; None where none was recorded."""
    record = result.limits.get("binding") if result.limits else None
    return None if record is None else list(record)


def limit_label(entry: dict[str, Any]) -> str:
    """``knee speed limit 4 rad/s`` (``friction coefficient μ 0.667``; a condition without a value by its name)."""
    value = "" if entry["value"] is None else f" {entry['value']:.4g}{' ' + entry['unit'] if entry['unit'] else ''}"
    return f"{entry['limit']}{value}"


def limit_worth(entry: dict[str, Any]) -> str:
    """``−1.80 % per +1 %``, or that it binds with no value to change."""
    if entry["relative"] is None:
        return "binds, no value to change"
    return f"{entry['relative']:+.3g} % per +1 %"


def max_speed_lines(results: list[GaitResult]) -> list[str]:
    """The table of what binds at each gait's largest optimal speed, ranked (Markdown lines)."""
    lines = ["| gait | largest optimal speed (m/s) | binding limits there, ranked (cost change per +1 % of the "
             "limit) | the next speed tried: its largest violation |", "|---|---|---|---|"]
    for gait, (fastest, capped) in largest_optimal_speeds(results).items():
        binding = _binding(fastest)
        reach = f"≥ {fastest.speed:g} (capped)" if capped else f"{fastest.speed:g}"
        listed = (UNRECORDED if binding is None
                  else "; ".join(f"{limit_label(e)}: {limit_worth(e)}" for e in binding[:RANKED])
                  or "none: an unconstrained optimum")
        faster = [r for r in results if r.gait == gait and r.speed > fastest.speed]
        beyond = "–"
        if faster:
            following = min(faster, key=lambda r: r.speed)
            worst = following.message.split(VIOLATIONS)[-1].split("; ")[0] if VIOLATIONS in following.message else ""
            beyond = f"{following.speed:g}, {following.status}" + (f": {worst}" if worst else "")
        lines.append(f"| {GAIT_LABELS[gait]} | {reach} | {listed} | {beyond} |")
    return lines


def headline_cost_lines(results: list[GaitResult]) -> list[str]:
    """The table of what each binding limit costs at the headline speeds (``HEADLINE_SPEEDS``), Markdown lines."""
    lines = ["| gait | speed (m/s) | cost (N² m s) | limit | dC/d(limit) | % per +1 % | where |",
             "|---|---|---|---|---|---|---|"]
    for gait, speed in HEADLINE_SPEEDS.items():
        candidates = [r for r in results if r.gait == gait and r.optimal]
        if not candidates:
            continue
        result = min(candidates, key=lambda r: abs(r.speed - speed))
        binding = _binding(result)
        head = f"| {GAIT_LABELS[gait]} | {result.speed:g} | {result.cost:.4g} |"
        if binding is None:
            lines.append(f"{head} {UNRECORDED} | | | |")
        for entry in (binding or [])[:RANKED]:
            slope = ("–" if entry["sensitivity"] is None else
                     f"{entry['sensitivity']:+.4g} N² m s per {entry['unit'] or 'unit'}")
            where = "; ".join(entry["where"])
            lines.append(f"{head} {limit_label(entry)} | {slope} | {limit_worth(entry).split(' per')[0]} | {where} |")
    return lines
