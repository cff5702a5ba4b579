"""Write what the C++ tests and the floor benchmark read: each shipped robot's Pinocchio model, from ``load_robot``.

For each of table3, phema and rabbit, into the folder given, ``ROBOT.robot``: one line a quantity, a keyword (and
a name) then numbers, which ``core/tests/fixture.cpp`` reads back into the same ``pinocchio::Model``:

* ``joint NAME TYPE``: each joint after the universe, in order: its type (``PX``, ``PZ``, ``RY``), its parent, its
  placement (the rotation row by row, the translation, m), its body's mass (kg), mass centre (m) and rotational
  inertia about it (row by row, kg m²);
* ``frame NAME``: each frame after the universe, in order: its type (``pinocchio.FrameType``), parent joint,
  parent frame and placement;
* ``armature``, ``effort``, ``velocity``, ``lower``, ``upper``: the model's vectors (nv), SI units;
* ``left_toe``, ``left_heel``, ``right_toe``, ``right_heel``: frame indices; ``left_toe_chain``,
  ``right_toe_chain``, ``left_heel_chain``, ``right_heel_chain``: the velocity indices of the revolute chain to the
  toe or heel (``Biped.revolute_chain``);
  ``left_leg``, ``right_leg``: the leg's geometry as the core reads it (``compiled.leg_geometry``), then its toe's
  and heel's distances ahead of and behind the ankle (``Leg.toe_length``, ``Leg.heel_length``), m;
* ``check``: a state q, v, a (nv each) and the torques ``rnea`` gives there, by which the C++ side checks that its
  model is this one.

And for each robot and gait, ``ROBOT_gaitG.halfstep``: the half step's model (``gaits.core_fields``) at 0.8 m/s with
``SAMPLES`` grid points per phase, a line ``field NAME ROWS COLS`` and the entries row by row for each field; then
``x``, a point near the kinematic start (the parameters, SI), and the Python reference's values there (``half_step``
with ``BIPED_GAITS_EVALUATION=python``): ``cost``, ``duration``, ``regular`` and ``inequalities``.

CTest runs it once before the tests (the fixture ``models``). usage: python core/tests/write_fixtures.py FOLDER
"""

import sys
from pathlib import Path

import numpy as np
import pinocchio as pin

from biped_gaits import GaitProblem, load_robot
from biped_gaits.motion import compiled
from biped_gaits.motion.gaits import GAITS, core_fields, half_step
from biped_gaits.options import GaitOptions

ROBOTS = ("table3", "phema", "rabbit")
"""The robots the C++ tests run on."""
SAMPLES = 7
"""Grid points per phase of the half steps' fixtures."""


def numbers(values: object) -> str:
    """Numbers as a line's words, to round-trip."""
    return " ".join(repr(float(x)) for x in np.ravel(values))


def placement(se3: pin.SE3) -> str:
    """A placement's words: the rotation row by row, then the translation."""
    return numbers(np.concatenate([se3.rotation.ravel(), se3.translation]))


def model_lines(model: pin.Model) -> list[str]:
    """The joints, frames and vectors of ``model``."""
    lines = []
    for j in range(1, model.njoints):
        kind = model.joints[j].shortname().removeprefix("JointModel")
        inertia = model.inertias[j]
        lines.append(f"joint {model.names[j]} {kind} {model.parents[j]} {placement(model.jointPlacements[j])} "
                     f"{numbers([inertia.mass, *inertia.lever, *inertia.inertia.ravel()])}")
    for frame in list(model.frames)[1:]:
        lines.append(f"frame {frame.name} {int(frame.type)} {frame.parentJoint} {frame.parentFrame} "
                     f"{placement(frame.placement)}")
    for name, vector in (("armature", model.armature), ("effort", model.effortLimit),
                         ("velocity", model.velocityLimit), ("lower", model.lowerPositionLimit),
                         ("upper", model.upperPositionLimit)):
        lines.append(f"{name} {numbers(vector)}")
    return lines


def main() -> int:
    """Write the fixtures into ``sys.argv[1]``."""
    folder = Path(sys.argv[1])
    folder.mkdir(parents=True, exist_ok=True)
    for name in ROBOTS:
        robot = load_robot(name)
        model = robot.model
        lines = model_lines(model)
        for side, leg in robot.legs.items():
            lines += [f"{side}_toe {leg.toe_frame}", f"{side}_heel {leg.heel_frame}",
                      f"{side}_toe_chain " + " ".join(str(i) for i in robot.revolute_chain(leg.toe_frame)[1]),
                      f"{side}_heel_chain " + " ".join(str(i) for i in robot.revolute_chain(leg.heel_frame)[1]),
                      f"{side}_leg {numbers(np.concatenate([np.ravel(x) for x in compiled.leg_geometry(leg)]))} "
                      f"{numbers([leg.toe_length, leg.heel_length])}"]
        rng = np.random.default_rng(1)
        q, v, a = (rng.standard_normal(model.nv) for _ in range(3))
        lines.append(f"check {numbers(np.concatenate([q, v, a, pin.rnea(model, model.createData(), q, v, a)]))}")
        (folder / f"{name}.robot").write_text("\n".join(lines) + "\n")
        for gait in GAITS:
            (folder / f"{name}_gait{gait}.halfstep").write_text("\n".join(half_step_lines(robot, gait)) + "\n")
    return 0


def half_step_lines(robot: object, gait: int) -> list[str]:
    """The half step's fields, a point and the reference's values there."""
    problem = GaitProblem(robot, gait, 0.8, GaitOptions(samples=SAMPLES))
    x = problem.parameters(np.clip(problem.initial_guess() + 0.01, -1.0, 1.0))
    lines = [f"field {key} {value.shape[0]} {value.shape[1]} {numbers(value)}"
             for key, value in core_fields(problem.robot, gait, problem.options, problem.grids).items()]
    compiled.use("python")
    try:
        reference = half_step(problem.robot, gait, x, problem.options, grids=problem.grids)
    finally:
        compiled.use("compiled")
    return [*lines, f"x {numbers(x)}", f"cost {numbers([reference.cost])}", f"duration {numbers([reference.duration])}",
            f"regular {int(reference.regular)}", f"inequalities {numbers(reference.inequalities())}"]


if __name__ == "__main__":
    sys.exit(main())
