"""Any humanoid to a sagittal 7-link biped: ``reduce(source, directory)``, ``biped-gaits reduce SOURCE --out DIR``.

The steps, each in its own module:

* ``reduction_source``: the URDF (a path, or a robot of ``example-robot-data`` by name).
* ``reduction_legs``: the two legs, their hip, knee and ankle pitch joints, the direction the robot faces.
* ``reduction_soles``: each sole from the foot's geometry (collision first, then visual), unless ``--sole``.
* ``reduction_lumping``: every other joint locked at the posture (the URDF's zeros, or ``--posture``) and every
  link merged into the torso, a femur, a tibia or a foot.
* ``reduction_symmetry``: the two legs made one (averaged; the stricter limits; a warning where they differ).
* ``reduction_files``: ``NAME_sagittal.urdf`` and ``.toml`` written into the directory (never into the package),
  and the summary the command prints.

A kept joint's planar angle is ``offset + sign × its angle`` (rad): ``sign`` is −1 where the joint turns about
the lateral axis the other way, ``offset`` straightens a leg that is bent at the posture. The URDF has no rotor
inertia (armature 0) and no friction (μ = 2/3, the paper's).
"""

from __future__ import annotations

import math
import re
import warnings
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import replace
from pathlib import Path

import numpy as np
import pinocchio as pin

from ..errors import ReductionError, RobotDescriptionError, RobotDescriptionWarning
from ..robot.biped import DEFAULT_FRICTION, SIDES
from ..robot.planar_urdf import Body, Box, JointLimits, PlanarBiped
from .files import source_text, write_files
from .legs import (
    AXES,
    ROLES,
    Leg,
    facing,
    foot_cue,
    is_pitch,
    joint_id,
    knee_cue,
    lateral_axis,
    leg_chains,
    lowest_joints,
    pitch_joints,
    planar_range,
    world_axis,
)
from .lumping import Frame, angle, lumped, planar_body, segment_of
from .result import KeptJoint, Reduction
from .soles import Sole, shape_points, sole_from_points
from .source import Source, resolve_source
from .symmetry import SEGMENTS, differences, mean_body, merge_limits

STRAIGHT_TOLERANCE = 1e-3
"""A thigh or shank within this angle of straight down at the posture is taken as straight, rad (its joints then
keep the URDF's zero: no offsets of a few µrad from the rounding of a URDF's numbers)."""
TORSO_COLOR = "0.55 0.57 0.60 1"
UP = np.array([0.0, 0.0, 1.0])


def reduce(source: str | Path, directory: str | Path, *, name: str | None = None,
           legs: Sequence[str] | None = None, joints: Sequence[str] | None = None,
           sole: tuple[float, float, float] | None = None, forward: str | None = None,
           posture: Mapping[str, float] | None = None) -> Reduction:
    """Reduce a humanoid to a sagittal biped and write ``NAME.urdf`` and ``NAME.toml`` into ``directory``.

    Args:
        source: a URDF path or an example-robot-data robot name (``reduction_source``).
        directory: where to write (created if needed).
        name: the planar robot's name (default: the source's ``<robot name>``, lowercase, + ``_sagittal``).
        legs: the left and right feet (a link or joint at each leg's end), instead of the two lowest joints.
        joints: hip, knee and ankle of the left leg, then of the right one (source joint names).
        sole: ``(heel_x, toe_x, height)`` from the ankle, m (x forward; height the ankle's above the sole),
            instead of the foot's geometry.
        forward: the forward axis of the root link (``+x``, ``-x``, ``+y``, ``-y``), instead of finding it.
        posture: angles (rad) of source joints at which everything is locked; the others at 0.

    Raises:
        RobotDescriptionError: unreadable source; ``ReductionError`` (a subclass) when the legs, joints, forward
            direction or sole cannot be found as asked, the message naming the option that fixes it.
    """
    reduction = reduced(resolve_source(source), name=name, legs=legs, joints=joints, sole=sole, forward=forward,
                        posture=posture, command=command_line(source, directory, name, legs, joints, sole,
                                                              forward, posture))
    return replace(reduction, files=write_files(Path(directory), reduction))


def command_line(source: str | Path, directory: str | Path, name: str | None, legs: Sequence[str] | None,
                 joints: Sequence[str] | None, sole: tuple[float, float, float] | None, forward: str | None,
                 posture: Mapping[str, float] | None) -> str:
    """The ``biped-gaits reduce`` command that does what the arguments of ``reduce`` say."""
    words = ["biped-gaits reduce", str(source), "--out", str(directory)]
    words += ["--name", name] if name else []
    words += ["--legs", ",".join(legs)] if legs else []
    words += ["--joints", ",".join(joints)] if joints else []
    words += ["--sole", ":".join(f"{v:g}" for v in sole)] if sole else []
    words += ["--forward", forward] if forward else []
    words += ["--posture", *(f"{k}={v:g}" for k, v in posture.items())] if posture else []
    return " ".join(words)


def _model(path: Path, posture: Mapping[str, float]) -> tuple[pin.Model, pin.Data]:
    """The source on a free-flyer root at identity, with its kinematics and Jacobians at the posture."""
    try:
        model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    except (RuntimeError, ValueError) as error:
        raise RobotDescriptionError(f"{path}: Pinocchio cannot read it ({error})") from error
    q = pin.neutral(model)
    for joint, value in posture.items():
        if not model.existJointName(joint) or model.joints[model.getJointId(joint)].nq not in (1, 2):
            raise ReductionError(f"--posture {joint}={value:g}: no one-degree joint '{joint}' in the URDF")
        index = model.getJointId(joint)
        start = model.joints[index].idx_q
        if model.joints[index].nq == 1:
            q[start] = value
        else:  # a continuous joint: (cos, sin)
            q[start:start + 2] = (math.cos(value), math.sin(value))
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    pin.computeJointJacobians(model, data, q)
    return model, data


def _legs(model: pin.Model, data: pin.Data, legs: Sequence[str] | None,
          joints: Sequence[str] | None) -> tuple[tuple[Leg, Leg], str]:
    """The two legs (not yet told left from right) and the forward root axis (``x`` or ``y``, its sign unknown)."""
    if legs is not None and len(legs) != 2:
        raise ReductionError(f"--legs {','.join(legs)}: give two feet, LEFT,RIGHT (a link or joint at each leg's end)")
    if joints is not None and len(joints) != 6:
        raise ReductionError(f"--joints {','.join(joints)}: give six joints, the left hip, knee, ankle, then the "
                             "right hip, knee, ankle")
    if legs is not None:
        ends = (joint_id(model, legs[0], "--legs"), joint_id(model, legs[1], "--legs"))
    elif joints is not None:
        ends = (joint_id(model, joints[2], "--joints"), joint_id(model, joints[5], "--joints"))
    else:
        ends = lowest_joints(model, data)
    chains = leg_chains(model, ends)
    axis = lateral_axis(data, ends)
    lateral = AXES["+" + axis]
    found = []
    for index, chain in enumerate(chains):
        if joints is None:
            kept = pitch_joints(model, data, chain, lateral)
        else:
            kept = {role: joint_id(model, name, "--joints")
                    for role, name in zip(ROLES, joints[3 * index:3 * index + 3], strict=True)}
            for role, joint in kept.items():
                if not is_pitch(model, data, joint, lateral) or joint not in model.supports[ends[index]]:
                    raise ReductionError(f"--joints: '{model.names[joint]}' ({role}) is not a joint about the lateral "
                                         f"axis {axis} on the leg that ends at {model.names[ends[index]]}")
        found.append(Leg(chain, kept))
    return (found[0], found[1]), ("y" if axis == "x" else "x")


def _soles(model: pin.Model, data: pin.Data, root: ET.Element, path: Path, segments: list[str],
           legs: tuple[Leg, Leg], forward: np.ndarray) -> list[Sole]:
    """Each leg's sole from its foot's geometry along ``forward``; collision shapes first, then visual ones.

    Raises:
        ReductionError: a foot with no readable shape (the message asks for ``--sole``).
    """
    elements = {link.get("name", ""): link for link in root.iter("link")}
    soles = []
    for index, leg in enumerate(legs):
        foot = f"leg{index}_foot"
        links = {f.name: data.oMf[i].homogeneous for i, f in enumerate(model.frames)
                 if f.type == pin.FrameType.BODY and segments[f.parentJoint] == foot and f.name in elements}
        ankle = data.oMi[leg.kept["ankle"]].translation
        for kind in ("collision", "visual"):
            shapes = shape_points(links, elements, path, kind)
            if shapes:
                soles.append(sole_from_points(shapes, ankle, forward, kind))
                break
        else:
            raise ReductionError(
                f"the foot below {model.names[leg.kept['ankle']]} (links {', '.join(sorted(links))}) has no box, "
                "sphere, cylinder or readable mesh to take the sole from: give it with --sole HEEL_X:TOE_X:HEIGHT "
                "(m from the ankle, x forward; the ankle's height above the sole), e.g. --sole -0.05:0.15:0.08")
    return soles


def _flipped(sole: Sole) -> Sole:
    """The sole seen facing the other way."""
    return Sole(toe_x=-sole.heel_x, heel_x=-sole.toe_x, height=sole.height, width=sole.width, source=sole.source)


def _given_sole(sole: tuple[float, float, float]) -> Sole:
    heel_x, toe_x, height = sole
    if not (math.isfinite(heel_x) and math.isfinite(toe_x) and math.isfinite(height)) or not toe_x > heel_x \
            or not height > 0.0:
        raise ReductionError(f"--sole {heel_x:g}:{toe_x:g}:{height:g}: give HEEL_X:TOE_X:HEIGHT in m from the "
                             "ankle with the toe ahead of the heel and a positive height, e.g. -0.05:0.15:0.08")
    return Sole(toe_x=toe_x, heel_x=heel_x, height=height, width=0.5 * (toe_x - heel_x), source="--sole option")


def reduced(source: Source, *, name: str | None = None, legs: Sequence[str] | None = None,
            joints: Sequence[str] | None = None, sole: tuple[float, float, float] | None = None,
            forward: str | None = None, posture: Mapping[str, float] | None = None,
            command: str = "") -> Reduction:
    """The reduction of ``reduce`` without writing it (``command`` goes into the files' header)."""
    path = source.path
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as error:
        raise RobotDescriptionError(f"{path}: not well-formed XML ({error}); fix the file") from error
    posture = dict(posture or {})
    model, data = _model(path, posture)
    pair, axis = _legs(model, data, legs, joints)
    if forward is not None and forward not in AXES:
        raise ReductionError(f"--forward {forward}: give one of {', '.join(AXES)} (an axis of the root link)")
    if forward is not None and forward[1] != axis:
        raise ReductionError(f"--forward {forward}: the feet lie apart along {'y' if axis == 'x' else 'x'} of the "
                             f"root link, so forward is +{axis} or -{axis}")
    forward0 = AXES["+" + axis]
    kept = {leg.kept[role]: f"leg{index}_{segment}" for index, leg in enumerate(pair)
            for role, segment in zip(ROLES, SEGMENTS, strict=True)}
    segments = segment_of(model, kept)
    soles0 = [_given_sole(sole)] * 2 if sole else _soles(model, data, root, path, segments, pair, forward0)
    lateral0 = np.cross(UP, forward0)
    knees = knee_cue(model, data, [leg.kept["knee"] for leg in pair], lateral0)
    feet = None if sole else float(np.mean([foot_cue(s.toe_x, s.heel_x) for s in soles0]))
    sign, why = facing(knees, feet, axis, forward)
    frame = Frame(forward=sign * forward0, lateral=np.cross(UP, sign * forward0))
    soles = soles0 if sole or sign > 0 else [_flipped(s) for s in soles0]
    hips = [data.oMi[leg.kept["hip"]].translation for leg in pair]
    order = (0, 1) if hips[0] @ frame.lateral >= hips[1] @ frame.lateral else (1, 0)
    inertias = lumped(model, data, segments)
    sides = {side: _side(model, data, pair[i], inertias, (side, f"leg{i}"), frame, soles[i], posture)
             for side, i in zip(SIDES, order, strict=True)}
    limit_texts, biped_limits = merge_limits(sides)
    named = differences(sides) + limit_texts
    robot = root.get("name") or path.stem
    hip_mid = 0.5 * (hips[0] + hips[1])
    biped = _planar(name or f"{_file_name(robot)}_sagittal", robot, source, sides, biped_limits,
                    planar_body(inertias["torso"], hip_mid, frame),
                    0.5 * abs(float((hips[0] - hips[1]) @ frame.lateral)), command)
    if named:
        warnings.warn(f"{biped.name}: the legs differ in " + "; ".join(named) + ". The planar biped has one "
                      "leg for both (the periodic gait exchanges them): averaged, and the stricter limit used",
                      RobotDescriptionWarning, stacklevel=3)
    moving = sum(1 for j in range(2, model.njoints) if model.joints[j].nv >= 1)
    return Reduction(
        biped=biped, source=source, robot=robot, forward=why, joints=[j for s in SIDES for j in sides[s]["joints"]],
        soles={side: sides[side]["sole"] for side in SIDES}, locked=moving - 6,
        posture={k: v for k, v in posture.items() if v != 0.0}, differences=named)


def _file_name(robot: str) -> str:
    return re.sub(r"[^a-z0-9_]+", "_", robot.lower()).strip("_") or "robot"


def _side(model: pin.Model, data: pin.Data, leg: Leg, inertias: dict[str, pin.Inertia], names: tuple[str, str],
          frame: Frame, sole: Sole, posture: Mapping[str, float]) -> dict:
    """One leg's planar parameters: segments, lengths, sole, kept joints and limits.

    ``names`` are the side (``left``) and the leg's key in ``segment_of`` (``leg0``); the limits are by role:
    lower, upper (rad), effort (N m), velocity (rad/s).
    """
    side, key = names
    points = {role: data.oMi[leg.kept[role]].translation for role in ROLES}
    thigh, shank = frame.plane(points["knee"] - points["hip"]), frame.plane(points["ankle"] - points["knee"])
    thigh_angle, shank_angle = (a if abs(a) > STRAIGHT_TOLERANCE else 0.0 for a in (angle(thigh), angle(shank)))
    bodies = {"femur": planar_body(inertias[f"{key}_femur"], points["hip"], frame, thigh_angle),
              "tibia": planar_body(inertias[f"{key}_tibia"], points["knee"], frame, shank_angle),
              "foot": planar_body(inertias[f"{key}_foot"], points["ankle"], frame)}
    straighten = {"hip": thigh_angle, "knee": shank_angle - thigh_angle, "ankle": -shank_angle}
    joints, limits = [], {}
    for role in ROLES:
        joint = leg.kept[role]
        axis = world_axis(model, data, joint)
        assert axis is not None  # a pitch joint
        sign = 1.0 if axis @ frame.lateral > 0 else -1.0
        offset = straighten[role] - sign * posture.get(str(model.names[joint]), 0.0) + 0.0  # no -0
        lower, upper = planar_range(model, joint, sign)
        v = model.joints[joint].idx_v
        limits[role] = np.array([lower + offset, upper + offset, model.effortLimit[v], model.velocityLimit[v]])
        joints.append(KeptJoint(f"{side}_{role}", str(model.names[joint]), sign, offset))
    return {"bodies": bodies, "thigh": float(np.linalg.norm(thigh)), "shank": float(np.linalg.norm(shank)),
            "sole": sole, "limits": limits, "joints": joints}


def _planar(name: str, robot: str, source: Source, sides: dict[str, dict], limits: dict[str, JointLimits],
            torso: Body, hip_half_width: float, command: str) -> PlanarBiped:
    """The averaged planar biped, with display sizes from its own proportions."""
    left, right = sides["left"], sides["right"]
    toe_x = 0.5 * (left["sole"].toe_x + right["sole"].toe_x)
    heel_x = 0.5 * (left["sole"].heel_x + right["sole"].heel_x)
    height = 0.5 * (left["sole"].height + right["sole"].height)
    thigh, shank = 0.5 * (left["thigh"] + right["thigh"]), 0.5 * (left["shank"] + right["shank"])
    foot_width = 0.5 * (left["sole"].width + right["sole"].width) or 0.5 * (toe_x - heel_x)
    leg_width = 0.6 * foot_width
    torso_height = max(2.0 * torso.com_z, 0.2 * (thigh + shank))
    return PlanarBiped(
        name=name, generator="biped_gaits.reduction",
        origin=f"the sagittal reduction of {robot} ({source_text(source)})",
        bodies={"torso": torso, **{s: mean_body(left["bodies"][s], right["bodies"][s]) for s in SEGMENTS}},
        thigh=thigh, shank=shank, toe=(toe_x, -height), heel=(heel_x, -height), limits=limits,
        friction=DEFAULT_FRICTION, hip_half_width=hip_half_width,
        torso_box=Box((toe_x - heel_x, 2.0 * hip_half_width + leg_width, torso_height),
                      (torso.com_x, 0.0, 0.5 * torso_height)),
        torso_color=TORSO_COLOR, leg_width=leg_width, foot_width=foot_width,
        notes={"friction": " (the paper's value; the source URDF gives none)",
               "armature": ": the source URDF gives none"},
        command=command,
    )

