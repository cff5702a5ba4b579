"""An optimized gait: the result file (schema ``biped-gaits.result/1``, every field in docs/result-file.md).

A ``GaitResult`` holds what the file holds; ``save`` writes it atomically (a temporary file renamed over the
target, so a killed run never leaves a partial file) and ``load`` reads it back, validating its schema.

The robot's URDF is recorded relative to the result file's own folder (``robot.urdf``), absolute as a fallback
(``robot.urdf_absolute``), with its SHA-256 and the name mapping it was loaded with, so that ``load_biped``
finds the same robot from any working directory, or says which file it expected. In memory (a result from
``optimize`` or ``load``) ``robot.urdf`` is the absolute path.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ResultFileError
from ..files import write_atomically
from ..motion.gaits import GAITS, STANCE, HalfStep, layout, sampled_half_step
from ..options import GaitOptions
from ..robot.biped import Biped, load_robot

SCHEMA = "biped-gaits.result/1"
STATUSES = ("optimal", "infeasible", "iteration_limit", "failed")


def robot_record(robot: Biped) -> dict[str, Any]:
    """The ``robot`` field: name, URDF (absolute path, hash, name mapping), joints, armature, limits, friction."""
    names = robot.joint_names
    urdf = os.path.abspath(robot.urdf) if robot.urdf else None
    return {
        "name": robot.name, "urdf": urdf, "urdf_absolute": urdf, "urdf_sha256": robot.urdf_sha256,
        "names": dict(robot.names), "joint_names": list(names),
        "armature": dict(zip(names, robot.armature.tolist(), strict=True)),
        "torque_limits": dict(zip(names, robot.torque_limit.tolist(), strict=True)),
        "velocity_limits": dict(zip(names, robot.velocity_limit.tolist(), strict=True)),
        "friction": robot.friction, "mass": robot.mass,
    }


def phase_records(step: HalfStep) -> list[dict[str, Any]]:
    """The ``phases`` field of a half step."""
    return [
        {
            "kind": p.kind, "stance_leg": p.stance, "duration": p.duration,
            "t": p.t.tolist(), "q": p.q.tolist(), "v": p.v.tolist(), "a": p.a.tolist(), "tau": p.tau.tolist(),
            "contacts": [{"body": c.body, "point": c.point.tolist(), "force": c.force.tolist()} for c in p.contacts],
        }
        for p in step.phases
    ]


def transition_records(step: HalfStep) -> list[dict[str, Any]]:
    """The ``transitions`` field of a half step."""
    return [
        {
            "after_phase": t.after_phase, "kind": t.kind, "v_minus": t.v_minus.tolist(), "v_plus": t.v_plus.tolist(),
            "impulses": [{"body": body, "point": point.tolist(), "impulse": value.tolist()}
                         for body, point, value in t.impulses],
        }
        for t in step.transitions
    ]


@dataclass
class GaitResult:
    """One optimized gait, as in the result file: every field is described in docs/result-file.md."""

    robot: dict[str, Any]
    gait: int
    speed: float
    status: str
    message: str
    cost: float
    step_length: float
    duration: float
    max_violation: float
    solver: dict[str, Any]
    parameters: list[float]
    phases: list[dict[str, Any]]
    transitions: list[dict[str, Any]]
    stance_leg: str = STANCE
    violations: dict[str, float] = field(default_factory=dict)
    options: dict[str, Any] = field(default_factory=dict)
    parameter_names: list[str] = field(default_factory=list)
    limits: dict[str, Any] = field(default_factory=dict)
    """What binds at an optimum and what each limit costs (``explain.Explanation.record``); empty otherwise."""
    schema: str = SCHEMA

    @property
    def optimal(self) -> bool:
        """True when the solver converged and every constraint holds on the optimization grid and the dense check."""
        return self.status == "optimal"

    def to_dict(self) -> dict[str, Any]:
        """The JSON document (``robot.urdf`` as in memory: absolute)."""
        return asdict(self)

    def save(self, path: str | Path) -> Path:
        """Write the result file atomically, the URDF's path relative to the file's folder; return its path."""
        path = Path(path)
        document = self.to_dict()
        urdf = document["robot"].get("urdf")
        if urdf:
            absolute = os.path.abspath(urdf)
            document["robot"]["urdf"] = os.path.relpath(absolute, os.path.abspath(path.parent))
            document["robot"]["urdf_absolute"] = absolute
        return write_atomically(path, json.dumps(document, allow_nan=False))

    @classmethod
    def load(cls, path: str | Path) -> GaitResult:
        """Read a result file; ``robot.urdf`` becomes the absolute path of the URDF it names.

        Raises:
            ResultFileError: the file is unreadable, of another schema, or a field is missing or malformed (the
                message names the field).
        """
        try:
            text = Path(path).read_text()
            document = json.loads(text)
        except json.JSONDecodeError as error:
            if error.pos >= len(text.rstrip()) - 1:
                raise ResultFileError(f"result file '{path}' is not complete JSON: it ends before the JSON does "
                                      "(truncated? write it again)") from error
            raise ResultFileError(f"'{path}' is not a result file: not JSON ({error.msg} at line {error.lineno}, "
                                  f"column {error.colno})") from error
        except (OSError, ValueError) as error:
            raise ResultFileError(f"cannot read result file '{path}': {error}") from error
        if not isinstance(document, dict) or document.get("schema") != SCHEMA:
            raise ResultFileError(f"'{path}' is not a {SCHEMA} result file (see docs/result-file.md)")
        problem = schema_problem(document)
        if problem:
            raise ResultFileError(f"result file '{path}': {problem} (the schema is in docs/result-file.md)")
        robot = dict(document["robot"])
        robot["urdf"] = _locate_urdf(robot, Path(path).parent)
        known = set(cls.__dataclass_fields__)
        fields: dict[str, Any] = {k: v for k, v in document.items() if k in known} | {"robot": robot}
        return cls(**fields)

    def load_biped(self) -> Biped:
        """The robot of this result: its URDF (or shipped name) loaded with the recorded name mapping.

        Raises:
            ResultFileError: the URDF is not where the result file says, or its SHA-256 is not the recorded one
                (the URDF changed since the gait was optimized).
        """
        record = self.robot
        urdf, expected = record.get("urdf"), record.get("urdf_sha256")
        where = f"'{urdf}'" + (f" or '{record['urdf_absolute']}'" if record.get("urdf_absolute") not in (None, urdf)
                               else "")
        digest = f" (sha256 {expected})" if expected else ""
        if urdf and not Path(urdf).is_file():
            raise ResultFileError(f"the URDF of this {record['name']} result is not at {where}{digest}: put that "
                                  "file back, or move the result file and the URDF together")
        robot = load_robot(urdf or record["name"], names=record.get("names") or None)
        if expected and robot.urdf_sha256 != expected:
            changed = f"'{urdf}'" if urdf else f"of the shipped robot {record['name']}"
            raise ResultFileError(f"the URDF {changed} has changed since this result was optimized: sha256 "
                                  f"{robot.urdf_sha256}, the result expects {expected}; restore that file or "
                                  "optimize again")
        return robot

    def gait_options(self) -> GaitOptions:
        """The constraint settings the gait was optimized with."""
        values = dict(self.options)
        if "torso_pitch_range" in values:
            values["torso_pitch_range"] = tuple(values["torso_pitch_range"])
        # Files written before the clearance profile was an option used the time profile.
        values.setdefault("clearance_profile", "time")
        # Files written before the toe rotation had a floor had none.
        values.setdefault("min_toe_rotation", 0.0)
        values["joint_ranges"] = tuple(tuple(r) for r in values.get("joint_ranges", ()))
        return GaitOptions(**values)

    def resampled(self, samples: int, robot: Biped | None = None) -> GaitResult:
        """The same gait with ``samples`` samples per phase, recomputed from its parameters.

        The motion is the optimizer's (``gaits.sampled_half_step``): the toe rotation keeps its grid's time law.
        """
        robot = robot or self.load_biped()
        names = layout(robot, self.gait, self.gait_options()).names()
        # A file without the record predates it: gaits 1-3 kept their parameters since, 4-6 got ln ṡ(0).
        recorded = self.parameter_names or (names if not GAITS[self.gait].toe_rotation else [])
        if recorded != names:
            written = ", ".join(sorted(set(recorded) - set(names))) or "an earlier layout"
            raise ResultFileError(f"the parameters of this gait {self.gait} result were written with {written}, not "
                                  f"this release's {', '.join(sorted(set(names) - set(recorded)))}: optimize it "
                                  "again to recompute its motion (its own samples still re-check without --samples)")
        step = sampled_half_step(robot, self.gait, np.asarray(self.parameters), self.gait_options(), samples)
        return replace(self, phases=phase_records(step), transitions=transition_records(step))

    def phase_arrays(self, index: int) -> dict[str, np.ndarray]:
        """The sampled arrays of phase ``index`` as numpy arrays (t, q, v, a, tau)."""
        phase = self.phases[index]
        return {k: np.asarray(phase[k], dtype=float) for k in ("t", "q", "v", "a", "tau")}


def as_result(result: GaitResult | str | Path, caller: str) -> GaitResult:
    """``result`` itself, or the result file it is the path of, for the API's ``caller``.

    Raises:
        TypeError: ``result`` is neither (naming ``GaitResult.load``).
        ResultFileError: the file cannot be read.
    """
    if isinstance(result, GaitResult):
        return result
    if isinstance(result, (str, Path)):
        return GaitResult.load(result)
    raise TypeError(f"{caller} takes a GaitResult or the path of a result file, not {type(result).__name__}: "
                    "read a file with GaitResult.load(path)")

def _locate_urdf(robot: dict[str, Any], folder: Path) -> str | None:
    """The absolute path of a result's URDF, the first of these that exists (or the first when none does).

    Relative to the result's folder, then the recorded absolute path (or, in files that recorded none, relative to
    the working directory).
    """
    urdf = robot.get("urdf")
    if not urdf:
        return None
    candidates = [os.path.abspath(folder / urdf)]
    candidates += [robot["urdf_absolute"]] if robot.get("urdf_absolute") else [os.path.abspath(urdf)]
    return next((c for c in candidates if Path(c).is_file()), candidates[0])


_NUMBER = (int, float)
_FIELDS: dict[str, type | tuple[type, ...]] = {
    "schema": str, "robot": dict, "stance_leg": str, "gait": int, "speed": _NUMBER, "status": str, "message": str,
    "cost": _NUMBER, "step_length": _NUMBER, "duration": _NUMBER, "max_violation": _NUMBER, "solver": dict,
    "parameters": list, "phases": list, "transitions": list,
}
"""The required top-level fields and their JSON types."""
_JSON_TYPES = {str: "a string", dict: "an object", list: "a list", int: "an integer", _NUMBER: "a number"}
_ROBOT_FIELDS = ("name", "urdf", "joint_names", "armature", "torque_limits", "velocity_limits", "friction")
PHASE_KINDS = ("flat_foot", "toe_rotation", "double_support")
TRANSITION_KINDS = ("impact", "impactless")
LEGS = ("left", "right")


def _is(value: Any, kind: type | tuple[type, ...]) -> bool:
    """``isinstance`` where a JSON boolean is no number."""
    return isinstance(value, kind) and not isinstance(value, bool)


def _array_problem(name: str, value: Any, rows: int | None, columns: int) -> str | None:
    """Why ``value`` is not a ``rows`` × ``columns`` array of finite numbers (``columns`` 0: a vector), or None."""
    shape = (rows,) if columns == 0 else (rows, columns)
    size = " x ".join("N" if n is None else str(n) for n in shape)
    wanted = f"field '{name}' is not " + (f"a list of {size} numbers" if columns == 0 else f"a {size} array of numbers")
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return wanted
    if array.ndim != len(shape) or any(want not in (None, have) for have, want in zip(array.shape, shape, strict=True)):
        return f"{wanted} (its shape is {' x '.join(map(str, array.shape))})"
    if not np.all(np.isfinite(array)):
        return f"field '{name}' holds a non-finite number"
    return None


def schema_problem(document: dict[str, Any]) -> str | None:
    """The first way a result document departs from the schema (docs/result-file.md), naming the field; None."""
    for name, kind in _FIELDS.items():
        if name not in document:
            return f"field '{name}' is missing"
        if not _is(document[name], kind):
            return f"field '{name}' is {json.dumps(document[name])[:40]}, not {_JSON_TYPES[kind]}"
    missing = [k for k in _ROBOT_FIELDS if k not in document["robot"]]
    if missing:
        return f"field 'robot.{missing[0]}' is missing"
    if not (isinstance(document["robot"]["joint_names"], list) and len(document["robot"]["joint_names"]) == 6):
        return "field 'robot.joint_names' must list the 6 actuated joints"
    checks = [
        ("gait", 1 <= document["gait"] <= 6, "an integer from 1 to 6 (Table 1)"),
        ("status", document["status"] in STATUSES, f"one of {', '.join(STATUSES)}"),
        ("stance_leg", document["stance_leg"] in LEGS, "'left' or 'right'"),
        ("speed", math.isfinite(document["speed"]) and document["speed"] > 0, "a positive speed, m/s"),
    ]
    for name, holds, expected in checks:
        if not holds:
            return f"field '{name}' is {json.dumps(document[name])}, not {expected}"
    if not document["phases"]:
        return "field 'phases' is empty"
    if len(document["transitions"]) != len(document["phases"]):
        return (f"field 'transitions' has {len(document['transitions'])} entries, not one per phase end "
                f"({len(document['phases'])})")
    unknown = sorted(set(document.get("options", {})) - set(GaitOptions.__dataclass_fields__))
    if unknown:
        return f"field 'options.{unknown[0]}' is no gait option ({', '.join(GaitOptions.__dataclass_fields__)})"
    for i, phase in enumerate(document["phases"]):
        problem = _phase_problem(f"phases[{i}]", phase)
        if problem:
            return problem
    for i, transition in enumerate(document["transitions"]):
        problem = _transition_problem(f"transitions[{i}]", transition)
        if problem:
            return problem
    return _array_problem("parameters", document["parameters"], None, 0)


def _phase_problem(name: str, phase: Any) -> str | None:
    """The first way a phase record departs from the schema, or None."""
    if not isinstance(phase, dict):
        return f"'{name}' is not an object"
    for key in ("kind", "stance_leg", "t", "q", "v", "a", "tau", "contacts"):
        if key not in phase:
            return f"field '{name}.{key}' is missing"
    if phase["kind"] not in PHASE_KINDS:
        return f"field '{name}.kind' is {phase['kind']!r}, not one of {', '.join(PHASE_KINDS)}"
    if phase["stance_leg"] not in LEGS:
        return f"field '{name}.stance_leg' is {phase['stance_leg']!r}, not 'left' or 'right'"
    count = len(phase["t"]) if isinstance(phase["t"], list) else -1
    if count < 2:
        return f"field '{name}.t' must be a list of at least 2 times"
    arrays = [("t", 0), ("q", 9), ("v", 9), ("a", 9), ("tau", 6)]
    problems = (_array_problem(f"{name}.{key}", phase[key], count, columns) for key, columns in arrays)
    problem = next((p for p in problems if p), None)
    if problem:
        return problem
    if not isinstance(phase["contacts"], list) or not phase["contacts"]:
        return f"field '{name}.contacts' must list at least one contact"
    for j, contact in enumerate(phase["contacts"]):
        where = f"{name}.contacts[{j}]"
        if not isinstance(contact, dict) or any(k not in contact for k in ("body", "point", "force")):
            return f"field '{where}' needs body, point and force"
        problem = (_array_problem(f"{where}.point", contact["point"], count, 2)
                   or _array_problem(f"{where}.force", contact["force"], count, 2))
        if problem:
            return problem
    return None


def _transition_problem(name: str, transition: Any) -> str | None:
    """The first way a transition record departs from the schema, or None."""
    if not isinstance(transition, dict):
        return f"'{name}' is not an object"
    for key in ("after_phase", "kind", "v_minus", "v_plus", "impulses"):
        if key not in transition:
            return f"field '{name}.{key}' is missing"
    if transition["kind"] not in TRANSITION_KINDS:
        return f"field '{name}.kind' is {transition['kind']!r}, not impact or impactless"
    return (_array_problem(f"{name}.v_minus", transition["v_minus"], 9, 0)
            or _array_problem(f"{name}.v_plus", transition["v_plus"], 9, 0))
