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
                         help="first recompute the motion from the file's parameters with N samples per phase, "
                              "to see the constraints between the optimizer's grid points (e.g. 200)")
    command.set_defaults(run=run)


def run(arguments: argparse.Namespace) -> int:
    """Print the figures against their tolerances; 0 when the physics is consistent."""
    from ..optimize import FEASIBILITY_TOLERANCE
    from ..result import GaitResult
    from ..verify import PHYSICS_TOLERANCES, check_result

    result = GaitResult.load(arguments.result)
    if arguments.samples is not None:
        if arguments.samples < 3:
            raise InvalidInput(f"--samples {arguments.samples}: give at least 3 samples per phase")
        result = result.resampled(arguments.samples)
    check = check_result(result)
    toe = any(p["kind"] == "toe_rotation" for p in result.phases)
    counts = "/".join(str(len(p["t"])) for p in result.phases)
    print(f"{result.robot['name']} gait {result.gait} at {result.speed:g} m/s: {result.status}, cost "
          f"{result.cost:.6g} N² m s; {counts} samples in its phases "
          f"(the optimizer's grid: {result.gait_options().samples} per phase)")
    print(f"{'physics':24} {'largest error':>13} {'tolerance':>10}")
    failures = check.failures()
    for name, tolerance in PHYSICS_TOLERANCES.items():
        if name in ("under_actuation", "toe_centre_of_pressure") and not toe:
            continue
        verdict = "FAILS" if name in failures else "ok"
        print(f"{name:24} {getattr(check, name):13.2e} {tolerance:10.0e}  {verdict}")
    print(f"{'constraint':24} {'largest value':>13}  (scaled, holds where <= 0)")
    for name, value in check.violations.items():
        print(f"{name:24} {value:13.3g}  {'violated on these samples' if value > FEASIBILITY_TOLERANCE else 'holds'}")
    if failures:
        print("inconsistent: " + ", ".join(f"{k} {v:.3g} > {PHYSICS_TOLERANCES[k]:g}" for k, v in failures.items()))
        return EXIT_NOT_OPTIMAL
    print("consistent: the physics holds to roundoff" + ("; a constraint violated here is violated between the "
          "grid points the optimizer saw (its status covers that grid; optimize --grid N refines it)"
          if max(check.violations.values(), default=0.0) > FEASIBILITY_TOLERANCE else ""))
    return 0
