"""Figures of a sweep: cost against speed, the best gait per speed, the largest speed per gait.

The cost-speed curves are the paper's figures 4, 17 and 18.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.figure import Figure
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

from biped_gaits.solve.result import GaitResult
from biped_gaits.study.sweeps import largest_optimal_speeds

from .figures import outside_legend, save_figure

COST_LABEL = "cost (torque² per metre), N² m s"
"""The cost axis: the paper's criterion (32) in words."""
GAIT_LABELS = {1: "1 flat, impact", 2: "2 flat, impactless", 3: "3 flat, double support",
               4: "4 toe, impact", 5: "5 toe, impactless", 6: "6 toe, double support"}
GAIT_STYLES = {1: ("tab:blue", "-"), 2: ("tab:orange", "-"), 3: ("tab:green", "-"),
               4: ("tab:purple", "--"), 5: ("tab:brown", "--"), 6: ("tab:cyan", "--")}
"""Colour and line style of each gait: six colours; the toe-rotation gaits dashed."""
GAIT_MARKERS = {1: "o", 2: "s", 3: "^", 4: "D", 5: "v", 6: "P"}
"""Marker of each gait: a gait is told by its colour and its marker, not by the line style alone."""


def optimal_by_gait(results: list[GaitResult]) -> dict[int, list[GaitResult]]:
    """The optimal results of each gait, by increasing speed."""
    table: dict[int, list[GaitResult]] = {}
    for result in sorted(results, key=lambda r: (r.gait, r.speed)):
        if result.optimal:
            table.setdefault(result.gait, []).append(result)
    return table


def best_gait_per_speed(results: list[GaitResult]) -> dict[float, GaitResult]:
    """The cheapest optimal result at each speed that more than one gait was solved at.

    A speed only one gait was tried at (a bisection towards its largest speed) says nothing about the others.
    """
    attempts: dict[float, set[int]] = {}
    for result in results:
        attempts.setdefault(result.speed, set()).add(result.gait)
    compared = len({r.gait for r in results}) <= 1
    best: dict[float, GaitResult] = {}
    for result in results:
        shared = compared or len(attempts[result.speed]) > 1
        if result.optimal and shared and (result.speed not in best or result.cost < best[result.speed].cost):
            best[result.speed] = result
    return dict(sorted(best.items()))


def cost_against_speed(results: list[GaitResult], path: Path) -> list[Path]:
    """Draw ``cost_speed_figure`` into ``path`` (PNG and SVG); return the files."""
    return save_figure(cost_speed_figure(results), path)


def cost_speed_figure(results: list[GaitResult]) -> Figure:
    """The cost of every optimal gait against the walking speed, one line a gait (colour and marker).

    The cost is the paper's criterion (32), the integral of the squared torques over a half step per metre walked;
    the log axis is labelled in plain numbers (200, 500, 1000), not powers of ten.
    """
    figure, axes = plt.subplots(figsize=(9, 5))
    for gait, rows in optimal_by_gait(results).items():
        color, style = GAIT_STYLES[gait]
        axes.plot([r.speed for r in rows], [r.cost for r in rows], style, marker=GAIT_MARKERS[gait], ms=5,
                  color=color, label=GAIT_LABELS[gait])
    axes.set_xlabel("walking speed (m/s)")
    axes.set_ylabel(COST_LABEL)
    axes.set_yscale("log")
    axes.yaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
    axes.yaxis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:g}"))
    axes.yaxis.set_minor_formatter(NullFormatter())
    axes.grid(True, which="both", alpha=0.3)
    outside_legend(axes)
    axes.set_title(f"{_robot_name(results)}: cost of the optimal gaits")
    figure.tight_layout()
    return figure


def best_gait(results: list[GaitResult], path: Path) -> list[Path]:
    """Which gait is cheapest at each speed."""
    best = best_gait_per_speed(results)
    figure, axes = plt.subplots(figsize=(8, 2.8))
    for gait in sorted({r.gait for r in best.values()}):
        speeds = [speed for speed, r in best.items() if r.gait == gait]
        axes.scatter(speeds, [gait] * len(speeds), color=GAIT_STYLES[gait][0], marker=GAIT_MARKERS[gait])
    swept = sorted({r.gait for r in results})  # only the gaits of the sweep, each on its own row
    axes.set_yticks(swept, [GAIT_LABELS[g] for g in swept], fontsize=8)
    axes.set_ylim(min(swept, default=1) - 0.5, max(swept, default=1) + 0.5)
    axes.set_xlabel("walking speed (m/s)")
    axes.set_title(f"{_robot_name(results)}: the cheapest gait at each speed")
    axes.grid(True, alpha=0.3)
    return save_figure(figure, path)


def maximum_speed(results: list[GaitResult], path: Path) -> list[Path]:
    """The largest speed at which each gait ended optimal.

    Hatched and marked where it is capped: the sweep tried no faster speed with that gait, which may go faster.
    """
    largest = largest_optimal_speeds(results)
    figure, axes = plt.subplots(figsize=(8, 3.5))
    gaits = sorted(largest)
    bars = axes.barh([GAIT_LABELS[g] for g in gaits], [largest[g][0].speed for g in gaits],
                     color=[GAIT_STYLES[g][0] for g in gaits])
    for bar, gait in zip(bars, gaits, strict=True):
        if largest[gait][1]:
            bar.set_hatch("//")
            middle = (bar.get_width(), bar.get_y() + bar.get_height() / 2)
            axes.annotate(" capped: the sweep's range ended here", middle, va="center", fontsize=8)
    axes.set_xlabel("largest optimal walking speed (m/s)")
    axes.set_title(f"{_robot_name(results)}: how fast each gait goes")
    return save_figure(figure, path)


def _robot_name(results: list[GaitResult]) -> str:
    return results[0].robot["name"] if results else "no results"


def sweep_figures(results: list[GaitResult], directory: str | Path) -> list[Path]:
    """Every sweep figure into ``directory`` (PNG and SVG); return the files written."""
    directory = Path(directory)
    name = _robot_name(results)
    return (cost_against_speed(results, directory / f"{name}_cost_speed")
            + best_gait(results, directory / f"{name}_best_gait")
            + maximum_speed(results, directory / f"{name}_max_speed"))
