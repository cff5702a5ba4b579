"""Exception types: one root, one subclass per thing a user can get wrong.

Every message says what is wrong and how to fix it; the exceptions carry the data behind the message.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any


class BipedGaitsError(Exception):
    """Root of every error raised by biped_gaits."""


class RobotDescriptionError(BipedGaitsError):
    """The robot description (URDF, its sidecar or the name mapping) cannot be used."""


class UnknownRobot(RobotDescriptionError):
    """A robot name that is neither a shipped robot nor a URDF file."""

    def __init__(self, name: str, available: Sequence[str]):
        self.name = name
        self.available = list(available)
        super().__init__(
            f"unknown robot '{name}': give one of {', '.join(self.available)} or the path of a .urdf file"
        )


class NonPlanarJoint(RobotDescriptionError):
    """A joint that does not turn about the pitch axis y, or moves a link out of the sagittal plane."""

    def __init__(self, joint: str, axis: Sequence[float], detail: str):
        self.joint = joint
        self.axis = list(axis)
        super().__init__(
            f"joint '{joint}' is not planar: {detail}. Every moving joint of a planar biped is revolute about "
            "+y (write <axis xyz=\"0 1 0\"/>) and no joint origin may roll or yaw (rpy = \"0 pitch 0\")"
        )


class NotABiped(RobotDescriptionError):
    """A kinematic tree that is not a torso carrying two legs of three revolute joints each."""


class ReductionError(RobotDescriptionError):
    """A humanoid that cannot be reduced to a sagittal biped as asked (legs, joints, forward direction, sole).

    The message names what was found and the option (``--legs``, ``--joints``, ``--forward``, ``--sole``) that fixes
    it.
    """


class FrameNotFound(RobotDescriptionError):
    """A link or frame the biped needs is not in the URDF."""

    def __init__(self, name: str, role: str, available: Sequence[str], hint: str = ""):
        self.name = name
        self.role = role
        self.available = sorted(available)
        super().__init__(
            f"no frame '{name}' ({role}) in the URDF; frames that exist: {', '.join(self.available)}. "
            f"Add it as a massless link on a fixed joint, or map the role to an existing name{hint}"
        )


class InvalidInertia(RobotDescriptionError):
    """A link whose mass is not positive or whose inertia tensor is not positive definite."""

    def __init__(self, link: str, detail: str):
        self.link = link
        super().__init__(f"link '{link}': {detail}; give it a positive <mass> and a positive definite <inertia>")


class GaitError(BipedGaitsError):
    """A gait request that cannot be set up (unknown gait, bad speed, bad option)."""


class UnknownGait(GaitError):
    """A gait number outside 1..6."""

    def __init__(self, gait: Any):
        self.gait = gait
        super().__init__(f"unknown gait {gait!r}: give an integer from 1 to 6 (Table 1 of the paper)")


class InvalidInput(GaitError):
    """A numeric input that is NaN, infinite or out of its range."""


class BipedGaitsWarning(UserWarning):
    """Root of every warning of biped_gaits: something done with a default or in spite of a doubt."""


class RobotDescriptionWarning(BipedGaitsWarning):
    """The robot description loads, with a default filled in or something ignored (limits, meshes, legs)."""


class ResultFileError(BipedGaitsError):
    """A result file that cannot be read or has the wrong schema."""


class DiskFull(BipedGaitsError):
    """A file that could not be written for want of room (the disk or the quota is full); nothing of it is left.

    Attributes:
        path: the file that was being written.
        detail: the system's word for it (``No space left on device``).
    """

    def __init__(self, path: str, detail: str = "No space left on device"):
        self.path = path
        self.detail = detail
        folder = os.path.dirname(os.path.abspath(path))
        super().__init__(f"no space left on the disk of '{folder}' (the file system at {_mount_point(folder)}; "
                         f"{detail}, writing {os.path.basename(path)}): free some space there")

    def __reduce__(self) -> tuple[Any, ...]:
        """Pickled as its path and detail (a worker process's error reaches the parent whole)."""
        return type(self), (self.path, self.detail)


def _mount_point(folder: str) -> str:
    """The mount point of the file system that holds ``folder``."""
    while not os.path.ismount(folder) and os.path.dirname(folder) != folder:
        folder = os.path.dirname(folder)
    return folder


class SweepStopped(BipedGaitsError):
    """A sweep that could not go on: its Dask cluster was lost, or the sweep a worker wrote for has ended.

    What is stored stays; the same sweep with ``--resume`` continues from it.
    """
