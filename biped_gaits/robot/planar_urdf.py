"""Writing a planar biped in the shipped convention: a URDF and its TOML sidecar.

One writer for every generated robot (the paper's three in ``paper_robots``, the reduced Talos in
``reduction``): root link ``torso`` at the hips, ``{side}_femur``, ``{side}_tibia``, ``{side}_foot`` on
revolute joints ``{side}_hip``, ``{side}_knee``, ``{side}_ankle`` about +y, and massless ``{side}_toe``,
``{side}_heel`` links on fixed joints. At q = 0 the legs hang straight down and the feet are flat.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

SIDES = ("left", "right")
ROLES = ("hip", "knee", "ankle")
COLORS = {"left": "0.85 0.35 0.15 1", "right": "0.95 0.70 0.20 1"}
"""Display colours (RGBA) of the legs; the torso's is given per robot."""


@dataclass(frozen=True)
class Body:
    """A planar link: mass (kg), mass centre (x, z) from its proximal joint (m), inertia about y at it (kg m²)."""

    mass: float
    com_x: float
    com_z: float
    inertia: float


@dataclass(frozen=True)
class JointLimits:
    """A joint's range (rad), peak torque (N m), peak velocity (rad/s) and rotor inertia (kg m²)."""

    lower: float
    upper: float
    effort: float
    velocity: float
    armature: float = 0.0


@dataclass(frozen=True)
class Box:
    """A display box: size and centre (x, y, z) in the link frame, m."""

    size: tuple[float, float, float]
    center: tuple[float, float, float]


@dataclass(frozen=True)
class PlanarBiped:
    """Everything a generated planar biped's files hold.

    Attributes:
        name: robot name (file stem).
        generator: the module that writes it, e.g. ``biped_gaits.robot.paper_robots``.
        origin: what it was made from, for the header comment.
        bodies: ``torso`` (mass centre from the hips), ``femur`` (from the hip), ``tibia`` (from the knee),
            ``foot`` (from the ankle).
        thigh, shank: hip-to-knee and knee-to-ankle lengths, m.
        toe, heel: sole points (x, z) from the ankle, m.
        limits: by role (hip, knee, ankle).
        friction: Coulomb μ for the sidecar.
        hip_half_width: lateral offset of each hip, m (display only: it changes nothing in the plane).
        torso_box: the torso's display box; ``torso_color`` its RGBA.
        leg_width, foot_width: display sizes, m.
        notes: comments for the sidecar's ``friction`` and ``armature`` entries.
        command: the command that regenerates the files (default ``python -m GENERATOR``).
    """

    name: str
    generator: str
    origin: str
    bodies: dict[str, Body]
    thigh: float
    shank: float
    toe: tuple[float, float]
    heel: tuple[float, float]
    limits: dict[str, JointLimits]
    friction: float
    hip_half_width: float
    torso_box: Box
    torso_color: str
    leg_width: float = 0.04
    foot_width: float = 0.08
    notes: dict[str, str] = field(default_factory=dict)
    command: str = ""

    @property
    def mass(self) -> float:
        """Total mass, kg."""
        return self.bodies["torso"].mass + 2.0 * sum(self.bodies[s].mass for s in ("femur", "tibia", "foot"))


def _inertial(body: Body) -> str:
    return (
        f'    <inertial>\n      <origin xyz="{body.com_x:.6g} 0 {body.com_z:.6g}" rpy="0 0 0"/>\n'
        f'      <mass value="{body.mass:.6g}"/>\n'
        f'      <inertia ixx="{body.inertia:.6g}" ixy="0" ixz="0" iyy="{body.inertia:.6g}" iyz="0" '
        f'izz="{body.inertia:.6g}"/>\n    </inertial>\n'
    )


def _box(box: Box, color: str, material: str) -> str:
    size, center = box.size, box.center
    geometry = f'<geometry><box size="{size[0]:.6g} {size[1]:.6g} {size[2]:.6g}"/></geometry>'
    origin = f'<origin xyz="{center[0]:.6g} {center[1]:.6g} {center[2]:.6g}" rpy="0 0 0"/>'
    return (
        f"    <visual>\n      {origin}\n      {geometry}\n"
        f'      <material name="{material}"><color rgba="{color}"/></material>\n    </visual>\n'
        f"    <collision>\n      {origin}\n      {geometry}\n    </collision>\n"
    )


def _joint(name: str, parent: str, child: str, xyz: tuple[float, float, float], limits: JointLimits | None) -> str:
    body = '    <axis xyz="0 1 0"/>\n' if limits else ""
    if limits:
        body += (f'    <limit lower="{limits.lower:.6g}" upper="{limits.upper:.6g}" effort="{limits.effort:.6g}" '
                 f'velocity="{limits.velocity:.6g}"/>\n')
    return (
        f'  <joint name="{name}" type="{"revolute" if limits else "fixed"}">\n    <parent link="{parent}"/>\n'
        f'    <child link="{child}"/>\n    <origin xyz="{xyz[0]:.6g} {xyz[1]:.6g} {xyz[2]:.6g}" rpy="0 0 0"/>\n'
        f"{body}  </joint>\n"
    )


def _command(robot: PlanarBiped) -> str:
    return robot.command or f"python -m {robot.generator}"


def _header(robot: PlanarBiped) -> str:
    """The URDF's first comment; a command's options (``--``, which XML comments may not hold) are in the TOML."""
    source = robot.generator.replace(".", "/") + ".py"
    if robot.command:
        command = robot.command.split(" -")[0]
        return (f"<!-- Generated by `{command}` (the whole command is in {robot.name}.toml) from {robot.origin}. "
                "Do not edit: change the source or the options and regenerate. -->\n")
    return (f"<!-- Generated by `{_command(robot)}` from {robot.origin}. "
            f"Do not edit: change {source} and regenerate. -->\n")


def urdf_text(robot: PlanarBiped) -> str:
    """The planar URDF."""
    bodies, (toe_x, toe_z), (heel_x, heel_z) = robot.bodies, robot.toe, robot.heel
    width = robot.leg_width
    foot_box = Box((toe_x - heel_x, robot.foot_width, -toe_z), ((toe_x + heel_x) / 2, 0.0, toe_z / 2))
    out = ['<?xml version="1.0"?>\n', _header(robot), f'<robot name="{robot.name}">\n',
           '  <link name="torso">\n', _inertial(bodies["torso"]), _box(robot.torso_box, robot.torso_color, "torso"),
           "  </link>\n"]
    for side in SIDES:
        y = robot.hip_half_width if side == "left" else -robot.hip_half_width
        color = COLORS[side]
        links = [
            (f"{side}_femur", _inertial(bodies["femur"])
             + _box(Box((width, width, robot.thigh), (0.0, 0.0, -robot.thigh / 2)), color, side)),
            (f"{side}_tibia", _inertial(bodies["tibia"])
             + _box(Box((width, width, robot.shank), (0.0, 0.0, -robot.shank / 2)), color, side)),
            (f"{side}_foot", _inertial(bodies["foot"]) + _box(foot_box, color, side)),
            (f"{side}_toe", ""),
            (f"{side}_heel", ""),
        ]
        out += [f'  <link name="{name}">\n{text}  </link>\n' for name, text in links]
        chain = [("hip", "torso", f"{side}_femur", (0.0, y, 0.0)),
                 ("knee", f"{side}_femur", f"{side}_tibia", (0.0, 0.0, -robot.thigh)),
                 ("ankle", f"{side}_tibia", f"{side}_foot", (0.0, 0.0, -robot.shank))]
        out += [_joint(f"{side}_{role}", parent, child, xyz, robot.limits[role]) for role, parent, child, xyz in chain]
        out.append(_joint(f"{side}_toe_joint", f"{side}_foot", f"{side}_toe", (toe_x, 0.0, toe_z), None))
        out.append(_joint(f"{side}_heel_joint", f"{side}_foot", f"{side}_heel", (heel_x, 0.0, heel_z), None))
    out.append("</robot>\n")
    return "".join(out)


def sidecar_text(robot: PlanarBiped) -> str:
    """The TOML file beside the URDF with what a URDF cannot carry: friction and armature."""
    lines = [
        f"# What {robot.name}.urdf cannot carry. Generated by `{_command(robot)}`.",
        "",
        f"# Ground friction coefficient (Coulomb), dimensionless{robot.notes.get('friction', '')}.",
        f"friction = {robot.friction:.10g}",
        "",
        "# Rotor inertia reflected at each joint (\"armature\"), kg m^2; it enters the joint's diagonal of M"
        f"{robot.notes.get('armature', '')}.",
        "[armature]",
    ]
    lines += [f"{side}_{role} = {robot.limits[role].armature:.6g}" for side in SIDES for role in ROLES]
    return "\n".join(lines) + "\n"


def write(directory: Path, robot: PlanarBiped) -> list[Path]:
    """Write ``NAME.urdf`` and ``NAME.toml`` into ``directory``; return the paths written."""
    written = []
    for path, text in ((directory / f"{robot.name}.urdf", urdf_text(robot)),
                       (directory / f"{robot.name}.toml", sidecar_text(robot))):
        path.write_text(text)
        written.append(path)
    return written
