"""The compiled evaluation core, ``biped_gaits.motion._core`` (C++ on Pinocchio, ``core/``), or the Python one.

The core evaluates each phase of a half step in one call (its samples, constraints and their tangents), the
transitions' constrained states and impact, the double-contact chart and the clearance (``docs/compiled_core.md``);
the Python functions beside each call are the readable reference that the tests hold the core to. Set the
environment variable ``BIPED_GAITS_EVALUATION=python`` (or call ``use("python")``) to evaluate with the
reference alone, for instance to compare the two.
"""

from __future__ import annotations

import os
from types import ModuleType
from typing import TYPE_CHECKING

from ..errors import InvalidInput

if TYPE_CHECKING:
    from ..robot.biped import Biped, Leg

VARIABLE = "BIPED_GAITS_EVALUATION"
"""The environment variable that selects the evaluation: ``compiled`` (the default) or ``python``."""
CHOICES = ("compiled", "python")

_choice = os.environ.get(VARIABLE, "compiled")


def use(choice: str) -> None:
    """Evaluate with ``"compiled"`` (the core) or ``"python"`` (the reference) from now on."""
    global _choice
    if choice not in CHOICES:
        raise InvalidInput(f"evaluation {choice!r}: choose one of {', '.join(CHOICES)} (environment {VARIABLE})")
    _choice = choice


def evaluation() -> str:
    """The evaluation in use: ``"compiled"`` or ``"python"``."""
    return _choice


def core() -> ModuleType | None:
    """The compiled core when it is the evaluation in use, else ``None``."""
    if _choice == "python":
        return None
    if _choice != "compiled":
        use(_choice)  # raises, naming the variable
    from . import _core  # type: ignore[attr-defined]

    return _core


def leg_geometry(leg: Leg) -> tuple:
    """A leg's indices and zero-pose geometry as the core reads them (``LegGeometry``, ``core/.../charts.hpp``)."""
    return (leg.hip, leg.knee, leg.ankle, leg.hip_point, leg.thigh, leg.shank, leg.thigh_angle0, leg.shank_angle0,
            leg.toe_from_ankle, leg.heel_from_ankle)


def limits(robot: Biped) -> tuple:
    """The robot's limits as the core's constraints read them (``Limits``, ``core/.../constraints/phase.hpp``)."""
    return (robot.torque_limit, robot.velocity_limit, robot.lower, robot.upper, robot.mass * robot.gravity,
            robot.friction)
