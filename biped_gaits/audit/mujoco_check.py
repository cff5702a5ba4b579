"""A second physics engine's opinion of a result file: MuJoCo's inverse dynamics with the file's ground forces.

MuJoCo (``pip install "biped-gaits[mujoco]"``) loads the result's URDF itself; nothing of the project's model
is used. What MuJoCo's URDF import cannot carry is added the way DESIGN.md section 2 says the project adds it:

- the planar floating base, three joints on the root link: a slide along world x, a slide along world z and a
  hinge about y (``q = [x, z, pitch, joints]``, as ``biped_gaits.robot.planar_urdf`` builds it for Pinocchio);
- the rotor inertias, ``armature`` of the URDF's ``NAME.toml`` (kg m² per joint name), on the joints' DOFs.

The URDF's visual and collision geometry is left out (it carries no dynamics, and its meshes need not be
files MuJoCo reads), and so are joint limits, damping and friction (the project's model has none of them:
a limit is a constraint of the optimization, not a force).

At every sample of every phase, with ``qpos, qvel, qacc`` of the file, ``mj_inverse`` gives the generalized
force the motion needs; minus ``Jᵀ f`` of each ground force of the file (at its point, on its link) it must be
zero on the base and the file's torque on each joint: ``torque`` is the largest difference relative to the
joint's torque limit (the URDF's effort), ``base`` the base's residual relative to the largest limit. The
contact points must hold: the velocity of each contact point on its link (``contact_velocity``, m/s), a flat
foot's angular velocity (``foot_rotation``, rad/s), and the drift of each point in its link's frame over a
phase (``contact_drift``, m; a flat foot's centre of pressure moves along the sole, so only its height in the
foot's frame counts there).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InvalidInput, ResultFileError
from ..robot.biped import read_sidecar
from ..solve.result import GaitResult

TOLERANCES = {"torque": 1e-6, "base": 1e-6, "contact_velocity": 1e-8, "foot_rotation": 1e-8, "contact_drift": 1e-8}
"""Largest difference of each figure of ``EngineCheck`` for a result MuJoCo agrees with (units there). Observed
on the files of tests/data: 6e-15 or less; on the kinematic starts of every gait of the shipped robots, 2e-12."""
BASE_JOINTS = (("base_x", "slide", (1.0, 0.0, 0.0)), ("base_z", "slide", (0.0, 0.0, 1.0)),
               ("base_pitch", "hinge", (0.0, 1.0, 0.0)))
"""The planar floating base on the root link, in the order of ``q`` (DESIGN.md section 2)."""


@dataclass
class EngineCheck:
    """Largest differences between MuJoCo and a result file, and where they are."""

    figures: dict[str, float] = field(default_factory=dict)
    where: dict[str, str] = field(default_factory=dict)
    """Per figure, the joint or link, phase and instant of its largest value."""

    def failures(self) -> dict[str, float]:
        """The figures above their ``TOLERANCES``."""
        return {name: value for name, value in self.figures.items() if not value <= TOLERANCES[name]}

    @property
    def ok(self) -> bool:
        """True when MuJoCo agrees with the file on every figure."""
        return not self.failures()

    def keep(self, name: str, value: float, where: str) -> None:
        """Keep ``value`` of figure ``name`` if it is its largest so far."""
        if not value <= self.figures.get(name, -np.inf):
            self.figures[name], self.where[name] = value, where

    def __str__(self) -> str:
        """The figures against their tolerances, and a verdict."""
        lines = [f"{'MuJoCo against the file':24} {'largest':>13} {'tolerance':>10}  verdict"]
        failures = self.failures()
        for name, value in self.figures.items():
            verdict = f"FAILS: {value / TOLERANCES[name]:.3g} times the tolerance" if name in failures else "passes"
            lines.append(f"{name:24} {value:13.2e} {TOLERANCES[name]:10.0e}  {verdict}")
            lines.append(f"{'':26}at {self.where[name]}")
        lines.append("MuJoCo disagrees: " + ", ".join(f"{k} {v:.3g} > {TOLERANCES[k]:g}" for k, v in failures.items())
                     if failures else "MuJoCo agrees: its inverse dynamics gives the file's torques with its forces, "
                     "and the contact points hold")
        return "\n".join(lines)


def _mujoco() -> Any:
    """The ``mujoco`` module, or an ``InvalidInput`` that says how to install it."""
    try:
        import mujoco
    except ImportError as error:
        raise InvalidInput('the MuJoCo check needs MuJoCo: pip install "biped-gaits[mujoco]" (or pip install '
                           "mujoco)") from error
    return mujoco


def mujoco_model(urdf: Path, root: str, armature: dict[str, float]) -> Any:
    """MuJoCo's model of ``urdf`` on the planar floating base (module docstring), with ``armature`` (kg m²)."""
    mujoco = _mujoco()
    try:
        tree = ET.fromstring(urdf.read_text())
    except (OSError, ET.ParseError) as error:
        raise ResultFileError(f"cannot read the URDF '{urdf}': {error}") from error
    for link in tree.iter("link"):
        for tag in ("visual", "collision"):
            for element in link.findall(tag):
                link.remove(element)
    extension = ET.SubElement(tree, "mujoco")
    ET.SubElement(extension, "compiler", {"fusestatic": "false", "inertiafromgeom": "false"})
    try:
        spec = mujoco.MjSpec.from_string(ET.tostring(tree, encoding="unicode"))
        body = spec.body(root)
        if body is None:
            raise ResultFileError(f"the URDF '{urdf}' has no root link '{root}'")
        types = {"slide": mujoco.mjtJoint.mjJNT_SLIDE, "hinge": mujoco.mjtJoint.mjJNT_HINGE}
        for name, kind, axis in BASE_JOINTS:  # applied in this order: x, z, then the pitch
            body.add_joint(name=name, type=types[kind], axis=list(axis))
        for joint in spec.joints:
            joint.limited = mujoco.mjtLimited.mjLIMITED_FALSE
            for attribute in ("damping", "frictionloss", "stiffness"):  # numbers, or arrays in MuJoCo 4
                value = np.asarray(getattr(joint, attribute), dtype=float)
                setattr(joint, attribute, 0.0 if value.ndim == 0 else np.zeros_like(value))
            joint.armature = float(armature.get(joint.name, 0.0))
        return spec.compile()
    except ValueError as error:
        raise ResultFileError(f"MuJoCo cannot load the URDF '{urdf}': {error}") from error


def check_with_mujoco(result: GaitResult) -> EngineCheck:
    """Compare ``result`` with MuJoCo's inverse dynamics and kinematics (module docstring).

    Raises:
        InvalidInput: MuJoCo is not installed.
        ResultFileError: the result's URDF cannot be found or loaded.
    """
    mujoco = _mujoco()
    urdf = _urdf_path(result)
    sidecar = read_sidecar(urdf)
    names = {**sidecar.get("names", {}), **(result.robot.get("names") or {})}
    model = mujoco_model(urdf, names.get("torso", "torso"), {k: float(v) for k, v in sidecar.get("armature",
                                                                                                 {}).items()})
    data = mujoco.MjData(model)
    joints = ["base_x", "base_z", "base_pitch", *result.robot["joint_names"]]
    qpos = np.array([model.joint(name).qposadr[0] for name in joints])
    dofs = np.array([model.joint(name).dofadr[0] for name in joints])
    limits = np.array([result.robot["torque_limits"][name] for name in result.robot["joint_names"]], dtype=float)
    check = EngineCheck()
    jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    for index, phase in enumerate(result.phases):
        arrays = result.phase_arrays(index)
        first: dict[int, np.ndarray] = {}
        for k, t in enumerate(arrays["t"]):
            at = f"phase {index} ({phase['kind']}) at t = {t:.3f} s"
            data.qpos[qpos], data.qvel[dofs], data.qacc[dofs] = arrays["q"][k], arrays["v"][k], arrays["a"][k]
            mujoco.mj_inverse(model, data)
            force = data.qfrc_inverse.copy()
            for number, contact in enumerate(phase["contacts"]):
                body = model.body(contact["body"]).id
                point = np.array([contact["point"][k][0], 0.0, contact["point"][k][1]])
                mujoco.mj_jac(model, data, jacp, jacr, point, body)
                force -= jacp.T @ np.array([contact["force"][k][0], 0.0, contact["force"][k][1]])
                speed = float(np.abs(jacp[::2] @ data.qvel).max())
                check.keep("contact_velocity", speed, f"{contact['body']} {at}")
                local = data.xmat[body].reshape(3, 3).T @ (point - data.xpos[body])
                if phase["kind"] == "flat_foot":
                    check.keep("foot_rotation", float(abs(jacr[1] @ data.qvel)), f"{contact['body']} {at}")
                    local = local[2:]  # the centre of pressure moves along the sole: its height in the foot's frame
                drift = float(np.abs(local - first.setdefault(number, local)).max())
                check.keep("contact_drift", drift, f"{contact['body']} {at}")
            torques = force[dofs[3:]]
            difference = np.abs(torques - arrays["tau"][k]) / limits
            j = int(np.argmax(difference))
            check.keep("torque", float(difference[j]), f"{result.robot['joint_names'][j]} {at}: MuJoCo "
                       f"{torques[j]:.6g} N m, the file {arrays['tau'][k][j]:.6g} N m")
            check.keep("base", float(np.abs(force[dofs[:3]]).max() / limits.max()), at)
    return check


def _urdf_path(result: GaitResult) -> Path:
    """The result's URDF: the file it names, or the shipped robot's."""
    if result.robot.get("urdf"):
        path = Path(result.robot["urdf"])
        if not path.is_file():
            raise ResultFileError(f"the URDF of this {result.robot['name']} result is not at '{path}': put that "
                                  "file back, or move the result file and the URDF together")
        return path
    from importlib import resources

    path = Path(str(resources.files("biped_gaits.urdf") / f"{result.robot['name']}.urdf"))
    if not path.is_file():
        raise ResultFileError(f"this result names no URDF and '{result.robot['name']}' is no shipped robot")
    return path
