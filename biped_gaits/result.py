"""An optimized gait: the result file of DESIGN.md section 4 (schema ``biped-gaits.result/1``).

A ``GaitResult`` holds what the file holds; ``save`` writes it atomically (a temporary file renamed over the
target, so a killed run never leaves a partial file) and ``load`` reads it back.
"""

from __future__ import annotations

import json
import os
import tempfile
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from .biped import Biped, load_robot
from .errors import ResultFileError
from .gaits import STANCE, HalfStep, half_step
from .options import GaitOptions

SCHEMA = "biped-gaits.result/1"
STATUSES = ("optimal", "infeasible", "iteration_limit", "failed")


def robot_record(robot: Biped) -> dict[str, Any]:
    """The ``robot`` field: name, URDF, joints, armature, limits, friction."""
    names = robot.joint_names
    return {
        "name": robot.name, "urdf": robot.urdf, "joint_names": list(names),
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
    """One optimized gait, as in the result file. See DESIGN.md section 4 for every field."""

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
    schema: str = SCHEMA

    @property
    def optimal(self) -> bool:
        """True when the solver converged and every constraint holds on the optimization grid."""
        return self.status == "optimal"

    def to_dict(self) -> dict[str, Any]:
        """The JSON document."""
        return asdict(self)

    def save(self, path: str | Path) -> Path:
        """Write the result file atomically; return its path."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        text = json.dumps(self.to_dict(), allow_nan=False)
        handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        try:
            with os.fdopen(handle, "w") as stream:
                stream.write(text)
            os.replace(temporary, path)
        except BaseException:
            Path(temporary).unlink(missing_ok=True)
            raise
        return path

    @classmethod
    def load(cls, path: str | Path) -> GaitResult:
        """Read a result file; raise ``ResultFileError`` when it is unreadable or of another schema."""
        try:
            document = json.loads(Path(path).read_text())
        except (OSError, ValueError) as error:
            raise ResultFileError(f"cannot read result file '{path}': {error}") from error
        if not isinstance(document, dict) or document.get("schema") != SCHEMA:
            raise ResultFileError(f"'{path}' is not a {SCHEMA} result file")
        known = set(cls.__dataclass_fields__)
        return cls(**{k: v for k, v in document.items() if k in known})

    def gait_options(self) -> GaitOptions:
        """The constraint settings the gait was optimized with."""
        values = dict(self.options)
        if "torso_pitch_range" in values:
            values["torso_pitch_range"] = tuple(values["torso_pitch_range"])
        # Files written before the clearance profile was an option used the time profile.
        values.setdefault("clearance_profile", "time")
        values["joint_ranges"] = tuple(tuple(r) for r in values.get("joint_ranges", ()))
        return GaitOptions(**values)

    def resampled(self, samples: int, robot: Biped | None = None) -> GaitResult:
        """The same gait with ``samples`` samples per phase, recomputed from its parameters."""
        robot = robot or load_robot(self.robot["urdf"] or self.robot["name"])
        step = half_step(robot, self.gait, np.asarray(self.parameters), self.gait_options(), samples)
        return replace(self, phases=phase_records(step), transitions=transition_records(step))

    def phase_arrays(self, index: int) -> dict[str, np.ndarray]:
        """The sampled arrays of phase ``index`` as numpy arrays (t, q, v, a, tau)."""
        phase = self.phases[index]
        return {k: np.asarray(phase[k], dtype=float) for k in ("t", "q", "v", "a", "tau")}
