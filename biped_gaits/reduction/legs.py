"""Finding a humanoid's legs, their hip, knee and ankle pitch joints, and the direction it faces.

Everything is read from the Pinocchio model at the posture, in the root link's frame (z up is assumed):

* **Legs**: the two lowest joints that are not on one chain (the feet); each leg is the chain of joints from
  just below their common ancestor (the pelvis) down to its foot. ``--legs`` names the feet instead.
* **Sideways and forward axes**: the root axis (x or y) along which the feet lie apart is the lateral one; the
  forward axis is the other, its sign chosen by ``facing``.
* **Pitch joints**: the first three one-degree revolute joints of a leg whose axis lies within
  ``PITCH_TOLERANCE`` of the lateral axis, from the top: hip, knee, ankle. ``--joints`` names them instead.
* **Facing** (the sign of the forward axis): the planar convention bends a knee positively with the shank
  swinging backward, and a foot reaches farther ahead of the ankle than behind it. Each gives a cue in
  −1..1 (``knee_cue``, ``foot_cue``); the knee decides, the foot where the knees do not, and a cue against the
  decision is an error that says which option fixes it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..errors import ReductionError

ROLES = ("hip", "knee", "ankle")
PITCH_TOLERANCE = math.radians(1.0)
"""Largest angle between a joint's axis and the lateral axis for a pitch joint, rad."""
DECISIVE = 0.1
"""Smallest cue (dimensionless, −1..1) that tells forward from backward."""
AXES = {"+x": np.array([1.0, 0.0, 0.0]), "-x": np.array([-1.0, 0.0, 0.0]),
        "+y": np.array([0.0, 1.0, 0.0]), "-y": np.array([0.0, -1.0, 0.0])}
"""The forward directions ``--forward`` accepts, in the root link's frame."""


@dataclass(frozen=True)
class Leg:
    """One leg of the source model.

    Attributes:
        chain: Pinocchio joint ids from the leg's top down to its foot.
        kept: the hip, knee and ankle pitch joints (ids), by role.
    """

    chain: list[int]
    kept: dict[str, int]


def joint_id(model: pin.Model, name: str, option: str) -> int:
    """The id of a joint, or of the joint that carries a link or frame, named ``name``.

    Raises:
        ReductionError: no such joint or link (the message lists the moving joints).
    """
    if model.existJointName(name):
        return int(model.getJointId(name))
    if model.existFrame(name):
        return int(model.frames[model.getFrameId(name)].parentJoint)
    joints = ", ".join(n for n in list(model.names)[2:])
    raise ReductionError(f"{option}: no joint or link '{name}' in the URDF; its moving joints are {joints}")


FOOT_HEIGHTS = 0.05
"""m: joints at the posture within this of the lowest one, on chains of their own, are feet (``lowest_joints``)."""


def lowest_joints(model: pin.Model, data: pin.Data) -> tuple[int, int]:
    """The two lowest joints at the posture that are not on one chain (the feet).

    Raises:
        ReductionError: one leg only, or more than two (a quadruped: every foot within ``FOOT_HEIGHTS`` of the
            lowest, on chains of their own), naming them: the robot is not a biped.
    """
    order = sorted(range(2, model.njoints), key=lambda j: data.oMi[j].translation[2])
    feet = [order[0]]
    for joint in order[1:]:
        if all(joint not in model.supports[foot] and foot not in model.supports[joint] for foot in feet):
            if len(feet) >= 2 and data.oMi[joint].translation[2] > data.oMi[feet[0]].translation[2] + FOOT_HEIGHTS:
                break
            feet.append(joint)
    if len(feet) > 2:
        raise ReductionError(f"this robot is not a biped: {len(feet)} legs reach the ground at its posture (their "
                             f"lowest joints: {', '.join(model.names[f] for f in feet)}); reduce turns a humanoid "
                             "into a sagittal biped (--legs LEFT_FOOT,RIGHT_FOOT picks two legs anyway)")
    if len(feet) == 2:
        return feet[0], feet[1]
    raise ReductionError("found one leg only: every joint is on one chain; a humanoid has two legs (give the feet "
                         "with --legs LEFT_FOOT,RIGHT_FOOT)")


def leg_chains(model: pin.Model, ends: tuple[int, int]) -> tuple[list[int], list[int]]:
    """The joints of each leg: below the feet's common ancestor, down to each foot.

    Raises:
        ReductionError: one foot is above the other on one chain.
    """
    paths = [list(model.supports[end]) for end in ends]
    common = 0
    while common < min(map(len, paths)) and paths[0][common] == paths[1][common]:
        common += 1
    chains = (paths[0][common:], paths[1][common:])
    if not all(chains):
        names = [model.names[end] for end in ends]
        raise ReductionError(f"the feet {names[0]} and {names[1]} are on one chain: give two feet on different "
                             "legs with --legs LEFT_FOOT,RIGHT_FOOT")
    return chains


def world_axis(model: pin.Model, data: pin.Data, joint: int) -> np.ndarray | None:
    """The rotation axis of a one-degree revolute joint in the root frame (after ``computeJointJacobians``).

    None for any other joint (a prismatic joint's angular column is zero).
    """
    if model.joints[joint].nv != 1:
        return None
    column = pin.getJointJacobian(model, data, joint, pin.ReferenceFrame.WORLD)[3:, model.joints[joint].idx_v]
    norm = float(np.linalg.norm(column))
    return column / norm if norm > 0.0 else None


def lateral_axis(data: pin.Data, ends: tuple[int, int]) -> str:
    """``x`` or ``y``: the root axis along which the two feet lie apart."""
    apart = data.oMi[ends[0]].translation - data.oMi[ends[1]].translation
    return "x" if abs(apart[0]) > abs(apart[1]) else "y"


def is_pitch(model: pin.Model, data: pin.Data, joint: int, lateral: np.ndarray) -> bool:
    """Whether a joint is revolute about ``lateral`` (± ``PITCH_TOLERANCE``)."""
    axis = world_axis(model, data, joint)
    return axis is not None and abs(float(axis @ lateral)) >= math.cos(PITCH_TOLERANCE)


def pitch_joints(model: pin.Model, data: pin.Data, chain: list[int], lateral: np.ndarray) -> dict[str, int]:
    """The first three joints of ``chain`` that turn about ``lateral`` (± ``PITCH_TOLERANCE``), by role.

    Raises:
        ReductionError: fewer than three such joints (the message lists the leg's joints and axes).
    """
    found = [joint for joint in chain if is_pitch(model, data, joint, lateral)]
    if len(found) < 3:
        described = ", ".join(f"{model.names[j]} {_axis_text(world_axis(model, data, j))}" for j in chain)
        raise ReductionError(f"the leg {model.names[chain[0]]} → {model.names[chain[-1]]} has {len(found)} pitch "
                             f"joint(s) about the lateral {_axis_text(lateral)} (its joints: {described}); "
                             "name the hip, knee and ankle with --joints")
    return dict(zip(ROLES, found[:3], strict=True))


def _axis_text(axis: np.ndarray | None) -> str:
    return "(not revolute)" if axis is None else "axis (" + " ".join(f"{v:.3g}" for v in axis) + ")"


def planar_range(model: pin.Model, joint: int, sign: float) -> tuple[float, float]:
    """A joint's position range (rad) in the planar convention: times ``sign`` (±1), in increasing order."""
    q = model.joints[joint].idx_q
    ends = sorted((sign * float(model.lowerPositionLimit[q]), sign * float(model.upperPositionLimit[q])))
    return ends[0], ends[1]


def knee_cue(model: pin.Model, data: pin.Data, knees: list[int], lateral: np.ndarray) -> float:
    """How much the knees bend positively about ``lateral`` (−1..1): the mean of ``(lower + upper) / (upper − lower)``.

    With ``lateral = z × forward``, a positive angle swings the shank backward: a cue near 1 says that ``forward``
    is the robot's forward.
    """
    cues = []
    for knee in knees:
        axis = world_axis(model, data, knee)
        assert axis is not None  # a pitch joint
        lower, upper = planar_range(model, knee, float(np.sign(axis @ lateral)))
        finite = math.isfinite(lower) and math.isfinite(upper) and upper > lower
        cues.append((lower + upper) / (upper - lower) if finite else 0.0)
    return float(np.mean(cues))


def foot_cue(toe_x: float, heel_x: float) -> float:
    """How much farther a foot reaches ahead of the ankle than behind it (−1..1), from its toe and heel x (m)."""
    ahead, behind = max(toe_x, 0.0), max(-heel_x, 0.0)
    return (ahead - behind) / (ahead + behind) if ahead + behind > 0.0 else 0.0


def facing(knee: float, foot: float | None, axis: str, given: str | None) -> tuple[float, str]:
    """The sign (±1) of the forward axis ``+axis`` and why, from the knee and foot cues along ``+axis``.

    Args:
        knee: the knee cue along ``+axis`` (``knee_cue``).
        foot: the foot cue along ``+axis`` (``foot_cue``); None when the sole is given, not read from geometry.
        axis: ``x`` or ``y``.
        given: ``--forward`` (``+x``, ``-x``, ...) or None to decide.

    Raises:
        ReductionError: a knee that bends forward, or a toe behind the heel, along the chosen direction, or no cue.
    """
    foot_value = 0.0 if foot is None else foot
    if given is not None:
        sign = 1.0 if given.startswith("+") else -1.0
        other = f"{'-' if sign > 0 else '+'}{axis}"
        if knee * sign < -DECISIVE:
            raise ReductionError(f"--forward {given}: the knees bend the wrong way (their range bends the shank "
                                 f"forward, cue {knee * sign:+.2f}); a planar knee bends with the shank swinging "
                                 f"backward: the robot faces {other}, give --forward {other}")
        if foot_value * sign < -DECISIVE:
            raise ReductionError(f"--forward {given} points backward: the toe would be behind the heel (the foot "
                                 f"reaches farther behind the ankle than ahead, cue {foot_value * sign:+.2f}); give "
                                 f"--forward {other}, or the sole with --sole")
        return sign, f"{given} of the root link, as given"
    if abs(knee) >= DECISIVE:
        sign = float(np.sign(knee))
        if foot_value * sign < -DECISIVE:
            raise ReductionError(
                f"the knee bends the wrong way: along {'+' if sign > 0 else '-'}{axis} of the root the knees bend "
                f"backward (cue {abs(knee):.2f}) but the feet point the other way (toe behind the heel, cue "
                f"{foot_value * sign:+.2f}); check the knee limits in the URDF, or give --forward and --sole")
        why = "the knees bend with the shank swinging backward"
    elif abs(foot_value) >= DECISIVE:
        sign = float(np.sign(foot_value))
        why = "the feet reach farther ahead of the ankle than behind"
    else:
        raise ReductionError(f"cannot tell forward from backward: the knees' range is symmetric (cue {knee:+.2f}) "
                             f"and the feet reach as far ahead as behind (cue {foot_value:+.2f}); give --forward "
                             f"+{axis} or -{axis}")
    name = f"{'+' if sign > 0 else '-'}{axis}"
    backward = f" (the root's +{axis} points backward)" if sign < 0 else ""
    return sign, f"{name} of the root link{backward}: {why}"
