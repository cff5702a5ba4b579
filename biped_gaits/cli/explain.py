"""``biped-gaits explain``: what limits an optimal gait, and what each limit costs."""

from __future__ import annotations

import argparse
import json

from .common import Commands


def add(commands: Commands) -> None:
    """Register the command and its options."""
    command = commands.add_parser(
        "explain", help="what limits an optimal gait and what each limit costs (sensitivities of the cost)",
        description="List the limits that bind at the optimum of RESULT.json (a joint's torque or speed, "
                    "friction, the smallest normal force, the ZMP against heel or toe, clearance, the torso or "
                    "joint ranges, the shortest double support or toe rotation), where in the half step they "
                    "bind, and the derivative of the cost with respect to each, in the limit's own units and "
                    "in percent of cost per percent of the limit (from the multipliers at the optimum: the "
                    "envelope theorem). Exit 1 when the result is not optimal.")
    command.add_argument("result", metavar="RESULT.json", help="an optimal result file (biped-gaits optimize --out)")
    command.add_argument("--json", action="store_true",
                         help="print a JSON list of {limit, kind, joint, value, unit, where, sensitivity, "
                              "relative}, sorted by |relative|")
    command.set_defaults(run=run)


def run(arguments: argparse.Namespace) -> int:
    """Print the binding limits and their costs."""
    from ..errors import InvalidInput
    from ..solve.explanations import explain, format_explanation
    from ..solve.result import GaitResult
    from .common import EXIT_NOT_OPTIMAL

    result = GaitResult.load(arguments.result)
    try:
        explanation = explain(result)
    except InvalidInput as error:
        print(f"{result.robot['name']} gait {result.gait} at {result.speed:g} m/s: {error}")
        return EXIT_NOT_OPTIMAL
    if arguments.json:
        print(json.dumps([binding.record() for binding in explanation.bindings], indent=1, allow_nan=False))
        return 0
    print(f"{result.robot['name']} gait {result.gait} at {result.speed:g} m/s: {result.status}, cost "
          f"{result.cost:.6g} N² m s")
    print(format_explanation(explanation))
    return 0
