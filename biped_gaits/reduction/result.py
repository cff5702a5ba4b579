"""What a reduction found and wrote: the planar biped, its kept joints and where each comes from."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..robot.planar_urdf import PlanarBiped
from .soles import Sole
from .source import Source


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
