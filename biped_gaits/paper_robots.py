"""The paper's three robots (Tables 3 and 4) and the generator of their planar URDFs.

This module is the one place where the published parameters live. ``python -m biped_gaits.paper_robots``
rewrites ``urdf/*.urdf`` and ``urdf/*.toml`` from it; a test checks that the committed files are what it
generates.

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
* **Joint ranges** (the paper gives none; DESIGN.md asks for them): hip ±90°, knee 0 to 140° bending one
  way (the shank swings backward: positive rotation about +y), ankle ±60°.
* **Friction** μ = 2/3 (section 4.1) for all three robots; **armature** (rotor inertia reflected at the
  joint) from the "actuator inertia" row, so only Rabbit's knees and hips have one (0.83 kg m²).
* The two hips sit at the torso origin, 0.1 m apart along y for display only: a y offset changes nothing in
  the planar dynamics.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

JOINTS = ("hip", "knee", "ankle")
SIDES = ("left", "right")
HIP_HALF_WIDTH = 0.05
"""Lateral (y) offset of each hip from the torso origin, m (display only)."""
JOINT_RANGES = {"hip": (-math.pi / 2, math.pi / 2), "knee": (0.0, math.radians(140.0)), "ankle": (-1.0472, 1.0472)}
"""Joint position limits, rad (lower, upper)."""
FRICTION = 2.0 / 3.0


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

_COLORS = {"torso": "0.20 0.45 0.80 1", "left": "0.85 0.35 0.15 1", "right": "0.95 0.70 0.20 1"}


def _inertial(mass: float, inertia: float, x: float, z: float) -> str:
    return (
        f'    <inertial>\n      <origin xyz="{x:.6g} 0 {z:.6g}" rpy="0 0 0"/>\n      <mass value="{mass:.6g}"/>\n'
        f'      <inertia ixx="{inertia:.6g}" ixy="0" ixz="0" iyy="{inertia:.6g}" iyz="0" izz="{inertia:.6g}"/>\n'
        "    </inertial>\n"
    )


def _box(size: tuple[float, float, float], center: tuple[float, float, float], color: str, material: str) -> str:
    geometry = f'<geometry><box size="{size[0]:.6g} {size[1]:.6g} {size[2]:.6g}"/></geometry>'
    origin = f'<origin xyz="{center[0]:.6g} {center[1]:.6g} {center[2]:.6g}" rpy="0 0 0"/>'
    return (
        f"    <visual>\n      {origin}\n      {geometry}\n"
        f'      <material name="{material}"><color rgba="{color}"/></material>\n    </visual>\n'
        f"    <collision>\n      {origin}\n      {geometry}\n    </collision>\n"
    )


def _joint(name: str, parent: str, child: str, xyz: tuple[float, float, float], kind: str, limit: str = "") -> str:
    axis = '    <axis xyz="0 1 0"/>\n' if kind == "revolute" else ""
    return (
        f'  <joint name="{name}" type="{kind}">\n    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
        f'    <origin xyz="{xyz[0]:.6g} {xyz[1]:.6g} {xyz[2]:.6g}" rpy="0 0 0"/>\n{axis}{limit}  </joint>\n'
    )


def urdf_text(robot: PaperRobot) -> str:
    """The planar URDF of a paper robot (root link ``torso`` at the hips, all joints about +y)."""
    width = 0.04
    t, f, s, ft = robot.torso, robot.femur, robot.tibia, robot.foot
    out = [
        '<?xml version="1.0"?>\n',
        f"<!-- Generated by `python -m biped_gaits.paper_robots` from the paper's {robot.description}. "
        "Do not edit: change biped_gaits/paper_robots.py and regenerate. -->\n",
        f'<robot name="{robot.name}">\n',
        '  <link name="torso">\n',
        _inertial(t.mass, t.inertia, 0.0, t.com),
        _box((0.12, 0.2, t.length), (0.0, 0.0, t.length / 2), _COLORS["torso"], "torso"),
        "  </link>\n",
    ]
    for side in SIDES:
        y = HIP_HALF_WIDTH if side == "left" else -HIP_HALF_WIDTH
        color = _COLORS[side]
        links = [
            (f"{side}_femur", _inertial(f.mass, f.inertia, 0.0, -f.com)
             + _box((width, width, f.length), (0, 0, -f.length / 2), color, side)),
            (f"{side}_tibia", _inertial(s.mass, s.inertia, 0.0, -s.com)
             + _box((width, width, s.length), (0, 0, -s.length / 2), color, side)),
            (f"{side}_foot", _inertial(robot.foot_link.mass, robot.foot_link.inertia, robot.foot_link.com, -ft.h_p / 2)
             + _box((ft.l_d + ft.l_g, 0.08, ft.h_p), ((ft.l_d - ft.l_g) / 2, 0, -ft.h_p / 2), color, side)),
            (f"{side}_toe", ""),
            (f"{side}_heel", ""),
        ]
        out += [f'  <link name="{name}">\n{body}  </link>\n' for name, body in links]
        chain = [
            ("hip", "torso", f"{side}_femur", (0.0, y, 0.0)),
            ("knee", f"{side}_femur", f"{side}_tibia", (0.0, 0.0, -f.length)),
            ("ankle", f"{side}_tibia", f"{side}_foot", (0.0, 0.0, -s.length)),
        ]
        for joint, parent, child, xyz in chain:
            lower, upper = JOINT_RANGES[joint]
            motor = robot.motors[joint]
            limit = (
                f'    <limit lower="{lower:.6g}" upper="{upper:.6g}" effort="{motor.torque:.6g}" '
                f'velocity="{motor.velocity:.6g}"/>\n'
            )
            out.append(_joint(f"{side}_{joint}", parent, child, xyz, "revolute", limit))
        out.append(_joint(f"{side}_toe_joint", f"{side}_foot", f"{side}_toe", (ft.l_d, 0.0, -ft.h_p), "fixed"))
        out.append(_joint(f"{side}_heel_joint", f"{side}_foot", f"{side}_heel", (-ft.l_g, 0.0, -ft.h_p), "fixed"))
    out.append("</robot>\n")
    return "".join(out)


def sidecar_text(robot: PaperRobot) -> str:
    """The TOML file beside the URDF with what a URDF cannot carry: armature and friction."""
    lines = [
        f"# What {robot.name}.urdf cannot carry. Generated by `python -m biped_gaits.paper_robots`.",
        "",
        "# Ground friction coefficient (Coulomb), dimensionless.",
        f"friction = {FRICTION:.10g}",
        "",
        "# Rotor inertia reflected at each joint (\"armature\"), kg m^2; it enters the joint's diagonal of M.",
        "[armature]",
    ]
    lines += [f"{side}_{joint} = {robot.motors[joint].armature:.6g}" for side in SIDES for joint in JOINTS]
    return "\n".join(lines) + "\n"


def write_all(directory: Path) -> list[Path]:
    """Write every paper robot's URDF and sidecar into ``directory``; return the paths written."""
    written = []
    for robot in PAPER_ROBOTS.values():
        for path, text in ((directory / f"{robot.name}.urdf", urdf_text(robot)),
                           (directory / f"{robot.name}.toml", sidecar_text(robot))):
            path.write_text(text)
            written.append(path)
    return written


if __name__ == "__main__":
    for written_path in write_all(Path(__file__).resolve().parents[1] / "urdf"):
        print(written_path)
