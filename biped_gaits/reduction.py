"""The sagittal reduction of a 3D humanoid: Talos (PAL Robotics, from ``example-robot-data``) as a planar biped.

``python -m biped_gaits.reduction`` rewrites ``urdf/talos_sagittal.urdf`` and ``urdf/talos_sagittal.toml`` from
the installed ``example-robot-data``; a test checks that the committed files are what it generates.

How the 7-link planar biped is built (every choice is made here and nowhere else):

* **Source**: ``talos_full_v2_box.urdf`` (the full Talos whose soles are collision boxes), all joints at zero.
* **Kept joints**: the hip, knee and ankle pitch joints of each leg (``leg_{side}_{3,4,5}_joint``, axis +y).
  Every other joint (waist, head, arms, grippers, hip yaw and roll, ankle roll) is locked at zero.
* **Lumping**: every link is lumped into the segment of the nearest kept joint above it, or into the torso when
  there is none: the torso gets the pelvis, the upper body (both halves) and the hip yaw/roll links; the femur
  is the hip-pitch link; the tibia the knee link; the foot the ankle-pitch and ankle-roll links and the sole.
  A segment's mass is the sum of its links' masses, its mass centre the (x, z) of their common mass centre
  (the lateral y is dropped: the sagittal plane), its inertia the yy element about that centre (parallel-axis
  theorem: ``Σ (I_yy,i + m_i ((x_i − x)² + (z_i − z)²))``).
* **Left and right** are averaged (masses, mass centres, inertias, limits) so the two legs are identical, as
  the periodic gait with leg exchange assumes; ``SagittalReduction.asymmetry`` reports what was averaged away.
* **Sole**: the toe and heel are the front-bottom and back-bottom edges of the foot's collision box.
* **Limits**: effort, velocity and position range of the original pitch joints. Talos's URDF has no rotor
  inertia, so the armature is zero; friction μ = 2/3 as for the paper robots.
* **Torso origin** at the hip pitch axes (the shipped convention); the hips sit ±``hip_half_width`` apart in y
  (display only).
"""

from __future__ import annotations

import importlib.metadata
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from .biped import SIDES, box_corners, sole_edges
from .errors import RobotDescriptionError
from .paper_robots import FRICTION
from .planar_urdf import Body, Box, JointLimits, PlanarBiped, write
from .urdf_checks import parse_urdf

NAME = "talos_sagittal"
SOURCE = "robots/talos_data/robots/talos_full_v2_box.urdf"
"""The Talos URDF, relative to ``share/example-robot-data`` of the installed package."""
SEGMENTS = ("torso", "femur", "tibia", "foot")
ROLES = ("hip", "knee", "ankle")
PITCH_JOINTS = {"hip": "leg_{side}_3_joint", "knee": "leg_{side}_4_joint", "ankle": "leg_{side}_5_joint"}
"""The kept Talos joints by role; ``{side}`` is ``left`` or ``right``."""
SOLE_LINK = "leg_{side}_6_link"
"""The Talos link that carries the sole's collision box."""
TORSO_COLOR = "0.55 0.57 0.60 1"


@dataclass(frozen=True)
class SagittalReduction:
    """The planar biped's parameters.

    Attributes:
        segments: ``torso`` (mass centre from the hips), ``femur`` (from the hip), ``tibia`` (from the knee),
            ``foot`` (from the ankle); x forward, z up.
        thigh, shank: hip-to-knee and knee-to-ankle lengths, m (straight down at q = 0).
        toe, heel: sole points (x, z) from the ankle, m.
        limits: by role (``hip``, ``knee``, ``ankle``).
        hip_half_width: lateral offset of each hip, m (display only).
        asymmetry: largest relative left/right difference of each averaged quantity (dimensionless).

    """

    segments: dict[str, Body]
    thigh: float
    shank: float
    toe: tuple[float, float]
    heel: tuple[float, float]
    limits: dict[str, JointLimits]
    hip_half_width: float
    asymmetry: dict[str, float]

    @property
    def mass(self) -> float:
        """Total mass, kg (that of the planar biped written from it)."""
        return planar(self).mass


def talos_urdf() -> Path:
    """The installed Talos URDF of ``example-robot-data`` (found through the package's file list)."""
    try:
        distribution = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError as error:
        raise RobotDescriptionError("example-robot-data is not installed: pip install example-robot-data") from error
    for file in distribution.files or []:
        if file.as_posix().endswith(f"share/example-robot-data/{SOURCE}"):
            return Path(str(distribution.locate_file(file)))
    raise RobotDescriptionError(f"example-robot-data {distribution.version} has no {SOURCE}")


def _segment_of(model: pin.Model, kept: dict[int, str]) -> list[str]:
    """For every joint of ``model``, the segment it is lumped into: its nearest kept ancestor's, else torso."""
    segment_of = ["torso"] * model.njoints
    for joint in range(1, model.njoints):
        parent = model.parents[joint]
        segment_of[joint] = kept.get(joint, segment_of[parent])
    return segment_of


def _lumped(model: pin.Model, data: pin.Data, segment_of: list[str]) -> dict[str, pin.Inertia]:
    """The world-frame spatial inertia of each lumped segment at q = 0."""
    total: dict[str, pin.Inertia] = {}
    for joint in range(1, model.njoints):
        inertia = data.oMi[joint].act(model.inertias[joint])
        name = segment_of[joint]
        total[name] = total[name] + inertia if name in total else inertia
    return total


def _planar_segment(inertia: pin.Inertia, origin: np.ndarray) -> Body:
    """Project a world inertia onto the sagittal plane, its mass centre measured from ``origin`` (world, m)."""
    com = inertia.lever - origin
    return Body(mass=float(inertia.mass), com_x=float(com[0]), com_z=float(com[2]),
                   inertia=float(inertia.inertia[1, 1]))


def _sole(path: Path, data: pin.Data, model: pin.Model, side: str, ankle: np.ndarray) -> np.ndarray:
    """Toe and heel (2, 3) from the ankle, world axes, from the collision box of the Talos sole link."""
    link = parse_urdf(path).link_map[SOLE_LINK.format(side=side)]
    boxes = [(c.origin, c.geometry.box) for c in link.collisions if c.geometry.box is not None]
    if not boxes:
        raise RobotDescriptionError(f"{path}: link {link.name} has no collision box to take the sole from")
    corners = np.vstack([box_corners(origin, box.size) for origin, box in boxes])
    placement = data.oMf[model.getFrameId(link.name)]
    toe, heel = sole_edges(corners @ placement.rotation.T + placement.translation)
    return np.array([toe - ankle, heel - ankle])


def _side(path: Path, model: pin.Model, data: pin.Data, segments: dict[str, pin.Inertia], side: str) -> dict:
    """One leg's planar parameters (segments, lengths, sole, limits)."""
    ids = {role: model.getJointId(PITCH_JOINTS[role].format(side=side)) for role in ROLES}
    points = {role: data.oMi[ids[role]].translation for role in ROLES}
    out: dict = {f"{segment}": _planar_segment(segments[f"{side}_{segment}"], points[role])
                 for segment, role in zip(SEGMENTS[1:], ROLES, strict=True)}
    out["thigh"] = float(np.linalg.norm((points["knee"] - points["hip"])[[0, 2]]))
    out["shank"] = float(np.linalg.norm((points["ankle"] - points["knee"])[[0, 2]]))
    out["sole"] = _sole(path, data, model, side, points["ankle"])[:, [0, 2]]
    out["limits"] = {role: _limits(model, ids[role]) for role in ROLES}
    out["hip"] = points["hip"]
    return out


def _limits(model: pin.Model, joint: int) -> np.ndarray:
    """Lower and upper (rad), effort (N m) and velocity (rad/s) of a one-degree joint of ``model``."""
    v, q = model.joints[joint].idx_v, model.joints[joint].idx_q
    return np.array([model.lowerPositionLimit[q], model.upperPositionLimit[q], model.effortLimit[v],
                     model.velocityLimit[v]])


def _relative_difference(a: np.ndarray, b: np.ndarray) -> float:
    scale = max(float(np.abs(a).max()), float(np.abs(b).max()), 1e-12)
    return float(np.abs(a - b).max()) / scale


def reduce_talos(path: Path | None = None) -> SagittalReduction:
    """Build the sagittal 7-link biped of Talos (``path`` defaults to ``talos_urdf()``)."""
    path = path or talos_urdf()
    model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    kept = {model.getJointId(PITCH_JOINTS[role].format(side=side)): f"{side}_{segment}"
            for side in SIDES for role, segment in zip(ROLES, SEGMENTS[1:], strict=True)}
    segments = _lumped(model, data, _segment_of(model, kept))
    legs = {side: _side(path, model, data, segments, side) for side in SIDES}
    left, right = legs["left"], legs["right"]
    asymmetry = {
        **{segment: _relative_difference(_values(left[segment]), _values(right[segment])) for segment in SEGMENTS[1:]},
        "lengths": _relative_difference(np.array([left["thigh"], left["shank"]]),
                                        np.array([right["thigh"], right["shank"]])),
        "sole": _relative_difference(left["sole"], right["sole"]),
        "limits": max(_relative_difference(left["limits"][r], right["limits"][r]) for r in ROLES),
    }
    hips = 0.5 * (left["hip"] + right["hip"])
    averaged = {segment: Body(*(0.5 * (_values(left[segment]) + _values(right[segment]))).tolist())
                for segment in SEGMENTS[1:]}
    sole = 0.5 * (left["sole"] + right["sole"])
    limits = {role: JointLimits(*(0.5 * (left["limits"][role] + right["limits"][role])).tolist()) for role in ROLES}
    return SagittalReduction(
        segments={"torso": _planar_segment(segments["torso"], hips), **averaged},
        thigh=0.5 * (left["thigh"] + right["thigh"]), shank=0.5 * (left["shank"] + right["shank"]),
        toe=(float(sole[0, 0]), float(sole[0, 1])), heel=(float(sole[1, 0]), float(sole[1, 1])),
        limits=limits, hip_half_width=float(0.5 * abs(left["hip"][1] - right["hip"][1])), asymmetry=asymmetry,
    )


def _values(segment: Body) -> np.ndarray:
    return np.array([segment.mass, segment.com_x, segment.com_z, segment.inertia])


def planar(robot: SagittalReduction) -> PlanarBiped:
    """The reduction in the shipped convention, ready for ``planar_urdf``."""
    torso = robot.segments["torso"]
    return PlanarBiped(
        name=NAME, generator="biped_gaits.reduction", origin="the sagittal 7-link reduction of Talos "
        "(example-robot-data)", bodies=dict(robot.segments), thigh=robot.thigh, shank=robot.shank, toe=robot.toe,
        heel=robot.heel, limits=robot.limits, friction=FRICTION, hip_half_width=robot.hip_half_width,
        torso_box=Box((0.2, 2 * robot.hip_half_width + 0.1, 2 * torso.com_z), (torso.com_x, 0.0, torso.com_z)),
        torso_color=TORSO_COLOR, leg_width=0.08, foot_width=0.13,
        notes={"friction": " (the paper's value; Talos's URDF gives none)", "armature": ": Talos's URDF gives none"},
    )


def parameters_table(robot: SagittalReduction) -> str:
    """A markdown table of the planar parameters (SI units)."""
    rows = ["| segment | mass (kg) | mass centre x, z (m) | inertia about y at the mass centre (kg m²) | from |",
            "|---|---|---|---|---|"]
    origin = {"torso": "hips", "femur": "hip", "tibia": "knee", "foot": "ankle"}
    for name in SEGMENTS:
        s = robot.segments[name]
        rows.append(f"| {name} | {s.mass:.4g} | {s.com_x:+.4f}, {s.com_z:+.4f} | {s.inertia:.4g} | {origin[name]} |")
    rows += ["", "| joint | torque limit (N m) | velocity limit (rad/s) | range (rad) |", "|---|---|---|---|"]
    for role in ROLES:
        lim = robot.limits[role]
        rows.append(f"| {role} | {lim.effort:.4g} | {lim.velocity:.4g} | {lim.lower:.4g} to {lim.upper:.4g} |")
    rows += ["", "| geometry | value (m) |", "|---|---|",
             f"| thigh (hip to knee) | {robot.thigh:.4g} |", f"| shank (knee to ankle) | {robot.shank:.4g} |",
             f"| ankle height above the sole h_p | {-robot.toe[1]:.4g} |",
             f"| toe ahead of the ankle l_d | {robot.toe[0]:.4g} |",
             f"| heel behind the ankle l_g | {-robot.heel[0]:.4g} |",
             f"| total mass (kg) | {robot.mass:.4g} |"]
    return "\n".join(rows) + "\n"


if __name__ == "__main__":
    reduction = reduce_talos()
    for written_path in write(Path(__file__).resolve().parents[1] / "urdf", planar(reduction)):
        print(written_path)
    print(parameters_table(reduction))
    print("largest relative left/right differences averaged away:", reduction.asymmetry)
