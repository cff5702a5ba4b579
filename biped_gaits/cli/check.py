"""``biped-gaits check``: re-check a result file's physics and constraints from the URDF and the file alone."""

from __future__ import annotations

import argparse

from ..errors import InvalidInput
from .common import EXIT_NOT_OPTIMAL, Commands


def add(commands: Commands) -> None:
    """Register the command and its options."""
    command = commands.add_parser(
        "check", help="re-check a result: equations of motion, contacts, periodicity, toe under-actuation, limits",
        description="Re-check RESULT.json with nothing but its robot's URDF: the equations of motion with the "
                    "stated torques and forces at every sample, the contact points held, the periodicity after "
                    "the leg exchange, the toe rotation's free pivot (the angular momentum about the toe changes "
                    "by the moment of gravity alone, the force acts at the toe), the cost by quadrature, and the "
                    "largest violation of every constraint on the samples. Exit 0 when the physics holds to "
                    "roundoff, 1 when it does not.")
    command.add_argument("result", metavar="RESULT.json", help="a result file (biped-gaits optimize --out)")
    command.add_argument("--samples", type=int, metavar="N",
                         help="first recompute the motion from the file's parameters with N samples per phase "
                              "(the motion the optimizer saw), to see the constraints between its grid points "
                              "(e.g. 200, its dense check)")
    command.set_defaults(run=run)


def run(arguments: argparse.Namespace) -> int:
    """Print the figures against their tolerances; 0 when the physics is consistent."""
    from ..result import GaitResult
    from ..verify import check_result

    result = GaitResult.load(arguments.result)
    if arguments.samples is not None:
        if arguments.samples < 3:
            raise InvalidInput(f"--samples {arguments.samples}: give at least 3 samples per phase")
        result = result.resampled(arguments.samples)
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
    return 0 if check.ok else EXIT_NOT_OPTIMAL
