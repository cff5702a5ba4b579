"""``biped-gaits check``: re-check a result file's physics and constraints from the URDF and the file alone."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from .common import EXIT_NOT_OPTIMAL, Commands, checked_samples

if TYPE_CHECKING:
    from ..solve.result import GaitResult


def add(commands: Commands) -> None:
    """Register the command and its options."""
    command = commands.add_parser(
        "check", help="re-check a result: equations of motion, contacts, periodicity, toe under-actuation, limits",
        description="Re-check RESULT.json with nothing but its robot's URDF: the equations of motion with the "
                    "stated torques and forces at every sample, the contact points held, the periodicity after "
                    "the leg exchange, the toe rotation's free pivot (the angular momentum about the toe changes "
                    "by the moment of gravity alone, the force acts at the toe), the cost by quadrature, and the "
                    "largest violation of every constraint on the samples. Exit 0 when the physics holds to "
                    "roundoff and the constraints hold (an optimal result, or none exceeded on the samples), 1 "
                    "when either does not.")
    command.add_argument("result", metavar="RESULT.json", help="a result file (biped-gaits optimize --out)")
    command.add_argument("--samples", type=int, metavar="N",
                         help="first recompute the motion from the file's parameters with N samples per phase "
                              "(3 to 1000; the motion the optimizer saw), to see the constraints between its grid "
                              "points (e.g. 200, its dense check)")
    command.add_argument("--engine", choices=ENGINES, default="pinocchio",
                         help="pinocchio: the checks above; mujoco: a second engine's opinion, MuJoCo's inverse "
                              "dynamics from the URDF alone (the planar base and the .toml's armature added) with "
                              "the file's ground forces must give its torques, and the contact points must hold "
                              '(pip install "biped-gaits[mujoco]")')
    command.set_defaults(run=run)


ENGINES = ("pinocchio", "mujoco")
"""The engines ``check --engine`` re-checks a result with."""


def run(arguments: argparse.Namespace) -> int:
    """Print the figures against their tolerances and a verdict; 0 when the physics and the constraints hold."""
    if arguments.samples is not None:
        checked_samples(arguments.samples)
    from ..audit.verify import check_result
    from ..solve.result import GaitResult

    result = GaitResult.load(arguments.result)
    if arguments.samples is not None:
        result = result.resampled(arguments.samples)
    if arguments.engine == "mujoco":
        return _mujoco(result)
    check = check_result(result)
    counts = "/".join(str(len(p["t"])) for p in result.phases)
    grid = result.gait_options().samples
    print(f"{result.robot['name']} gait {result.gait} at {result.speed:g} m/s: {result.status}, cost "
          f"{result.cost:.6g} N² m s; {counts} samples in its phases (the optimizer's grid: {grid} per phase)")
    if check.exceeded() and result.optimal:
        print(f"status optimal: every constraint holds on the optimizer's {grid}-point grid and on its dense check "
              "(solver.refinement in the file) but those it holds on the grid only (its grid_only); these samples "
              "are others between its points")
    print(check)
    feasible = result.optimal or not check.exceeded()
    constraints = ("hold on the optimizer's grid and dense check (status optimal)" if result.optimal else
                   f"hold on these samples (status {result.status})" if feasible else
                   f"FAIL (status {result.status}): this is not a gait the robot can walk")
    print(f"verdict: the physics {'holds' if check.ok else 'FAILS'}; the constraints {constraints}")
    return 0 if check.ok and feasible else EXIT_NOT_OPTIMAL


def _mujoco(result: GaitResult) -> int:
    """MuJoCo's opinion of ``result``: the largest differences against their tolerances; 0 when it agrees."""
    from ..audit.mujoco_check import check_with_mujoco

    check = check_with_mujoco(result)
    counts = "/".join(str(len(p["t"])) for p in result.phases)
    print(f"{result.robot['name']} gait {result.gait} at {result.speed:g} m/s: {result.status}; MuJoCo on its "
          f"{counts} samples")
    print(check)
    return 0 if check.ok else EXIT_NOT_OPTIMAL
