"""One gait result as the explorer page carries it: a few dozen samples, its stick figure, histories and limits.

A result file holds 50 to 200 samples a phase of every array (DESIGN.md section 4); the page needs far fewer to
draw a half step, and it carries every optimal result of a study. ``digest`` keeps ``SAMPLES`` samples a half
step (spread over the phases by their durations, each phase's first and last kept, so that an impact's jump
stays a jump), computes the points of the stick figure from the joint positions with Pinocchio, and stores each
series as integers and one scale (``quantized``): about 0.1 % of the series' largest value, far finer than a
screen pixel.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.colors import to_hex

from biped_gaits import Biped
from biped_gaits.solve.result import GaitResult

from .figures import FLAT_TOLERANCE, FOOT_COLORS, PHASE_NAMES, joint_roles, phase_colors, side_of_body, stick
from .limit_tables import limit_label, limit_worth

SAMPLES = 40
"""Samples a half step the page keeps, spread over the phases by their durations."""
PHASE_SAMPLES = 5
"""Fewest samples a phase keeps, however short."""
LEVELS = 1000
"""A series is stored as integers times its scale, its largest magnitude / ``LEVELS`` to 3 digits: about ±LEVELS."""
STICK_UNIT = 1e-3
"""The stick figure's points are stored in mm."""
SIDES = ("left", "right")


def quantized(values: Any) -> dict[str, Any]:
    """``values`` (any shape, NaN for a gap) as ``{"scale": s, "values": nested ints or None}``; value = int × s."""
    array = np.asarray(values, dtype=float)
    finite = np.isfinite(array)
    largest = float(np.max(np.abs(array[finite]))) if finite.any() else 0.0
    scale = float(f"{largest / LEVELS:.3g}") if largest > 0.0 else 1.0
    levels = np.rint(np.where(finite, array, 0.0) / scale).astype(int).astype(object)
    levels[~finite] = None
    return {"scale": scale, "values": levels.tolist()}


def sample_indices(phases: list[dict[str, Any]], total: int = SAMPLES) -> list[np.ndarray]:
    """Per phase, the indices of its samples to keep: ``total`` a half step in proportion to the durations."""
    duration = sum(float(p["t"][-1]) - float(p["t"][0]) for p in phases) or 1.0
    out = []
    for phase in phases:
        share = (float(phase["t"][-1]) - float(phase["t"][0])) / duration
        count = min(len(phase["t"]), max(PHASE_SAMPLES, round(total * share)))
        out.append(np.unique(np.linspace(0, len(phase["t"]) - 1, count).round().astype(int)))
    return out


def binding_rows(result: GaitResult) -> list[dict[str, Any]] | None:
    """The binding limits as ``explain`` lists them (limit, joints, dC/d(limit), % per +1 %, where), or None.

    None: the result file records none (optimized before the files recorded their binding limits).
    """
    record = result.limits.get("binding") if result.limits else None
    if record is None:
        return None
    return [{"limit": limit_label(entry), "joints": ", ".join(entry.get("joints") or []) or "–",
             "sensitivity": "–" if entry["sensitivity"] is None else
             f"{entry['sensitivity']:+.4g} N² m s per {entry['unit'] or 'unit'}",
             "worth": limit_worth(entry), "where": "; ".join(entry["where"])} for entry in record]


def digest(result: GaitResult, robot: Biped) -> dict[str, Any]:
    """What the page shows of one result's gait: samples, stick figure, histories, phases, binding limits.

    Keys: ``t`` (s, to 0.1 ms), ``stick`` (``figures.STICK_POINTS`` per sample, in integer mm), ``tau`` (N m) and
    ``speed`` (rad/s), per joint in ``joint_names`` order; per foot (``left``, ``right``): ``force`` (fx, fz, N) and
    ``cop`` (x of its centre of pressure, m; NaN off the ground), ``sole`` (heel and toe x while the foot is flat,
    m), all ``quantized``; ``joints`` (name, side, role); ``phases`` (kind, name, start, end s, colour); ``limits``
    (``binding_rows``) and ``min_normal_force`` (N).
    """
    keep = sample_indices(result.phases)
    t, q, tau, v = [], [], [], []
    force: dict[str, list[np.ndarray]] = {side: [] for side in SIDES}
    cop: dict[str, list[np.ndarray]] = {side: [] for side in SIDES}
    for phase, rows in zip(result.phases, keep, strict=True):
        t.append(np.asarray(phase["t"], dtype=float)[rows])
        q.append(np.asarray(phase["q"], dtype=float)[rows])
        tau.append(np.asarray(phase["tau"], dtype=float)[rows])
        v.append(np.asarray(phase["v"], dtype=float)[rows, 3:])
        held = {side_of_body(robot, c["body"]): c for c in phase["contacts"]}
        for side in SIDES:
            contact = held.get(side)
            nothing = np.full((len(rows), 2), np.nan)
            force[side].append(nothing if contact is None else np.asarray(contact["force"], dtype=float)[rows])
            cop[side].append(nothing[:, 0] if contact is None else np.asarray(contact["point"], dtype=float)[rows, 0])
    configurations = np.concatenate(q)
    points = stick(robot, configurations)
    sole = {}
    for side, (heel, toe) in zip(SIDES, ((4, 5), (8, 9)), strict=True):
        flat = (np.abs(points[:, heel, 1]) < FLAT_TOLERANCE) & (np.abs(points[:, toe, 1]) < FLAT_TOLERANCE)
        sole[side] = np.where(flat[:, None], points[:, [heel, toe], 0], np.nan)
    colours = [to_hex(c) for c in phase_colors(len(result.phases))]
    roles = joint_roles(robot)
    return {
        "t": [round(float(x), 4) for x in np.concatenate(t)],
        "stick": np.rint(points / STICK_UNIT).astype(int).reshape(len(points), -1).tolist(),
        "tau": quantized(np.concatenate(tau).T), "speed": quantized(np.concatenate(v).T),
        "feet": {side: {"force": quantized(np.concatenate(force[side]).T), "cop": quantized(np.concatenate(cop[side])),
                        "sole": quantized(sole[side].T), "color": to_hex(FOOT_COLORS[side])} for side in SIDES},
        "joints": [{"name": name, "side": roles[name][0], "role": roles[name][1]}
                   for name in result.robot["joint_names"]],
        "phases": [{"kind": p["kind"], "name": PHASE_NAMES.get(p["kind"], p["kind"]), "start": float(p["t"][0]),
                    "end": float(p["t"][-1]), "color": colour}
                   for p, colour in zip(result.phases, colours, strict=True)],
        "limits": binding_rows(result),
        "min_normal_force": result.options.get("min_normal_force"),
    }
