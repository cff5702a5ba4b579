"""Two legs into one: the planar biped's leg from a humanoid's left and right legs.

The periodic gait with leg exchange moves both legs alike, so the planar biped has one leg for both. Lengths,
masses, mass centres, inertias and soles are averaged; of the limits the stricter is taken (the higher lower end,
the lower upper end, the smaller torque and speed), so that the gait holds for each leg. Every quantity that
differs by more than its tolerance is named with both values (and, for limits, the value used) for the warning.

A leg is a dict as ``reduction`` builds it: ``bodies`` (femur, tibia, foot: ``Body``), ``thigh`` and ``shank``
(m), ``sole`` (``Sole``), ``limits`` (by role: lower, upper rad, effort N m, velocity rad/s).
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ReductionError
from ..robot.planar_urdf import Body, JointLimits
from .legs import ROLES

SEGMENTS = ("femur", "tibia", "foot")
"""The leg segments, below the hip, the knee and the ankle."""
ASYMMETRY_TOLERANCE = 0.01
"""Largest relative left/right difference of a length, mass, mass centre, inertia or sole accepted silently."""
LIMIT_TOLERANCE = 1e-9
"""Largest relative left/right difference of a joint limit accepted silently."""


def _limits_text(limits: np.ndarray) -> str:
    """``-0.35..1.57 rad, 100 N m, 3.87 rad/s`` of (lower, upper, effort, velocity)."""
    return f"{limits[0]:.4g}..{limits[1]:.4g} rad, {limits[2]:.4g} N m, {limits[3]:.4g} rad/s"


def merge_limits(sides: dict[str, dict]) -> tuple[list[str], dict[str, JointLimits]]:
    """The stricter of the two legs' limits by role, and a text for each limit that differs."""
    differences, merged = [], {}
    for role in ROLES:
        left, right = sides["left"]["limits"][role], sides["right"]["limits"][role]
        used = np.array([max(left[0], right[0]), min(left[1], right[1]), min(left[2], right[2]),
                         min(left[3], right[3])])
        if max(_relative(a, b) for a, b in zip(left, right, strict=True)) > LIMIT_TOLERANCE:
            differences.append(f"{role} limits: left {_limits_text(left)}, right {_limits_text(right)}, using "
                               f"{_limits_text(used)}")
        if not used[0] < used[1]:
            raise ReductionError(f"the {role}s' ranges do not overlap (left {left[0]:.3g} to {left[1]:.3g} rad, right "
                                 f"{right[0]:.3g} to {right[1]:.3g} rad in the planar convention): fix the limits in "
                                 "the URDF, or name other joints with --joints")
        merged[role] = JointLimits(*(float(x) for x in used))
    if not merged["knee"].upper > 0.0:
        raise ReductionError(f"the knee bends the wrong way: its range {merged['knee'].lower:.3g} to "
                             f"{merged['knee'].upper:.3g} rad bends the shank forward only; a planar knee bends "
                             "with the shank swinging backward: check --forward and the knee limits in the URDF")
    return differences, merged


def _relative(a: float, b: float) -> float:
    scale = max(abs(a), abs(b))
    return 0.0 if scale == 0.0 or a == b else abs(a - b) / scale


def differences(sides: dict[str, dict]) -> list[str]:
    """A text for each length, mass, mass centre, inertia or sole that differs between the legs."""
    left, right = sides["left"], sides["right"]
    pairs: list[tuple[str, float, float, str]] = [("thigh length", left["thigh"], right["thigh"], "m"),
                                                  ("shank length", left["shank"], right["shank"], "m")]
    for segment in SEGMENTS:
        a, b = left["bodies"][segment], right["bodies"][segment]
        pairs += [(f"{segment} mass", a.mass, b.mass, "kg"), (f"{segment} inertia", a.inertia, b.inertia, "kg m²")]
    for what in ("toe_x", "heel_x", "height"):
        pairs.append((f"sole {what}", getattr(left["sole"], what), getattr(right["sole"], what), "m"))
    texts = [f"{what}: left {a:.4g} {unit}, right {b:.4g} {unit}" for what, a, b, unit in pairs
             if _relative(a, b) > ASYMMETRY_TOLERANCE]
    for segment in SEGMENTS:
        a, b = left["bodies"][segment], right["bodies"][segment]
        scale = max(left["thigh"], right["thigh"])
        if math.hypot(a.com_x - b.com_x, a.com_z - b.com_z) > ASYMMETRY_TOLERANCE * scale:
            texts.append(f"{segment} mass centre: left ({a.com_x:.4g}, {a.com_z:.4g}) m, right ({b.com_x:.4g}, "
                         f"{b.com_z:.4g}) m")
    return texts


def mean_body(a: Body, b: Body) -> Body:
    """The mean of two segments' masses, mass centres and inertias."""
    return Body(*(0.5 * (x + y) for x, y in zip((a.mass, a.com_x, a.com_z, a.inertia),
                                                  (b.mass, b.com_x, b.com_z, b.inertia), strict=True)))
