"""biped_gaits: optimal cyclic walking gaits of planar bipeds with feet, on Pinocchio.

The five calls of a session: ``load_robot``, ``optimize`` (one gait at one speed, a ``GaitResult``),
``sweep`` (gaits over speeds into a resumable directory), ``check_result`` (re-check a result from its URDF),
and ``GaitProblem`` (the nonlinear program itself, for another solver).
"""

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
from .optimize import optimize
from .problem import GaitProblem
from .result import GaitResult
from .sweep import sweep
from .verify import check_result

__all__ = [
    "Biped",
    "BipedGaitsError",
    "FrameNotFound",
    "GaitError",
    "GaitProblem",
    "GaitResult",
    "InvalidInertia",
    "InvalidInput",
    "NonPlanarJoint",
    "NotABiped",
    "ResultFileError",
    "RobotDescriptionError",
    "UnknownGait",
    "UnknownRobot",
    "check_result",
    "load_robot",
    "optimize",
    "shipped_robots",
    "sweep",
]
