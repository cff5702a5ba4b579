"""The robot: a planar biped loaded from URDF into Pinocchio with a planar floating base.

Coordinates (DESIGN.md section 2): ``q = [x, z, pitch, six joints]``, ``nq = nv = 9``; the base is the torso
at the hips, ``pitch`` its rotation about +y (positive leans forward). World x forward, z up, gravity −9.81
along z. Every joint turns about +y, so a positive hip angle swings the leg backward and a positive knee
angle bends the knee (the shank swings backward).
"""

from __future__ import annotations

import hashlib
import itertools
import math
import tomllib
import warnings
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path

import numpy as np
import pinocchio as pin

from ..errors import FrameNotFound, InvalidInput, RobotDescriptionError, RobotDescriptionWarning, UnknownRobot
from . import urdf_tree
from .urdf_checks import check_urdf, leg_chains, mesh_path, warn_missing_meshes

SIDES = ("left", "right")
JOINT_ROLES = ("hip", "knee", "ankle")
POINT_ROLES = ("foot", "toe", "heel")
BASE_JOINTS = (("base_x", pin.JointModelPX), ("base_z", pin.JointModelPZ), ("planar_base", pin.JointModelRY))
"""The planar base: translations along world x and z, then the pitch about y, as three simple joints.

Separate joints rather than one ``JointModelComposite``: Pinocchio's derivative algorithms
(``computeRNEADerivatives``, ``computeForwardKinematicsDerivatives``) are wrong for a composite whose motion
subspace depends on its own configuration (tested in tests/test_derivatives.py)."""
BASE_JOINT = BASE_JOINTS[-1][0]
DEFAULT_FRICTION = 2.0 / 3.0
"""Coulomb friction coefficient used when a robot's sidecar gives none (the paper's μ, section 4.1)."""
DEFAULT_EFFORT_PER_KG = 3.0
"""Default torque limit per kg of the robot's total mass, N m/kg, for a joint whose URDF gives none (the paper's
robots have 2.7 to 4.5)."""
DEFAULT_VELOCITY = 5.0
"""Default velocity limit, rad/s, for a joint whose URDF gives none (the paper's robots: 2.7 to 8.4)."""
DEFAULT_RANGES = {"hip": (-math.pi / 2, math.pi / 2), "knee": (0.0, math.radians(140.0)),
                  "ankle": (-math.pi / 3, math.pi / 3)}
"""Default position range by role, rad, for a joint whose URDF gives none: the shipped robots' (the knee bends
positively, the shank swinging backward)."""
SYMMETRY_TOLERANCE = 1e-9
"""Largest left/right difference (in each quantity's SI unit) accepted as identical legs."""


def shipped_robots() -> list[str]:
    """Names of the robots shipped in ``urdf/``."""
    return sorted(p.name[:-5] for p in resources.files("biped_gaits.urdf").iterdir() if p.name.endswith(".urdf"))


def default_names() -> dict[str, str]:
    """The shipped naming convention: role (e.g. ``left_knee``, ``right_toe``) to URDF joint/link name."""
    names = {"torso": "torso"}
    for side in SIDES:
        for role in JOINT_ROLES + POINT_ROLES:
            names[f"{side}_{role}"] = f"{side}_{role}"
    return names


@dataclass(frozen=True)
class Leg:
    """Indices and zero-pose geometry of one leg (lengths in m, angles in rad, points as (x, z)).

    Angles of segments are measured like the base pitch: the direction ``(-sin a, -cos a)`` has angle ``a``
    (0 points straight down; positive swings backward). At ``q = 0`` the thigh (hip to knee) has angle
    ``thigh_angle0`` and the shank (knee to ankle) ``shank_angle0``.
    """

    side: str
    hip: int
    knee: int
    ankle: int
    foot_frame: int
    toe_frame: int
    heel_frame: int
    hip_point: np.ndarray
    thigh: float
    shank: float
    thigh_angle0: float
    shank_angle0: float
    toe_from_ankle: np.ndarray
    heel_from_ankle: np.ndarray

    @property
    def joints(self) -> list[int]:
        """The leg's indices into ``q`` / ``v``: hip, knee, ankle."""
        return [self.hip, self.knee, self.ankle]

    @property
    def ankle_height(self) -> float:
        """Height of the ankle above the sole when the foot is flat, m (the paper's h_p)."""
        return float(-0.5 * (self.toe_from_ankle[1] + self.heel_from_ankle[1]))

    @property
    def toe_length(self) -> float:
        """Horizontal distance from the ankle to the toe, m (the paper's l_d)."""
        return float(self.toe_from_ankle[0])

    @property
    def heel_length(self) -> float:
        """Horizontal distance from the heel to the ankle, m (the paper's l_g)."""
        return float(-self.heel_from_ankle[0])


@dataclass
class Biped:
    """A planar biped: the Pinocchio model with its planar base, limits and leg geometry.

    Attributes:
        name: robot name.
        urdf: path of the URDF as given (None for generated models).
        model: Pinocchio model, ``nq = nv = 9``, with ``model.armature`` set.
        data: a Pinocchio data for ``model``.
        legs: ``{"left": Leg, "right": Leg}``.
        joint_names: the six actuated joints in the order of ``tau`` and of ``q[3:]``.
        torque_limit, velocity_limit: (6,) N m and rad/s from the URDF ``<limit effort velocity>``.
        lower, upper: (6,) joint position limits, rad.
        armature: (6,) rotor inertias at the joints, kg m².
        friction: Coulomb coefficient μ.
        description: the URDF text the model was built from (``planar_description``: limits filled in,
            meshes at absolute paths); the visuals are read from it.
        names: the role-to-name mapping given to ``load_robot(..., names=...)`` (the sidecar's is read again
            at every load).
        urdf_sha256: SHA-256 of the URDF file's bytes (None for generated models).
        mass: total mass, kg.

    """

    name: str
    urdf: str | None
    model: pin.Model
    legs: dict[str, Leg]
    joint_names: list[str]
    torque_limit: np.ndarray
    velocity_limit: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    friction: float
    description: str = field(repr=False)
    names: dict[str, str] = field(default_factory=dict)
    urdf_sha256: str | None = None
    data: pin.Data = field(init=False, repr=False)
    mass: float = field(init=False)
    exchange_index: np.ndarray = field(init=False, repr=False)
    revolute_chains: dict[int, tuple[list[int], np.ndarray]] = field(init=False, repr=False)
    _variants: dict[tuple, Biped] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.data = self.model.createData()
        self.mass = float(sum(inertia.mass for inertia in self.model.inertias))
        index = np.arange(self.model.nv)
        left, right = self.legs["left"], self.legs["right"]
        index[left.joints], index[right.joints] = right.joints, left.joints
        self.exchange_index = index
        self.revolute_chains = {}
        self._variants = {}

    def with_joint_ranges(self, ranges: Sequence[tuple[str, float | None, float | None]]) -> Biped:
        """The same robot with some joint position ranges replaced (``GaitOptions.joint_ranges``), cached.

        Args:
            ranges: ``(joint, lower, upper)`` in rad; ``joint`` a name of ``joint_names`` or a role (``hip``,
                ``knee``, ``ankle``: both legs); a ``None`` end keeps this robot's.

        Raises:
            InvalidInput: an unknown joint, or a range whose lower end is not below its upper end.
        """
        key = tuple(ranges)
        if not key:
            return self
        if key not in self._variants:
            lower, upper = self.lower.copy(), self.upper.copy()
            for joint, low, high in key:
                for index in self._joint_indices(joint):
                    lower[index] = lower[index] if low is None else low
                    upper[index] = upper[index] if high is None else high
                    if not lower[index] < upper[index]:
                        raise InvalidInput(f"joint range of '{joint}' on {self.name}: {math.degrees(lower[index]):g}° "
                                           f"to {math.degrees(upper[index]):g}° is empty; give a lower end below "
                                           "the upper end")
            self._variants[key] = replace(self, lower=lower, upper=upper)
        return self._variants[key]

    def _joint_indices(self, joint: str) -> list[int]:
        """Indices into ``joint_names`` of a joint name or of a role (both legs)."""
        if joint in self.joint_names:
            return [self.joint_names.index(joint)]
        if joint in JOINT_ROLES:
            return [getattr(self.legs[side], joint) - 3 for side in SIDES]
        raise InvalidInput(f"no joint '{joint}' on {self.name}: give a role ({', '.join(JOINT_ROLES)}) or one of "
                           f"{', '.join(self.joint_names)}")

    def revolute_chain(self, frame: int) -> tuple[list[int], np.ndarray]:
        """The revolute joints from the world to a frame (the base pitch first) and their velocity indices."""
        if frame not in self.revolute_chains:
            model = self.model
            joints = [j for j in model.supports[model.frames[frame].parentJoint] if model.joints[j].idx_v >= 2]
            self.revolute_chains[frame] = joints, np.array([model.joints[j].idx_v for j in joints])
        return self.revolute_chains[frame]

    @property
    def armature(self) -> np.ndarray:
        """Rotor inertias at the six joints, kg m² (``model.armature[3:]``)."""
        return np.asarray(self.model.armature[3:], dtype=float).copy()

    @property
    def knee_floor(self) -> float:
        """The knees' lower position limit, rad (the legs are identical)."""
        return float(self.lower[self.legs["left"].knee - 3])

    @property
    def gravity(self) -> float:
        """Gravity acceleration, m/s² (positive)."""
        return float(-self.model.gravity.linear[2])

    @property
    def leg_length(self) -> float:
        """Hip-to-sole height of a straight leg with the foot flat, m."""
        leg = self.legs["left"]
        return leg.thigh + leg.shank + leg.ankle_height

    def exchange(self, q: np.ndarray, shift: float = 0.0) -> np.ndarray:
        """Swap the roles of the legs: the periodicity relation (18) of the paper in these coordinates.

        Args:
            q: (9,) configuration (or velocity, with ``shift = 0``).
            shift: subtracted from the base x, m (the step length, to bring the new stance foot back).

        """
        out = np.asarray(q, dtype=float)[self.exchange_index]
        out[0] -= shift
        return out

    def neutral(self) -> np.ndarray:
        """Standing straight with both feet flat on the ground: ``q`` with the soles at z = 0."""
        q = np.zeros(self.model.nq)
        q[1] = self.leg_length
        return q


def _resolve(name_or_path: str | Path) -> tuple[Path, str, str | None]:
    """Return (urdf path, robot name, path as given) for a shipped name or a URDF path."""
    text = str(name_or_path)
    if text.endswith(".urdf") or Path(text).is_file():
        path = Path(text)
        if not path.is_file():
            raise RobotDescriptionError(f"no URDF file at '{text}': check the path")
        return path, path.stem, text
    shipped = shipped_robots()
    if text not in shipped:
        raise UnknownRobot(text, shipped)
    return Path(str(resources.files("biped_gaits.urdf") / f"{text}.urdf")), text, None


def read_sidecar(urdf_path: Path) -> dict:
    """Read ``NAME.toml`` beside ``NAME.urdf`` (armature, friction, names); an empty dict when there is none."""
    sidecar = urdf_path.with_suffix(".toml")
    if not sidecar.is_file():
        return {}
    try:
        return tomllib.loads(sidecar.read_text())
    except tomllib.TOMLDecodeError as error:
        raise RobotDescriptionError(f"{sidecar}: not valid TOML ({error}); fix the file or remove it") from error


def role_names(sidecar: dict, names: dict[str, str] | None, source: str) -> tuple[dict[str, str], set[str]]:
    """The full role-to-name mapping and the roles given explicitly (sidecar ``[names]``, then ``names``).

    Raises:
        RobotDescriptionError: a role that is not one of ``default_names()``.

    """
    explicit = {**sidecar.get("names", {}), **(names or {})}
    unknown = sorted(set(explicit) - set(default_names()))
    if unknown:
        raise RobotDescriptionError(
            f"{source}: unknown role(s) {', '.join(unknown)} in the name mapping; the roles are "
            f"{', '.join(default_names())}"
        )
    return default_names() | {role: str(name) for role, name in explicit.items()}, set(explicit)


def _check_roles(urdf: urdf_tree.URDF, mapping: dict[str, str]) -> None:
    """Check that each side's hip, knee and ankle name one leg chain in that order."""
    chains = leg_chains(urdf.robot, mapping["torso"])
    joints = [name for chain in chains for name in chain]
    for side in SIDES:
        mapped = [mapping[f"{side}_{role}"] for role in JOINT_ROLES]
        for role, name in zip(JOINT_ROLES, mapped, strict=True):
            if name not in urdf.joint_map:
                raise FrameNotFound(name, f"{side} {role} joint", joints)
        if mapped not in chains:
            raise RobotDescriptionError(
                f"the {side} leg is mapped as hip '{mapped[0]}', knee '{mapped[1]}', ankle '{mapped[2]}', but the "
                f"URDF's legs are {' and '.join(' → '.join(chain) for chain in chains)} from the torso down: map "
                "hip, knee and ankle to one leg's joints in this order"
            )


def default_limits(robot_mass: float, role: str) -> dict[str, float]:
    """The limits used for a leg joint whose URDF gives none: effort (N m), velocity (rad/s), lower/upper (rad)."""
    lower, upper = DEFAULT_RANGES[role]
    return {"effort": DEFAULT_EFFORT_PER_KG * robot_mass, "velocity": DEFAULT_VELOCITY, "lower": lower, "upper": upper}


def _missing_limits(limit: ET.Element) -> list[str]:
    """The attributes of a ``<limit>`` that are absent or zero (a zero range counts as absent)."""
    value = {key: float(limit.get(key, "0")) for key in ("effort", "velocity", "lower", "upper")}
    missing = [key for key in ("effort", "velocity") if not value[key] > 0.0]
    return missing + (["lower", "upper"] if value["lower"] >= value["upper"] else [])


LIMIT_UNITS = {"effort": "N m", "velocity": "rad/s", "lower": "rad", "upper": "rad"}


def planar_description(path: Path, urdf: urdf_tree.URDF, mapping: dict[str, str]) -> str:
    """The URDF text the model is built from: the leg joints limited (``fill_limits``), the meshes resolved.

    A mesh found by ``mesh_path`` gets its absolute path (so the text can be read from anywhere); the visual or
    collision shape of a mesh that cannot be found is dropped (``warn_missing_meshes`` has said so).
    """
    root = ET.parse(path).getroot()
    fill_limits(root, path, urdf, mapping)
    for link in root.iter("link"):
        for shape in [*link.iter("visual"), *link.iter("collision")]:
            mesh = shape.find("geometry/mesh")
            if mesh is None:
                continue
            found = mesh_path(mesh.get("filename", ""), path)
            if found is None:
                link.remove(shape)
            else:
                mesh.set("filename", str(found.resolve()))
    return ET.tostring(root, encoding="unicode")


def fill_limits(root: ET.Element, path: Path, urdf: urdf_tree.URDF, mapping: dict[str, str]) -> None:
    """Make every leg joint under ``root`` (a <robot> element) revolute and limited; warn once of the defaults.

    A ``continuous`` leg joint becomes ``revolute``; absent or zero ``effort``, ``velocity`` and range get
    ``default_limits``. The warning (a ``RobotDescriptionWarning``) groups the joints by role, e.g. "knee
    (l_knee, r_knee) no effort/velocity limit, using effort 168 N m, velocity 5 rad/s".
    """
    mass = sum(link.inertial.mass for link in urdf.robot.links if link.inertial is not None)
    role_of = {mapping[f"{side}_{role}"]: role for side in SIDES for role in JOINT_ROLES}
    defaulted: dict[tuple[str, tuple[str, ...]], list[str]] = {}  # (role, missing keys) -> joint names
    for joint in root.iter("joint"):
        role = role_of.get(joint.get("name", ""))
        if role is None or joint.get("type") == "fixed":
            continue
        joint.set("type", "revolute")
        limit = joint.find("limit")
        limit = ET.SubElement(joint, "limit") if limit is None else limit
        missing = _missing_limits(limit)
        for key in missing:
            limit.set(key, repr(default_limits(mass, role)[key]))
        if missing:
            defaulted.setdefault((role, tuple(missing)), []).append(str(joint.get("name")))
    if defaulted:
        warnings.warn(_defaults_message(path, mass, defaulted), RobotDescriptionWarning, stacklevel=4)


def _defaults_message(path: Path, mass: float, defaulted: dict[tuple[str, tuple[str, ...]], list[str]]) -> str:
    """One line naming each group of joints given default limits, the values and where they come from."""
    groups = []
    for (role, missing), joints in defaulted.items():
        defaults = default_limits(mass, role)
        values = ", ".join(f"{key} {defaults[key]:.4g} {LIMIT_UNITS[key]}" for key in missing)
        groups.append(f"{role} ({', '.join(joints)}) no {'/'.join(missing)} limit, using {values}")
    keys = {key for _, missing in defaulted for key in missing}
    sources = [f"effort: {DEFAULT_EFFORT_PER_KG:g} N m per kg of the robot's {mass:.4g} kg"] if "effort" in keys else []
    sources += ["range: the shipped robots' for the role"] if "lower" in keys else []
    origin = f" ({'; '.join(sources)})" if sources else ""
    return (f"{path.name}: default limits for leg joints: {'; '.join(groups)}{origin}. "
            "Write <limit lower upper effort velocity> in the URDF to set them")


def box_corners(origin: np.ndarray | None, size: Sequence[float]) -> np.ndarray:
    """The 8 corners (8, 3) of a box of edge lengths ``size`` (m) placed by the 4×4 ``origin`` in its frame."""
    local = np.array(list(itertools.product((-0.5, 0.5), repeat=3))) * np.asarray(size, dtype=float)
    pose = np.eye(4) if origin is None else np.asarray(origin, dtype=float)
    return local @ pose[:3, :3].T + pose[:3, 3]


def sole_edges(corners: np.ndarray, tolerance: float = 1e-9) -> tuple[np.ndarray, np.ndarray]:
    """Toe and heel (3,) of boxes given by their corners in axes x forward, z up (m).

    The toe is the middle of the front-bottom edge (largest x among the lowest corners), the heel the middle of
    the back-bottom edge.
    """
    bottom = corners[corners[:, 2] <= corners[:, 2].min() + tolerance]
    toe = bottom[bottom[:, 0] >= bottom[:, 0].max() - tolerance].mean(axis=0)
    heel = bottom[bottom[:, 0] <= bottom[:, 0].min() + tolerance].mean(axis=0)
    return toe, heel


def _foot_boxes(link: urdf_tree.Link) -> np.ndarray | None:
    """Corners (8 k, 3) of the link's collision boxes, else of its visual boxes, in the link frame; None if none."""
    for shapes in (link.collisions, link.visuals):
        boxes = [(s.origin, s.geometry.box) for s in shapes if s.geometry.box is not None]
        if boxes:
            return np.vstack([box_corners(origin, box.size) for origin, box in boxes])
    return None


def _add_sole_frames(model: pin.Model, urdf: urdf_tree.URDF, mapping: dict[str, str], explicit: set[str]) -> None:
    """Add toe and heel frames from the foot's box where the URDF has neither and the mapping names neither.

    The points are the box's front-bottom and back-bottom edges at q = 0 (``sole_edges``), in world axes.
    """
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    for side in SIDES:
        roles = (f"{side}_toe", f"{side}_heel")
        foot = mapping[f"{side}_foot"]
        if any(model.existFrame(mapping[r]) or r in explicit for r in roles) or foot not in urdf.link_map:
            continue
        corners = _foot_boxes(urdf.link_map[foot])
        if corners is None or not model.existFrame(foot):
            continue
        foot_id = model.getFrameId(foot)
        frame = model.frames[foot_id]
        rotation = data.oMf[foot_id].rotation
        for role, point in zip(roles, sole_edges(corners @ rotation.T), strict=True):
            placement = frame.placement * pin.SE3(np.eye(3), rotation.T @ point)
            model.addFrame(pin.Frame(mapping[role], frame.parentJoint, foot_id, placement, pin.FrameType.OP_FRAME),
                           False)


def _frame(model: pin.Model, name: str, role: str, hint: str = "") -> int:
    if not model.existFrame(name):
        raise FrameNotFound(name, role, [f.name for f in model.frames if f.name != "universe"], hint)
    return int(model.getFrameId(name))


SOLE_HINT = ("; or, with neither toe nor heel in the URDF nor in the mapping, give the foot link a <box> collision; "
             "or reduce a 3D humanoid with biped-gaits reduce, which reads soles from any geometry")
"""How else a missing toe or heel can be given (``FrameNotFound``'s hint)."""


def _joint_index(model: pin.Model, name: str, role: str) -> int:
    if not model.existJointName(name):
        raise FrameNotFound(name, role, [n for n in model.names if n != "universe" and n not in dict(BASE_JOINTS)])
    joint_id = model.getJointId(name)
    return int(model.joints[joint_id].idx_v)


def _planar(vector: np.ndarray) -> np.ndarray:
    return np.array([vector[0], vector[2]])


def _angle(vector: np.ndarray) -> float:
    """Angle of a planar direction in the convention of ``Leg`` (0 straight down, positive backward)."""
    return math.atan2(-vector[0], -vector[1])


def _leg(model: pin.Model, data: pin.Data, side: str, names: dict[str, str]) -> Leg:
    idx = {role: _joint_index(model, names[f"{side}_{role}"], f"{side} {role} joint") for role in JOINT_ROLES}
    frames = {role: _frame(model, names[f"{side}_{role}"], f"{side} {role}", "" if role == "foot" else SOLE_HINT)
              for role in POINT_ROLES}
    pin.forwardKinematics(model, data, pin.neutral(model))
    pin.updateFramePlacements(model, data)

    def joint_point(role: str) -> np.ndarray:
        joint_id = model.getJointId(names[f"{side}_{role}"])
        return _planar(data.oMi[joint_id].translation)

    hip, knee, ankle = joint_point("hip"), joint_point("knee"), joint_point("ankle")
    toe = _planar(data.oMf[frames["toe"]].translation)
    heel = _planar(data.oMf[frames["heel"]].translation)
    return Leg(
        side=side, hip=idx["hip"], knee=idx["knee"], ankle=idx["ankle"],
        foot_frame=frames["foot"], toe_frame=frames["toe"], heel_frame=frames["heel"],
        hip_point=hip, thigh=float(np.linalg.norm(knee - hip)), shank=float(np.linalg.norm(ankle - knee)),
        thigh_angle0=_angle(knee - hip), shank_angle0=_angle(ankle - knee),
        toe_from_ankle=toe - ankle, heel_from_ankle=heel - ankle,
    )


def _check_feet(name: str, legs: dict[str, Leg]) -> None:
    for leg in legs.values():
        if abs(leg.toe_from_ankle[1] - leg.heel_from_ankle[1]) > 1e-9 or leg.toe_length <= -leg.heel_length:
            raise RobotDescriptionError(
                f"{name}: at q = 0 the {leg.side} foot is not flat with the toe ahead of the heel "
                f"(toe {leg.toe_from_ankle}, heel {leg.heel_from_ankle} from the ankle, m); put the toe and "
                "heel frames at the same height, the toe forward (+x)"
            )


def leg_quantities(model: pin.Model, leg: Leg) -> dict[str, np.ndarray]:
    """What must be equal for identical legs, by name (with its SI unit).

    Lengths, zero-pose angles, sole points; masses, mass centres (from the proximal joint) and inertias about y
    at the mass centre of femur, tibia and foot; limits and armature of hip, knee and ankle.
    """
    out = {
        "thigh length (m)": np.array([leg.thigh]), "shank length (m)": np.array([leg.shank]),
        "zero-pose segment angles (rad)": np.array([leg.thigh_angle0, leg.shank_angle0]),
        "toe and heel from the ankle (m)": np.concatenate([leg.toe_from_ankle, leg.heel_from_ankle]),
    }
    for segment, index in zip(("femur", "tibia", "foot"), leg.joints, strict=True):
        joint = next(j for j in range(1, model.njoints) if model.joints[j].idx_v == index)
        inertia = model.inertias[joint]
        out[f"{segment} mass (kg)"] = np.array([inertia.mass])
        out[f"{segment} mass centre (m)"] = _planar(inertia.lever)
        out[f"{segment} inertia (kg m²)"] = np.array([inertia.inertia[1, 1]])
    for role, index in zip(JOINT_ROLES, leg.joints, strict=True):
        out[f"{role} limits (N m, rad/s, rad)"] = np.array([model.effortLimit[index], model.velocityLimit[index],
                                                            model.lowerPositionLimit[index],
                                                            model.upperPositionLimit[index]])
        out[f"{role} armature (kg m²)"] = np.array([model.armature[index]])
    return out


def _check_symmetry(name: str, model: pin.Model, legs: dict[str, Leg]) -> None:
    """Warn, naming every quantity that differs, when the left and right legs are not identical."""
    left, right = (leg_quantities(model, legs[side]) for side in SIDES)
    differ = [f"{key}: left {np.round(left[key], 6).tolist()}, right {np.round(right[key], 6).tolist()}"
              for key in left if np.abs(left[key] - right[key]).max() > SYMMETRY_TOLERANCE]
    if differ:
        warnings.warn(f"{name}: the legs differ in " + "; ".join(differ) + ". The periodic gait exchanges the legs "
                      "and assumes they are identical: make them mirror images", RobotDescriptionWarning, stacklevel=3)


def _build_model(path: Path, xml: str) -> pin.Model:
    """The URDF's links on the planar base ``BASE_JOINTS`` (q = x, z, pitch, then the URDF's joints)."""
    try:
        links = pin.buildModelFromXML(xml)
    except (RuntimeError, ValueError) as error:
        raise RobotDescriptionError(f"{path}: Pinocchio cannot read it ({error})") from error
    base, parent = pin.Model(), 0
    for name, joint in BASE_JOINTS:
        parent = base.addJoint(parent, joint(), pin.SE3.Identity(), name)
        frame = base.addJointFrame(parent)
    model = pin.appendModel(base, links, frame, pin.SE3.Identity())
    if model.nq != 9 or model.nv != 9:
        raise RobotDescriptionError(
            f"{path}: {model.nv - 3} moving joints; a planar biped has exactly six (hip, knee, ankle per leg)"
        )
    return model


def _armature(model: pin.Model, sidecar: dict, joint_names: list[str]) -> np.ndarray:
    armature = np.zeros(model.nv)
    for joint, value in sidecar.get("armature", {}).items():
        if not model.existJointName(joint):
            raise FrameNotFound(joint, "joint with an armature", joint_names)
        armature[model.joints[model.getJointId(joint)].idx_v] = float(value)
    return armature


def load_robot(name_or_path: str | Path = "table3", names: dict[str, str] | None = None) -> Biped:
    """Load a biped: a shipped robot by name (``table3``, ``phema``, ``rabbit``, ``talos_sagittal``) or a URDF.

    A ``NAME.toml`` beside the URDF may give ``friction`` (Coulomb μ), an ``[armature]`` table (kg m² per joint
    name) and a ``[names]`` table (role = URDF name, as ``names``). Where the URDF lacks them, the toe and heel
    are derived from the foot's box (``sole_edges``: front-bottom and back-bottom edges at q = 0), and joint
    limits are defaulted (``default_limits``) with a warning; a mesh file that cannot be found and legs that
    are not identical are warnings too.

    Args:
        name_or_path: shipped robot name or path of a planar biped's ``.urdf`` file.
        names: roles to URDF names for a URDF that does not use the shipped convention (see
            ``default_names``); they override the sidecar's ``[names]``; roles given nowhere keep their default.

    Raises:
        UnknownRobot, RobotDescriptionError, NotABiped, NonPlanarJoint, FrameNotFound, InvalidInertia.

    """
    path, robot_name, as_given = _resolve(name_or_path)
    sidecar = read_sidecar(path)
    mapping, explicit = role_names(sidecar, names, str(path))
    urdf = check_urdf(path, mapping["torso"])
    _check_roles(urdf, mapping)
    warn_missing_meshes(urdf, path)
    description = planar_description(path, urdf, mapping)
    model = _build_model(path, description)
    _add_sole_frames(model, urdf, mapping, explicit)
    data = model.createData()
    legs = {side: _leg(model, data, side, mapping) for side in SIDES}
    _check_feet(robot_name, legs)
    joint_names = [str(name) for name in model.names[1 + len(BASE_JOINTS):]]
    model.armature = _armature(model, sidecar, joint_names)
    _check_symmetry(robot_name, model, legs)
    return Biped(
        name=robot_name, urdf=as_given, model=model, legs=legs, joint_names=joint_names,
        torque_limit=np.array(model.effortLimit[3:], dtype=float),
        velocity_limit=np.array(model.velocityLimit[3:], dtype=float),
        lower=np.array(model.lowerPositionLimit[3:], dtype=float),
        upper=np.array(model.upperPositionLimit[3:], dtype=float),
        friction=float(sidecar.get("friction", DEFAULT_FRICTION)), description=description,
        names=dict(names or {}), urdf_sha256=file_sha256(path),
    )


def file_sha256(path: Path) -> str:
    """SHA-256 of a file's bytes, hexadecimal."""
    return hashlib.sha256(path.read_bytes()).hexdigest()
