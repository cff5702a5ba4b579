"""biped_gaits: optimal cyclic walking gaits of planar bipeds with feet, on Pinocchio.

The calls of a session: ``load_robot``, ``optimize`` (one gait at one speed, a ``GaitResult``),
``sweep`` (gaits over speeds into a resumable directory), ``check_result`` (re-check a result from its URDF),
``explain`` (what limits an optimal gait, and what each limit costs), and ``GaitProblem`` (the nonlinear program
itself, for another solver).

The names are imported when first used (Pinocchio and SciPy take most of a second), so ``import biped_gaits``
and the command line's ``--help`` start at once. ``biped_gaits.optimize`` is the function, also after
``import biped_gaits.optimize`` (its module); ``biped_gaits.sweep`` is defined in ``biped_gaits.sweeps``,
``biped_gaits.explain`` in ``biped_gaits.explanations``.
``dir(biped_gaits)`` lists the API alone (``__all__``).
"""

from __future__ import annotations

import importlib
import sys
import types
from typing import TYPE_CHECKING, Any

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

if TYPE_CHECKING:
    from .biped import Biped, load_robot, shipped_robots
    from .explanations import explain
    from .optimize import optimize
    from .problem import GaitProblem
    from .result import GaitResult
    from .sweeps import sweep
    from .verify import check_result

LAZY = {"Biped": "biped", "load_robot": "biped", "shipped_robots": "biped", "optimize": "optimize",
        "GaitProblem": "problem", "GaitResult": "result", "sweep": "sweeps", "check_result": "verify",
        "explain": "explanations"}
"""The root API imported on first use: name to the module that defines it."""

__all__ = [
    "Biped",
    "BipedGaitsError",
    "BipedGaitsWarning",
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


def __getattr__(name: str) -> Any:
    """Import a name of ``LAZY`` from its module on first use."""
    if name not in LAZY:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{LAZY[name]}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)


class _Package(types.ModuleType):
    """The package, whose function ``optimize`` stays itself when its module ``biped_gaits.optimize`` is imported.

    Importing a submodule sets the package's attribute of that name to the module (``import biped_gaits.optimize``
    would make ``biped_gaits.optimize`` the module); here it is set to the module's function of the same name.
    """

    def __setattr__(self, name: str, value: Any) -> None:
        if isinstance(value, types.ModuleType) and LAZY.get(name) == name:
            value = getattr(value, name)
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package
