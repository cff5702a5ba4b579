"""The robot: a planar biped loaded from URDF into Pinocchio with a planar floating base.

Coordinates (DESIGN.md section 2): ``q = [x, z, pitch, six joints]``, ``nq = nv = 9``; the base is the torso
at the hips, ``pitch`` its rotation about +y (positive leans forward). World x forward, z up, gravity −9.81
along z. Every joint turns about +y, so a positive hip angle swings the leg backward and a positive knee
angle bends the knee (the shank swings backward).
"""

from __future__ import annotations

import math
import tomllib
import warnings
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np
import pinocchio as pin

from .errors import FrameNotFound, RobotDescriptionError, UnknownRobot
from .urdf_checks import check_urdf

SIDES = ("left", "right")
JOINT_ROLES = ("hip", "knee", "ankle")
POINT_ROLES = ("foot", "toe", "heel")
BASE_JOINT = "planar_base"
DEFAULT_FRICTION = 2.0 / 3.0
"""Coulomb friction coefficient used when a robot's sidecar gives none (the paper's μ, section 4.1)."""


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
    data: pin.Data = field(init=False, repr=False)
    mass: float = field(init=False)
    exchange_index: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.data = self.model.createData()
        self.mass = float(sum(inertia.mass for inertia in self.model.inertias))
        index = np.arange(self.model.nv)
        left, right = self.legs["left"], self.legs["right"]
        index[left.joints], index[right.joints] = right.joints, left.joints
        self.exchange_index = index

    @property
    def armature(self) -> np.ndarray:
        """Rotor inertias at the six joints, kg m² (``model.armature[3:]``)."""
        return np.asarray(self.model.armature[3:], dtype=float).copy()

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
    """Read ``NAME.toml`` beside ``NAME.urdf`` (armature, friction); an empty dict when there is none."""
    sidecar = urdf_path.with_suffix(".toml")
    if not sidecar.is_file():
        return {}
    try:
        return tomllib.loads(sidecar.read_text())
    except tomllib.TOMLDecodeError as error:
        raise RobotDescriptionError(f"{sidecar}: not valid TOML ({error}); fix the file or remove it") from error


def _frame(model: pin.Model, name: str, role: str) -> int:
    if not model.existFrame(name):
        raise FrameNotFound(name, role, [f.name for f in model.frames if f.name != "universe"])
    return int(model.getFrameId(name))


def _joint_index(model: pin.Model, name: str, role: str) -> int:
    if not model.existJointName(name):
        raise FrameNotFound(name, role, [n for n in model.names if n not in ("universe", BASE_JOINT)])
    joint_id = model.getJointId(name)
    return int(model.joints[joint_id].idx_v)


def _planar(vector: np.ndarray) -> np.ndarray:
    return np.array([vector[0], vector[2]])


def _angle(vector: np.ndarray) -> float:
    """Angle of a planar direction in the convention of ``Leg`` (0 straight down, positive backward)."""
    return math.atan2(-vector[0], -vector[1])


def _leg(model: pin.Model, data: pin.Data, side: str, names: dict[str, str]) -> Leg:
    idx = {role: _joint_index(model, names[f"{side}_{role}"], f"{side} {role} joint") for role in JOINT_ROLES}
    frames = {role: _frame(model, names[f"{side}_{role}"], f"{side} {role}") for role in POINT_ROLES}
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


def _check_geometry(name: str, legs: dict[str, Leg]) -> None:
    for leg in legs.values():
        if abs(leg.toe_from_ankle[1] - leg.heel_from_ankle[1]) > 1e-9 or leg.toe_length <= -leg.heel_length:
            raise RobotDescriptionError(
                f"{name}: at q = 0 the {leg.side} foot is not flat with the toe ahead of the heel "
                f"(toe {leg.toe_from_ankle}, heel {leg.heel_from_ankle} from the ankle, m); put the toe and "
                "heel frames at the same height, the toe forward (+x)"
            )
    left, right = legs["left"], legs["right"]
    for attribute in ("thigh", "shank", "thigh_angle0", "shank_angle0"):
        if not math.isclose(getattr(left, attribute), getattr(right, attribute), abs_tol=1e-9):
            warnings.warn(f"{name}: the legs differ in {attribute}; the gait assumes identical legs",
                          stacklevel=3)


def load_robot(name_or_path: str | Path = "table3", names: dict[str, str] | None = None) -> Biped:
    """Load a biped: a shipped robot by name (``table3``, ``phema``, ``rabbit``) or a planar URDF by path.

    Args:
        name_or_path: shipped robot name or path of a ``.urdf`` file. A ``NAME.toml`` beside the URDF may give
            ``friction`` and an ``[armature]`` table (kg m² per joint name).
        names: roles to URDF names for a URDF that does not use the shipped convention (see
            ``default_names``); roles not given keep their default name.

    Raises:
        UnknownRobot, RobotDescriptionError, NonPlanarJoint, FrameNotFound, InvalidInertia.

    """
    path, robot_name, as_given = _resolve(name_or_path)
    mapping = default_names() | (names or {})
    check_urdf(path, mapping["torso"])
    base = pin.JointModelComposite(3)
    for axis in (pin.JointModelPX(), pin.JointModelPZ(), pin.JointModelRY()):
        base.addJoint(axis)
    try:
        model = pin.buildModelFromUrdf(str(path), base, BASE_JOINT)
    except (RuntimeError, ValueError) as error:
        raise RobotDescriptionError(f"{path}: Pinocchio cannot read it ({error})") from error
    if model.nq != 9 or model.nv != 9:
        raise RobotDescriptionError(
            f"{path}: {model.nv - 3} moving joints; a planar biped has exactly six (hip, knee, ankle per leg)"
        )
    data = model.createData()
    legs = {side: _leg(model, data, side, mapping) for side in SIDES}
    _check_geometry(robot_name, legs)
    joint_ids = [model.getJointId(n) for n in model.names[2:]]
    joint_names = [str(model.names[j]) for j in joint_ids]

    sidecar = read_sidecar(path)
    armature = np.zeros(model.nv)
    for joint, value in sidecar.get("armature", {}).items():
        if not model.existJointName(joint):
            raise FrameNotFound(joint, "joint with an armature", joint_names)
        armature[model.joints[model.getJointId(joint)].idx_v] = float(value)
    model.armature = armature
    return Biped(
        name=robot_name, urdf=as_given, model=model, legs=legs, joint_names=joint_names,
        torque_limit=np.array(model.effortLimit[3:], dtype=float),
        velocity_limit=np.array(model.velocityLimit[3:], dtype=float),
        lower=np.array(model.lowerPositionLimit[3:], dtype=float),
        upper=np.array(model.upperPositionLimit[3:], dtype=float),
        friction=float(sidecar.get("friction", DEFAULT_FRICTION)),
    )
