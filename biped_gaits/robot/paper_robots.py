"""The paper's three robots (Tables 3 and 4) and the generator of their planar URDFs.

This module is the one place where the published parameters live. ``python -m biped_gaits.robot.paper_robots``
rewrites ``urdf/*.urdf`` and ``urdf/*.toml`` from it; a test checks that the committed files are what it
generates. An editable install serves these data files from the copies it made, as a wheel does: run
``pip install -e .`` again after regenerating them.

Choices where the paper is silent (they apply to all three robots):

* **Mass-centre positions** (the "mass centre position" row, the distance ``s_i`` of the paper's figure 3)
  are measured along each link *from its proximal joint*: the femur's from the hip, the tibia's from the
  knee, the torso's upward from the hip.
* **The foot's mass centre** is ``s_foot`` ahead of the ankle axis and half-way down to the sole
  (``h_p / 2`` below the ankle).
* **Inertias** are about the link's mass centre and about the pitch axis ``y``. The URDF also needs
  ``ixx`` and ``izz``; they are set equal to ``iyy`` (a physically valid tensor that planar motion never
  uses).
* **Sole points**: the toe is ``l_d`` ahead of and the heel ``l_g`` behind the ankle, both ``h_p`` below it.
  For Rabbit, ``l_d + l_g = 0.25 m`` while the table gives a foot length of 0.21 m; the foot
  characteristics row is the one used.
* **Joint ranges** (the paper gives none; DESIGN.md asks for them): hip ±90°, knee 6° to 140° bending one
  way (the shank swings backward: positive rotation about +y), ankle ±60°. The knee never stretches fully:
  no real biped runs its knees into full extension, the paper's arccos parametrization of the hip is singular
  there, and with the clearance along the ground the impact gaits otherwise land at straight-knee optima far
  cheaper than the paper's (table3's gait 1 at 0.5 m/s: 278 N² m s with straight knees, the paper 697). A
  user restores 0° with ``GaitOptions(joint_ranges=PRESETS["straight-knees"])`` or ``--preset straight-knees``.
* **Friction** μ = 2/3 (section 4.1) for all three robots; **armature** (rotor inertia reflected at the
  joint) from the "actuator inertia" row, so only Rabbit's knees and hips have one (0.83 kg m²).
* The two hips sit at the torso origin, 0.1 m apart along y for display only: a y offset changes nothing in
  the planar dynamics.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from .planar_urdf import Body, Box, JointLimits, PlanarBiped, write

JOINTS = ("hip", "knee", "ankle")
HIP_HALF_WIDTH = 0.05
"""Lateral (y) offset of each hip from the torso origin, m (display only)."""
JOINT_RANGES = {"hip": (-math.pi / 2, math.pi / 2), "knee": (math.radians(6.0), math.radians(140.0)),
                "ankle": (-1.0472, 1.0472)}
"""Joint position limits, rad (lower, upper)."""
FRICTION = 2.0 / 3.0
HEADLINE_SPEEDS = {1: 0.5, 2: 0.4, 3: 0.7, 4: 1.2, 5: 1.2, 6: 1.2}
"""The paper's reference case of each gait on table3: gait -> speed, m/s (the headline cases of the benchmarks)."""
SHIPPED_GENERATOR = "biped_gaits.paper_robots"
"""The generator the shipped files' header names: this module's name when they were first written. A result file
records its URDF's SHA-256, and ``check`` and a sweep's resume refuse a URDF that differs, so the shipped bytes
stay as they were when the module moved to ``biped_gaits.robot.paper_robots`` (run that to regenerate them)."""


@dataclass(frozen=True)
class Link:
    """A rigid link of the paper's tables.

    Attributes:
        length: joint-to-joint length, m (for the foot, unused: see ``Foot``).
        mass: kg.
        inertia: about the mass centre and the pitch axis, kg m².
        com: mass-centre distance from the proximal joint, m.

    """

    length: float
    mass: float
    inertia: float
    com: float


@dataclass(frozen=True)
class Foot:
    """Sole geometry: ankle height ``h_p`` above the sole, toe ``l_d`` ahead, heel ``l_g`` behind (m)."""

    h_p: float
    l_d: float
    l_g: float


@dataclass(frozen=True)
class Actuator:
    """One motor: peak torque (N m), peak velocity (rad/s), rotor inertia at the joint (kg m²)."""

    torque: float
    velocity: float
    armature: float


@dataclass(frozen=True)
class PaperRobot:
    """A robot of Table 3 or Table 4."""

    name: str
    description: str
    foot_link: Link
    femur: Link
    tibia: Link
    torso: Link
    foot: Foot
    motors: dict[str, Actuator]


PAPER_ROBOTS: dict[str, PaperRobot] = {
    "table3": PaperRobot(
        name="table3",
        description="Table 3: human-sized planar humanoid",
        foot_link=Link(0.21, 2.3, 0.01, 0.05),
        femur=Link(0.3, 1.7, 0.022, 0.13),
        tibia=Link(0.3, 2.0, 0.025, 0.15),
        torso=Link(0.7, 44.0, 2.53, 0.31),
        foot=Foot(h_p=0.1, l_d=0.12, l_g=0.09),
        motors={
            "ankle": Actuator(130.0, 5.0, 0.0),
            "knee": Actuator(170.0, 4.0, 0.0),
            "hip": Actuator(150.0, 4.4, 0.0),
        },
    ),
    "phema": PaperRobot(
        name="phema",
        description="Table 4: Phema humanoid, sagittal motion",
        foot_link=Link(0.20, 0.68, 0.002, 0.02),
        femur=Link(0.39, 2.19, 0.027, 0.22),
        tibia=Link(0.39, 5.0, 0.066, 0.22),
        torso=Link(0.4, 25.0, 1.03, 0.28),
        foot=Foot(h_p=0.06, l_d=0.13, l_g=0.07),
        motors={
            "ankle": Actuator(157.0, 4.3, 0.0),
            "knee": Actuator(108.0, 7.0, 0.0),
            "hip": Actuator(150.0, 2.7, 0.0),
        },
    ),
    "rabbit": PaperRobot(
        name="rabbit",
        description="Table 4: Rabbit with feet added",
        foot_link=Link(0.21, 1.0, 0.012, 0.03),
        femur=Link(0.4, 3.2, 0.048, 0.13),
        tibia=Link(0.4, 6.8, 0.069, 0.16),
        torso=Link(0.62, 17.0, 1.89, 0.14),
        foot=Foot(h_p=0.08, l_d=0.2, l_g=0.05),
        motors={
            "ankle": Actuator(150.0, 4.2, 0.0),
            "knee": Actuator(150.0, 8.4, 0.83),
            "hip": Actuator(150.0, 8.4, 0.83),
        },
    ),
}

def planar(robot: PaperRobot) -> PlanarBiped:
    """The robot in the shipped convention (see the module's choices), ready for ``planar_urdf``."""
    f, s, t, foot, fl = robot.femur, robot.tibia, robot.torso, robot.foot, robot.foot_link
    limits = {joint: JointLimits(*JOINT_RANGES[joint], robot.motors[joint].torque, robot.motors[joint].velocity,
                                 robot.motors[joint].armature) for joint in JOINTS}
    return PlanarBiped(
        name=robot.name, generator=SHIPPED_GENERATOR, origin=f"the paper's {robot.description}",
        bodies={"torso": Body(t.mass, 0.0, t.com, t.inertia), "femur": Body(f.mass, 0.0, -f.com, f.inertia),
                "tibia": Body(s.mass, 0.0, -s.com, s.inertia),
                "foot": Body(fl.mass, fl.com, -foot.h_p / 2, fl.inertia)},
        thigh=f.length, shank=s.length, toe=(foot.l_d, -foot.h_p), heel=(-foot.l_g, -foot.h_p), limits=limits,
        friction=FRICTION, hip_half_width=HIP_HALF_WIDTH,
        torso_box=Box((0.12, 0.2, t.length), (0.0, 0.0, t.length / 2)),
        torso_color="0.20 0.45 0.80 1",
    )


def write_all(directory: Path) -> list[Path]:
    """Write every paper robot's URDF and sidecar into ``directory``; return the paths written."""
    return [path for robot in PAPER_ROBOTS.values() for path in write(directory, planar(robot))]


if __name__ == "__main__":
    for written_path in write_all(Path(__file__).resolve().parents[2] / "urdf"):
        print(written_path)
