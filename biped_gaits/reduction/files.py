"""The reduced biped's files and what is said about it: ``NAME.urdf``, ``NAME.toml`` with its record, the summary.

The TOML sidecar holds, beside the friction and armature of ``planar_urdf``, a ``[reduction]`` table that no
loader reads: the source, the facing, the posture, where each joint comes from (planar angle = offset + sign ×
the source joint's angle, rad) and where each sole was read.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from ..files import write_atomically
from ..robot.biped import SIDES
from ..robot.planar_urdf import PlanarBiped, sidecar_text, urdf_text
from .legs import ROLES
from .source import Source
from .symmetry import SEGMENTS

if TYPE_CHECKING:
    from .result import Reduction


def source_text(source: Source) -> str:
    """The source file as the header names it: example-robot-data's relative to its robots folder."""
    text = source.path.as_posix()
    marker = "share/example-robot-data/"
    return f"example-robot-data {text.split(marker, 1)[1]}" if marker in text else source.given


def mapping_text(reduction: Reduction) -> str:
    """The sidecar's ``[reduction]`` table: where each joint and sole comes from, the posture, the facing."""
    lines = ["", "# Where the planar biped comes from (read by no loader: a record). A joint's planar angle is",
             "# offset + sign × the source joint's angle, rad; every other joint is locked at the posture.",
             "[reduction]", f'source = "{source_text(reduction.source)}"', f'forward = "{reduction.forward}"',
             f"locked_joints = {reduction.locked}",
             "posture = {" + ", ".join(f'"{k}" = {v:.6g}' for k, v in reduction.posture.items()) + "}", "",
             "[reduction.joints]"]
    lines += [f'{j.name} = {{ source = "{j.source}", sign = {j.sign:+.0f}, offset = {j.offset:.6g} }}'
              for j in reduction.joints]
    lines += ["", "[reduction.soles]"]
    lines += [f'{side} = "{sole.source}"' for side, sole in reduction.soles.items()]
    return "\n".join(lines) + "\n"


def write_files(directory: Path, reduction: Reduction) -> list[Path]:
    """Write ``NAME.urdf`` and ``NAME.toml`` into ``directory`` (created), each whole or not at all.

    Mode 0644, as every file the toolkit writes (``files.write_atomically``).
    """
    directory.mkdir(parents=True, exist_ok=True)
    biped = reduction.biped
    written = []
    for path, text in ((directory / f"{biped.name}.urdf", urdf_text(biped)),
                       (directory / f"{biped.name}.toml", sidecar_text(biped) + mapping_text(reduction))):
        written.append(write_atomically(path, text))
    return written


def summary(reduction: Reduction) -> str:
    """What the reduction found, for the terminal: source, facing, joints, soles, mass and lengths."""
    biped, source = reduction.biped, reduction.source
    also = f" (its other URDFs: {', '.join(source.alternatives)})" if source.alternatives else ""
    lines = [f"{biped.name}: {reduction.robot} from {source.path}{also}", f"  forward: {reduction.forward}"]
    for side in SIDES:
        joints = [j for j in reduction.joints if j.name.startswith(side)]
        lines.append(f"  {side} leg: " + ", ".join(
            f"{j.name.split('_')[1]} {j.source} (sign {j.sign:+.0f}" + (f", offset {j.offset:+.4g} rad)" if j.offset
                                                                          else ")") for j in joints))
    for side, sole in reduction.soles.items():
        lines.append(f"  {side} sole: toe {sole.toe_x:+.4f} m, heel {sole.heel_x:+.4f} m from the ankle, ankle "
                     f"{sole.height:.4f} m above it, from the {sole.source}")
    posture = ", ".join(f"{k} = {v:g}" for k, v in reduction.posture.items()) or "the URDF's zeros"
    lines.append(f"  locked: {reduction.locked} joints at {posture}, merged into the torso and the segments")
    bodies = biped.bodies
    lines.append(f"  mass {biped.mass:.2f} kg: torso {bodies['torso'].mass:.2f}, femur {bodies['femur'].mass:.3g}, "
                 f"tibia {bodies['tibia'].mass:.3g}, foot {bodies['foot'].mass:.3g} per leg")
    lines.append(f"  thigh {biped.thigh:.4f} m, shank {biped.shank:.4f} m, leg {reduction.leg_length:.4f} m "
                 "(hip to sole, straight)")
    for role in ROLES:
        lim = biped.limits[role]
        lines.append(f"  {role}: {lim.effort:.4g} N m, {lim.velocity:.4g} rad/s, {lim.lower:.4g} to {lim.upper:.4g} "
                     "rad")
    return "\n".join(lines)


def parameters_table(biped: PlanarBiped) -> str:
    """A markdown table of the planar parameters (SI units)."""
    rows = ["| segment | mass (kg) | mass centre x, z (m) | inertia about y at the mass centre (kg m²) | from |",
            "|---|---|---|---|---|"]
    origin = {"torso": "hips", "femur": "hip", "tibia": "knee", "foot": "ankle"}
    for name in ("torso", *SEGMENTS):
        s = biped.bodies[name]
        rows.append(f"| {name} | {s.mass:.4g} | {s.com_x:+.4f}, {s.com_z:+.4f} | {s.inertia:.4g} | {origin[name]} |")
    rows += ["", "| joint | torque limit (N m) | velocity limit (rad/s) | range (rad) |", "|---|---|---|---|"]
    for role in ROLES:
        lim = biped.limits[role]
        rows.append(f"| {role} | {lim.effort:.4g} | {lim.velocity:.4g} | {lim.lower:.4g} to {lim.upper:.4g} |")
    rows += ["", "| geometry | value (m) |", "|---|---|",
             f"| thigh (hip to knee) | {biped.thigh:.4g} |", f"| shank (knee to ankle) | {biped.shank:.4g} |",
             f"| ankle height above the sole h_p | {-biped.toe[1]:.4g} |",
             f"| toe ahead of the ankle l_d | {biped.toe[0]:.4g} |",
             f"| heel behind the ankle l_g | {-biped.heel[0]:.4g} |",
             f"| total mass (kg) | {biped.mass:.4g} |"]
    return "\n".join(rows) + "\n"
