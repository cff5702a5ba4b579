"""A one-page Markdown report of a sweep.

Figures, the best gait per speed band, the maximum speed per gait, what stops it and what each limit costs
(``limit_tables``), and what the toe-rotation sub-phase buys (gait 4 against 1, 5 against 2, 6 against 3).
"""

from __future__ import annotations

from pathlib import Path

from biped_gaits.files import write_atomically
from biped_gaits.solve.result import GaitResult
from biped_gaits.study.sweeps import largest_optimal_speeds

from .figures import result_figures
from .limit_tables import headline_cost_lines, max_speed_lines
from .sweep_figures import GAIT_LABELS, best_gait_per_speed, optimal_by_gait, sweep_figures

DETAIL_SPEED = 1.0
"""m/s: the report shows the stick diagram and time histories of the cheapest gait nearest this speed."""
TOE_PAIRS = ((1, 4), (2, 5), (3, 6))
"""(without, with) the toe rotation, the other sub-phases equal."""
VANISHING_TOE_ROTATION = 0.005
"""s: a toe rotation this short is the optimizer shrinking it away (``gaits.INITIAL_RATE_BOUNDS``)."""


def speed_bands(results: list[GaitResult]) -> list[tuple[float, float, int]]:
    """Contiguous speed ranges (from, to, gait) over which the same gait is the cheapest."""
    bands: list[tuple[float, float, int]] = []
    for speed, result in best_gait_per_speed(results).items():
        if bands and bands[-1][2] == result.gait:
            bands[-1] = (bands[-1][0], speed, result.gait)
        else:
            bands.append((speed, speed, result.gait))
    return bands


def toe_rotation_gains(results: list[GaitResult]) -> list[dict[str, str]]:
    """Per pair of gaits: cost ratios, extra maximum speed, and where the toe rotation vanishes.

    The cost ratio is taken at the speeds both gaits solved; the toe rotation vanishes where it lasts less than
    ``VANISHING_TOE_ROTATION``.
    """
    table = optimal_by_gait(results)
    largest = largest_optimal_speeds(results)
    rows = []
    for without, with_toe in TOE_PAIRS:
        if without not in table or with_toe not in table:
            continue
        plain = {r.speed: r.cost for r in table[without]}
        toe = {r.speed: r.cost for r in table[with_toe]}
        common = sorted(set(plain) & set(toe))
        ratios = [toe[s] / plain[s] for s in common]
        rows.append({
            "pair": f"{with_toe} vs {without}",
            "speeds": f"{common[0]:g}–{common[-1]:g}" if common else "none",
            "ratio": f"{min(ratios):.2f} to {max(ratios):.2f}" if ratios else "–",
            "fastest": f"{common[-1]:g}: {ratios[-1]:.2f}" if ratios else "–",
            "extra_speed": _extra_speed(largest, without, with_toe),
            "vanishing": ", ".join(f"{r.speed:g}" for r in table[with_toe] if _toe_duration(r) < VANISHING_TOE_ROTATION)
            or "none",
        })
    return rows


def _extra_speed(largest: dict[int, tuple[GaitResult, bool]], without: int, with_toe: int) -> str:
    """The largest speed of ``with_toe`` minus that of ``without``, m/s, a bound where one of them is capped."""
    (plain, plain_capped), (toe, toe_capped) = largest[without], largest[with_toe]
    difference = f"{toe.speed - plain.speed:+.2f}"
    if plain_capped and toe_capped:
        return "unknown: both capped"
    if toe_capped:
        return f"≥ {difference} ({with_toe} capped)"
    return f"≤ {difference} ({without} capped)" if plain_capped else difference


def _toe_duration(result: GaitResult) -> float:
    """Duration of the toe rotation of a result, s."""
    return sum(p["duration"] for p in result.phases if p["kind"] == "toe_rotation")


def write_report(results: list[GaitResult], directory: str | Path) -> Path:
    """Write ``REPORT.md`` with its figures into ``directory``; return the report's path."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    figures = [p for p in sweep_figures(results, directory) if p.suffix == ".png"]
    name = results[0].robot["name"] if results else "no results"
    lines = [f"# {name}: optimal gaits over walking speed", ""]
    solved = sum(r.optimal for r in results)
    lines += [f"{solved} optimal of {len(results)} optimizations (robot mass {results[0].robot['mass']:.2f} kg)."
              if results else "No results.", ""]
    lines += [f"![{p.stem}]({p.name})" for p in figures] + [""]
    lines += ["## Cheapest gait per speed band", "", "| speeds (m/s) | gait | cost range (N² m s) |", "|---|---|---|"]
    best = best_gait_per_speed(results)
    for start, stop, gait in speed_bands(results):
        costs = [r.cost for s, r in best.items() if start <= s <= stop]
        lines.append(f"| {start:g}–{stop:g} | {GAIT_LABELS[gait]} | {min(costs):.4g}–{max(costs):.4g} |")
    lines += ["", "## Maximum speed per gait", "", "Capped: the sweep tried no faster speed with that gait (its range "
              "ended there), so the gait may go faster.", "",
              "| gait | largest optimal speed (m/s) | cost there (N² m s) |", "|---|---|---|"]
    for gait, (fastest, capped) in largest_optimal_speeds(results).items():
        reach = f"≥ {fastest.speed:g} (capped)" if capped else f"{fastest.speed:g}"
        lines.append(f"| {GAIT_LABELS[gait]} | {reach} | {fastest.cost:.4g} |")
    lines += ["", "## What stops each gait's largest speed", "",
              "The limits that bind at each gait's fastest optimum, ranked by what 1 % more of each would change the "
              "cost (`biped-gaits explain`: the sensitivities from the multipliers at the optimum).", "",
              *max_speed_lines(results)]
    lines += ["", "## What each limit costs at the headline speeds", "",
              "The derivative of the cost with respect to each binding limit, in the limit's own units and in % of the "
              "cost per +1 % of the limit (negative: raising the limit makes the gait cheaper).", "",
              *headline_cost_lines(results)]
    lines += ["", "## What the toe rotation buys", "",
              "| gaits | common speeds (m/s) | cost ratio with/without | at the fastest common speed | extra max speed "
              f"(m/s) | speeds where the toe rotation vanishes (< {VANISHING_TOE_ROTATION * 1e3:g} ms) |",
              "|---|---|---|---|---|---|"]
    for row in toe_rotation_gains(results):
        lines.append(f"| {row['pair']} | {row['speeds']} | {row['ratio']} | {row['fastest']} | {row['extra_speed']} "
                     f"| {row['vanishing']} |")
    if best:
        speed = min(best, key=lambda s: abs(s - DETAIL_SPEED))
        detail = best[speed]
        phases = " + ".join(f"{p['kind'].replace('_', ' ')} {p['duration']:.3f} s" for p in detail.phases)
        lines += ["", f"## The cheapest gait at {speed:g} m/s: {GAIT_LABELS[detail.gait]}", "",
                  f"Cost {detail.cost:.4g} N² m s, step {detail.step_length:.3f} m, half step {detail.duration:.3f} s "
                  f"({phases}).", ""]
        lines += [f"![{p.stem}]({p.name})" for p in result_figures(detail, directory) if p.suffix == ".png"]
    return write_atomically(directory / "REPORT.md", "\n".join(lines) + "\n")
