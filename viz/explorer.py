"""The study explorer: one self-contained HTML page of one or several sweeps, each point of its chart a gait.

``explorer_page`` makes the page, ``write_explorer`` reads sweep folders and writes it (``biped-gaits report
SWEEP_DIR ... --html FILE``). The page shows each robot's cost against speed (log cost, one curve a gait in the
colours and markers of ``sweep_figures``, points that are not optimal hollow and grey, the cheapest gait's band
under the chart, each gait's largest optimal speed starred), a view stacking the robots' bands, and, on a click,
that gait beside the chart: its stick figure walking on a canvas, its time histories against their limits, its
binding limits, and the ``biped-gaits play`` command of its file; a second point overlays its gait. The URL
fragment ``#robot=table3&gait=4&speed=1.2&compare=6@1.2`` opens a view and follows every click.

The charts are Plotly's, plotly.js's official basic bundle (scatter and bar traces, 1.2 MB, ``vendor/``) embedded
whole, rather than Bokeh's standalone output: Plotly's JavaScript API builds each gait's figures in the browser, on
a click, from the compact samples the page carries (``gait_digest``), where Bokeh would need a document made in
Python for every figure of every point (or its far less documented BokehJS API); hover templates, log axes, hollow
markers and legend groups are built in; the one script opens from ``file://`` with nothing else. The full
plotly.js of the ``plotly`` Python package (4.8 MB) took Chromium three times as long to start (3 s against 1 s on
a loaded 2-core machine) for trace types the page never draws. ``benchmarks/explorer_page.py`` measures the page's
size and its time to the first chart. The page's own script and style are ``explorer.js`` and ``explorer.css``
beside this module.
"""

from __future__ import annotations

import html
import json
import os
import shlex
from collections.abc import Iterable, Mapping, Sequence
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.colors import to_hex

from biped_gaits.errors import BipedGaitsError, InvalidInput
from biped_gaits.files import speed_label, write_atomically
from biped_gaits.solve.result import GaitResult
from biped_gaits.study.store import Store
from biped_gaits.study.sweeps import largest_optimal_speeds

from .figures import joint_roles
from .gait_digest import digest
from .report import speed_bands
from .sweep_figures import COST_LABEL, GAIT_LABELS, GAIT_MARKERS, GAIT_STYLES

SYMBOLS = {"o": "circle", "s": "square", "^": "triangle-up", "D": "diamond", "v": "triangle-down", "P": "cross"}
"""Plotly's name of each matplotlib marker of ``GAIT_MARKERS``."""
DASHES = {"-": "solid", "--": "dash"}
"""Plotly's name of each matplotlib line style of ``GAIT_STYLES``."""
ASSETS = ("explorer.css", "vendor/plotly-basic.min.js", "explorer.js")
"""The page's style, plotly.js and its own script, package files of ``biped_gaits.viz``."""
MESSAGE = 200
"""Characters of a result's message the page shows (its first clause)."""


def _gaits() -> dict[str, dict[str, str]]:
    """Label, colour, dash and marker of each gait, for the page."""
    return {str(g): {"label": GAIT_LABELS[g], "color": to_hex(GAIT_STYLES[g][0]), "dash": DASHES[GAIT_STYLES[g][1]],
                     "symbol": SYMBOLS[GAIT_MARKERS[g]]} for g in GAIT_LABELS}


def read_sweeps(folders: Iterable[str | Path]) -> tuple[dict[Path, GaitResult], list[str]]:
    """The result files of sweep folders that load, and one line for each folder or file left out."""
    results: dict[Path, GaitResult] = {}
    notes = []
    for folder in map(Path, folders):
        if not folder.is_dir():
            notes.append(f"'{folder}' left out: it is not a folder")
            continue
        loaded, problems = Store(folder).readable()
        notes += [f"left out: {problem}" for problem in problems]
        if not loaded and not problems:
            notes.append(f"'{folder}' left out: it holds no result files (gait*_*.json; biped-gaits sweep --out "
                         "writes them)")
        results |= loaded
    return results, notes


def _limit_lines(limits: Mapping[str, float], roles: Mapping[str, str], unit: str) -> list[dict[str, Any]]:
    """± lines of the joint limits, one per value, labelled with the roles it bounds (as ``figures`` draws them)."""
    by_value: dict[float, list[str]] = {}
    for name, value in limits.items():
        if roles.get(name, name) not in by_value.setdefault(value, []):
            by_value[value].append(roles.get(name, name))
    return [{"value": value, "label": f"{'/'.join(bounded)} ±{value:g} {unit}"} for value, bounded in by_value.items()]


def _bands(results: list[GaitResult]) -> list[dict[str, Any]]:
    """The cheapest gait's bands, each stretched halfway to its neighbours' speeds (and as far at the ends)."""
    bands = speed_bands(results)
    speeds = sorted({r.speed for r in results})
    half = float(np.median(np.diff(speeds))) / 2 if len(speeds) > 1 else 0.05
    out = []
    for i, (start, stop, gait) in enumerate(bands):
        low = (bands[i - 1][1] + start) / 2 if i else start - half
        high = (stop + bands[i + 1][0]) / 2 if i + 1 < len(bands) else stop + half
        out.append({"gait": gait, "from": start, "to": stop, "low": low, "high": high})
    return out


def _key(result: GaitResult) -> str:
    """A point's name on the page, ``GAIT@SPEED`` (``4@1.2``), unique in a sweep folder."""
    return f"{result.gait}@{speed_label(result.speed)}"


def _finite(value: float) -> float | None:
    """``value``, or None (no point, an empty cell) where it is not a finite number."""
    return float(value) if np.isfinite(value) else None


def _point(result: GaitResult, path: Path, base: Path) -> dict[str, Any]:
    """One point of the chart: what its hover and its panel's header say; its file relative to ``base``."""
    file = os.path.relpath(path.resolve(), base.resolve())
    return {"key": _key(result), "gait": result.gait, "speed": result.speed, "status": result.status,
            "message": result.message.split("; ")[0][:MESSAGE],
            "cost": _finite(result.cost) if result.cost > 0 else None,
            "step": _finite(result.step_length), "duration": _finite(result.duration),
            "play": shlex.join(["biped-gaits", "play", file])}


def _robot(key: str, label: str, members: list[tuple[Path, GaitResult]], base: Path,
           notes: list[str]) -> dict[str, Any]:
    """The page's record of one robot's sweep: its points, bands, largest speeds, limits, its gaits' digests (JSON)."""
    results = [r for _, r in members]
    record = results[0].robot
    roles: dict[str, str] = {}
    details: dict[str, str] = {}
    robot = None
    for _, result in members:
        if not result.optimal:
            continue
        try:
            robot = robot or result.load_biped()
            # As JSON text, parsed when its point is opened: the page starts without parsing every gait.
            details[_key(result)] = json.dumps(digest(result, robot), separators=(",", ":"), allow_nan=False)
        except BipedGaitsError as error:
            notes.append(f"{label} gait {result.gait} at {result.speed:g} m/s: its motion left out ({error})")
    if robot is not None:
        roles = {name: role for name, (_, role) in joint_roles(robot).items()}
    unrecorded = sum(r.optimal and not r.limits for r in results)
    if unrecorded:
        notes.append(f"{label}: {unrecorded} optimal results carry no binding limits (optimized before the result "
                     "files recorded them): their limits tables are left out")
    largest = largest_optimal_speeds(results)
    return {"key": key, "label": label,
            "points": [_point(r, p, base) for p, r in sorted(members, key=lambda m: (m[1].gait, m[1].speed))],
            "bands": _bands(results),
            "largest": [{"gait": g, "speed": r.speed, "capped": capped} for g, (r, capped) in largest.items()],
            "torque_lines": _limit_lines(record["torque_limits"], roles, "N m"),
            "speed_lines": _limit_lines(record["velocity_limits"], roles, "rad/s"),
            "details": details}


def study_data(results: Mapping[Path, GaitResult], notes: Sequence[str] = (), base: str | Path = ".") -> dict[str, Any]:
    """What the page carries: a record per robot (``_robot``), the gaits' styles, and the lines of what is left out.

    Results are grouped by robot and folder; a robot swept in several folders is told apart by the folder's name.
    The ``play`` command of each result names its file relative to ``base`` (the page's folder).
    """
    base = Path(base)
    notes = list(notes)
    groups: dict[tuple[str, Path], list[tuple[Path, GaitResult]]] = {}
    for path, result in results.items():
        groups.setdefault((result.robot["name"], path.parent), []).append((path, result))
    names = [name for name, _ in groups]
    robots = []
    for (name, folder), members in groups.items():
        key = name if names.count(name) == 1 else f"{name}:{folder.name}"
        robots.append(_robot(key, key.replace(":", " in "), members, base, notes))
    return {"robots": robots, "gaits": _gaits(), "cost_label": COST_LABEL, "notes": notes,
            "play_folder": str(base.resolve())}


def explorer_page(results: Mapping[Path, GaitResult], notes: Sequence[str] = (), base: str | Path = ".") -> str:
    """The self-contained page of ``results`` (result files by path), ``notes`` listed as left out.

    ``base``: the folder the page's ``biped-gaits play`` commands are run from (their paths are relative to it).

    Raises:
        InvalidInput: there is no result to show.
    """
    return _page(study_data(results, notes, base))


def _page(data: dict[str, Any]) -> str:
    """The HTML of ``study_data``: its style, the data, plotly.js and the page's script, all inline."""
    if not data["robots"]:
        raise InvalidInput("nothing to show: " + ("; ".join(data["notes"]) or "no result files"))
    folder = resources.files("biped_gaits.viz")
    style, plotly, script = (folder.joinpath(name).read_text(encoding="utf-8") for name in ASSETS)
    text = json.dumps(data, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")
    title = "biped_gaits study: " + ", ".join(robot["label"] for robot in data["robots"])
    return (f'<!DOCTYPE html>\n<html lang="en">\n<head><meta charset="utf-8"><title>{html.escape(title)}</title>\n'
            f'<meta name="viewport" content="width=device-width, initial-scale=1">\n<style>{style}</style>\n</head>\n'
            f'<body>\n<script type="application/json" id="study-data">{text}</script>\n'
            f"<script>{plotly}</script>\n<script>{script}</script>\n</body>\n</html>\n")


def write_explorer(folders: Iterable[str | Path], path: str | Path) -> tuple[Path, list[str]]:
    """Write the page of the sweep folders to ``path`` (atomically); return it and the lines of what it left out.

    Raises:
        InvalidInput: no folder holds a result that loads (the message says why of each).
    """
    data = study_data(*read_sweeps(folders), base=Path(path).parent)
    return write_atomically(path, _page(data)), data["notes"]
