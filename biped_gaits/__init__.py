"""biped_gaits: optimal cyclic walking gaits of planar bipeds with feet, on Pinocchio.

The calls of a session: ``load_robot``, ``optimize`` (one gait at one speed, a ``GaitResult``),
``sweep`` (gaits over speeds into a resumable directory), ``check_result`` (re-check a result from its URDF),
``explain`` (what limits an optimal gait, and what each limit costs), and ``GaitProblem`` (the nonlinear program
itself, for another solver).

The package is a house of wings, each importing only those below it (``docs/architecture.md``): ``robot`` and
``reduction``, then ``motion`` (what a half step is and costs), ``solve`` (the problem, its starts, ``optimize``,
the result), ``audit`` and ``study`` (sweeps), and ``cli`` on top; ``optim`` (the SQP) and ``viz`` (figures,
playback) beside them.

The names are imported when first used (Pinocchio takes most of a second), so ``import biped_gaits`` and the
command line's ``--help`` start at once. ``dir(biped_gaits)`` lists the API alone (``__all__``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .errors import (
    BipedGaitsError,
    BipedGaitsWarning,
    FrameNotFound,
    GaitError,
    InvalidInertia,
    InvalidInput,
    NonPlanarJoint,
    NotABiped,
    ResultFileError,
    RobotDescriptionError,
    RobotDescriptionWarning,
    UnknownGait,
    UnknownRobot,
)
from .lazy import lazy_attributes

if TYPE_CHECKING:
    from .audit.verify import check_result
    from .options import GaitOptions
    from .robot.biped import Biped, load_robot, shipped_robots
    from .solve.explanations import explain
    from .solve.optimize import optimize
    from .solve.problem import GaitProblem
    from .solve.result import GaitResult
    from .study.sweeps import sweep

LAZY = {"Biped": "robot.biped", "load_robot": "robot.biped", "shipped_robots": "robot.biped",
        "optimize": "solve.optimize", "GaitProblem": "solve.problem", "GaitResult": "solve.result",
        "sweep": "study.sweeps", "check_result": "audit.verify", "explain": "solve.explanations",
        "GaitOptions": "options"}
"""The root API imported on first use: name to the module that defines it."""

__all__ = [
    "Biped",
    "BipedGaitsError",
    "BipedGaitsWarning",
    "FrameNotFound",
    "GaitError",
    "GaitOptions",
    "GaitProblem",
    "GaitResult",
    "InvalidInertia",
    "InvalidInput",
    "NonPlanarJoint",
    "NotABiped",
    "ResultFileError",
    "RobotDescriptionError",
    "RobotDescriptionWarning",
    "UnknownGait",
    "UnknownRobot",
    "check_result",
    "explain",
    "load_robot",
    "optimize",
    "shipped_robots",
    "sweep",
]


__getattr__ = lazy_attributes(__name__, LAZY)


def __dir__() -> list[str]:
    return sorted(__all__)

