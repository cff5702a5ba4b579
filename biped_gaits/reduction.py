"""Any humanoid to a sagittal 7-link biped: ``reduce(source, directory)``, ``biped-gaits reduce SOURCE --out DIR``.

``python -m biped_gaits.reduction`` takes the command's arguments (``--help`` lists them). The steps, each in
its own module:

* ``reduction_source``: the URDF (a path, or a robot of ``example-robot-data`` by name).
* ``reduction_legs``: the two legs, their hip, knee and ankle pitch joints, the direction the robot faces.
* ``reduction_soles``: each sole from the foot's geometry (collision first, then visual), unless ``--sole``.
* ``reduction_lumping``: every other joint locked at the posture (the URDF's zeros, or ``--posture``) and every
  link merged into the torso, a femur, a tibia or a foot.
* ``planar_urdf``: ``NAME_sagittal.urdf`` and ``.toml`` written into the directory (never into the package).

A kept joint's planar angle is ``offset + sign × its angle`` (rad): ``sign`` is −1 where the joint turns about
the lateral axis the other way, ``offset`` straightens a leg that is bent at the posture. The left and right legs
become one: lengths, masses, mass centres, inertias and soles are averaged, and of the limits the stricter is
taken (the higher lower end, the lower upper end, the smaller torque and speed), since a periodic gait with leg
exchange moves both legs alike; where the legs differ, a warning gives both values and the value used. The
URDF has no rotor inertia (armature 0) and no friction (μ = 2/3, the paper's).
"""

from __future__ import annotations

import math
import os
import re
import sys
import tempfile
import warnings
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from .biped import DEFAULT_FRICTION, SIDES
from .errors import ReductionError, RobotDescriptionError, RobotDescriptionWarning
from .planar_urdf import Body, Box, JointLimits, PlanarBiped, sidecar_text, urdf_text
from .reduction_legs import (
    AXES,
    ROLES,
    Leg,
    facing,
    foot_cue,
    joint_id,
    knee_cue,
    lateral_axis,
    leg_chains,
    lowest_joints,
    pitch_joints,
    planar_range,
    world_axis,
)
from .reduction_lumping import Frame, angle, lumped, planar_body, segment_of
from .reduction_soles import Sole, shape_points, sole_from_points
from .reduction_source import Source, resolve_source

SEGMENTS = ("femur", "tibia", "foot")
"""The leg segments, below the hip, the knee and the ankle."""
ASYMMETRY_TOLERANCE = 0.01
"""Largest relative left/right difference of a length, mass, mass centre, inertia or sole accepted silently."""
LIMIT_TOLERANCE = 1e-9
"""Largest relative left/right difference of a joint limit accepted silently."""
STRAIGHT_TOLERANCE = 1e-3
"""A thigh or shank within this angle of straight down at the posture is taken as straight, rad (its joints then
keep the URDF's zero: no offsets of a few µrad from the rounding of a URDF's numbers)."""
TORSO_COLOR = "0.55 0.57 0.60 1"
UP = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class KeptJoint:
    """A joint of the planar biped and where it comes from: planar angle = ``offset + sign ×`` source angle, rad."""

    name: str
    source: str
    sign: float
    offset: float


@dataclass(frozen=True)
class Reduction:
    """What ``reduce`` found and wrote.

    Attributes:
        biped: the planar biped's parameters (``planar_urdf``).
        source: the URDF reduced.
        robot: the source's ``<robot name>``.
        forward: the forward direction in the root link's frame (``+x`` ...) and why.
        joints: the six kept joints, left leg first.
        soles: each foot's sole, before the two are averaged.
        locked: the number of joints locked at the posture.
        posture: the posture's non-zero angles, rad, by source joint.
        differences: the left/right differences the warning named (empty for mirror-image legs).
        files: the paths written (empty until written).
    """

    biped: PlanarBiped
    source: Source
    robot: str
    forward: str
    joints: list[KeptJoint]
    soles: dict[str, Sole]
    locked: int
    posture: dict[str, float]
    differences: list[str]
    files: list[Path] = field(default_factory=list)

    @property
    def leg_length(self) -> float:
        """Hip-to-sole height of a straight leg, m."""
        return self.biped.thigh + self.biped.shank - self.biped.toe[1]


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
    written = write_files(Path(directory), reduction)
    return Reduction(**{**reduction.__dict__, "files": written})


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
    """The two legs (not yet told left from right) and the lateral root axis (``x`` or ``y``)."""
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
                if world_axis(model, data, joint) is None or joint not in model.supports[ends[index]]:
                    raise ReductionError(f"--joints: '{model.names[joint]}' ({role}) is not a revolute joint of the "
                                         f"leg that ends at {model.names[ends[index]]}")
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
    differences, biped_limits = _merge_limits(sides)
    differences = _differences(sides) + differences
    robot = root.get("name") or path.stem
    hip_mid = 0.5 * (hips[0] + hips[1])
    biped = _planar(name or f"{_file_name(robot)}_sagittal", robot, source, sides, biped_limits,
                    planar_body(inertias["torso"], hip_mid, frame),
                    0.5 * abs(float((hips[0] - hips[1]) @ frame.lateral)), command)
    if differences:
        warnings.warn(f"{biped.name}: the legs differ in " + "; ".join(differences) + ". The planar biped has one "
                      "leg for both (the periodic gait exchanges them): averaged, and the stricter limit used",
                      RobotDescriptionWarning, stacklevel=3)
    moving = sum(1 for j in range(2, model.njoints) if model.joints[j].nv >= 1)
    return Reduction(
        biped=biped, source=source, robot=robot, forward=why, joints=[j for s in SIDES for j in sides[s]["joints"]],
        soles={side: sides[side]["sole"] for side in SIDES}, locked=moving - 6,
        posture={k: v for k, v in posture.items() if v != 0.0}, differences=differences)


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


def _limits_text(limits: np.ndarray) -> str:
    """``-0.35..1.57 rad, 100 N m, 3.87 rad/s`` of (lower, upper, effort, velocity)."""
    return f"{limits[0]:.4g}..{limits[1]:.4g} rad, {limits[2]:.4g} N m, {limits[3]:.4g} rad/s"


def _merge_limits(sides: dict[str, dict]) -> tuple[list[str], dict[str, JointLimits]]:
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


def _differences(sides: dict[str, dict]) -> list[str]:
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


def _mean_body(a: Body, b: Body) -> Body:
    return Body(*(0.5 * (x + y) for x, y in zip((a.mass, a.com_x, a.com_z, a.inertia),
                                                  (b.mass, b.com_x, b.com_z, b.inertia), strict=True)))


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
        name=name, generator="biped_gaits.reduction", origin=f"the sagittal reduction of {robot} ({_origin(source)})",
        bodies={"torso": torso, **{s: _mean_body(left["bodies"][s], right["bodies"][s]) for s in SEGMENTS}},
        thigh=thigh, shank=shank, toe=(toe_x, -height), heel=(heel_x, -height), limits=limits,
        friction=DEFAULT_FRICTION, hip_half_width=hip_half_width,
        torso_box=Box((toe_x - heel_x, 2.0 * hip_half_width + leg_width, torso_height),
                      (torso.com_x, 0.0, 0.5 * torso_height)),
        torso_color=TORSO_COLOR, leg_width=leg_width, foot_width=foot_width,
        notes={"friction": " (the paper's value; the source URDF gives none)",
               "armature": ": the source URDF gives none"},
        command=command,
    )


def _origin(source: Source) -> str:
    """The source file as the header names it: example-robot-data's relative to its robots folder."""
    text = source.path.as_posix()
    marker = "share/example-robot-data/"
    return f"example-robot-data {text.split(marker, 1)[1]}" if marker in text else source.given


def mapping_text(reduction: Reduction) -> str:
    """The sidecar's ``[reduction]`` table: where each joint and sole comes from, the posture, the facing."""
    lines = ["", "# Where the planar biped comes from (read by no loader: a record). A joint's planar angle is",
             "# offset + sign × the source joint's angle, rad; every other joint is locked at the posture.",
             "[reduction]", f'source = "{_origin(reduction.source)}"', f'forward = "{reduction.forward}"',
             f"locked_joints = {reduction.locked}",
             "posture = {" + ", ".join(f'"{k}" = {v:.6g}' for k, v in reduction.posture.items()) + "}", "",
             "[reduction.joints]"]
    lines += [f'{j.name} = {{ source = "{j.source}", sign = {j.sign:+.0f}, offset = {j.offset:.6g} }}'
              for j in reduction.joints]
    lines += ["", "[reduction.soles]"]
    lines += [f'{side} = "{sole.source}"' for side, sole in reduction.soles.items()]
    return "\n".join(lines) + "\n"


def write_files(directory: Path, reduction: Reduction) -> list[Path]:
    """Write ``NAME.urdf`` and ``NAME.toml`` into ``directory`` (created), each whole or not at all."""
    directory.mkdir(parents=True, exist_ok=True)
    biped = reduction.biped
    written = []
    for path, text in ((directory / f"{biped.name}.urdf", urdf_text(biped)),
                       (directory / f"{biped.name}.toml", sidecar_text(biped) + mapping_text(reduction))):
        handle, temporary = tempfile.mkstemp(dir=directory, prefix=f".{path.name}.")
        with os.fdopen(handle, "w") as stream:
            stream.write(text)
        os.replace(temporary, path)
        written.append(path)
    return written


def summary(reduction: Reduction) -> str:
    """What the reduction found, for the terminal: source, facing, joints, soles, mass and lengths."""
    biped, source = reduction.biped, reduction.source
    also = f" (its other URDFs: {', '.join(source.alternatives)})" if source.alternatives else ""
    lines = [f"{biped.name}: {reduction.robot} from {source.path}{also}", f"  forward: {reduction.forward}"]
    for side in SIDES:
        joints = [j for j in reduction.joints if j.name.startswith(side)]
        lines.append(f"  {side} leg: " + ", ".join(
            f"{j.name.split('_')[1]} {j.source} (sign {j.sign:+.0f}" + (f", offset {j.offset:+.4g} rad)" if j.offset
                                                                          else ")") for j in joints))
    for side, sole in reduction.soles.items():
        lines.append(f"  {side} sole: toe {sole.toe_x:+.4f} m, heel {sole.heel_x:+.4f} m from the ankle, ankle "
                     f"{sole.height:.4f} m above it, from the {sole.source}")
    posture = ", ".join(f"{k} = {v:g}" for k, v in reduction.posture.items()) or "the URDF's zeros"
    lines.append(f"  locked: {reduction.locked} joints at {posture}, merged into the torso and the segments")
    bodies = biped.bodies
    lines.append(f"  mass {biped.mass:.2f} kg: torso {bodies['torso'].mass:.2f}, femur {bodies['femur'].mass:.3g}, "
                 f"tibia {bodies['tibia'].mass:.3g}, foot {bodies['foot'].mass:.3g} per leg")
    lines.append(f"  thigh {biped.thigh:.4f} m, shank {biped.shank:.4f} m, leg {reduction.leg_length:.4f} m "
                 "(hip to sole, straight)")
    for role in ROLES:
        lim = biped.limits[role]
        lines.append(f"  {role}: {lim.effort:.4g} N m, {lim.velocity:.4g} rad/s, {lim.lower:.4g} to {lim.upper:.4g} "
                     "rad")
    return "\n".join(lines)


def parameters_table(biped: PlanarBiped) -> str:
    """A markdown table of the planar parameters (SI units)."""
    rows = ["| segment | mass (kg) | mass centre x, z (m) | inertia about y at the mass centre (kg m²) | from |",
            "|---|---|---|---|---|"]
    origin = {"torso": "hips", "femur": "hip", "tibia": "knee", "foot": "ankle"}
    for name in ("torso", *SEGMENTS):
        s = biped.bodies[name]
        rows.append(f"| {name} | {s.mass:.4g} | {s.com_x:+.4f}, {s.com_z:+.4f} | {s.inertia:.4g} | {origin[name]} |")
    rows += ["", "| joint | torque limit (N m) | velocity limit (rad/s) | range (rad) |", "|---|---|---|---|"]
    for role in ROLES:
        lim = biped.limits[role]
        rows.append(f"| {role} | {lim.effort:.4g} | {lim.velocity:.4g} | {lim.lower:.4g} to {lim.upper:.4g} |")
    rows += ["", "| geometry | value (m) |", "|---|---|",
             f"| thigh (hip to knee) | {biped.thigh:.4g} |", f"| shank (knee to ankle) | {biped.shank:.4g} |",
             f"| ankle height above the sole h_p | {-biped.toe[1]:.4g} |",
             f"| toe ahead of the ankle l_d | {biped.toe[0]:.4g} |",
             f"| heel behind the ankle l_g | {-biped.heel[0]:.4g} |",
             f"| total mass (kg) | {biped.mass:.4g} |"]
    return "\n".join(rows) + "\n"


if __name__ == "__main__":
    from .cli.reduce import standalone

    sys.exit(standalone())
