"""biped_gaits: optimal cyclic walking gaits of planar bipeds with feet, on Pinocchio."""

from .biped import Biped, load_robot, shipped_robots
from .errors import (
    BipedGaitsError,
    FrameNotFound,
    GaitError,
    InvalidInertia,
    InvalidInput,
    NonPlanarJoint,
    NotABiped,
    ResultFileError,
    RobotDescriptionError,
    UnknownGait,
    UnknownRobot,
)

__all__ = [
    "Biped",
    "BipedGaitsError",
    "FrameNotFound",
    "GaitError",
    "InvalidInertia",
    "InvalidInput",
    "NonPlanarJoint",
    "NotABiped",
    "ResultFileError",
    "RobotDescriptionError",
    "UnknownGait",
    "UnknownRobot",
    "load_robot",
    "shipped_robots",
]
