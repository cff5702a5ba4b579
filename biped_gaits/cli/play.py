"""``biped-gaits play``: a result in the browser, live or as one HTML page."""

from __future__ import annotations

import argparse
import sys

from .common import Commands, output_file


def add(commands: Commands) -> None:
    """Register the command and its options."""
    command = commands.add_parser(
        "play", help="watch a result in the browser: live meshcat, or a self-contained HTML page",
        description="Show several steps of the gait of RESULT in meshcat (served on 127.0.0.1 until Ctrl-C), "
                    "or write them as one HTML page that needs no server (--html).")
    command.add_argument("result", metavar="RESULT.json", help="a result file (biped-gaits optimize --out)")
    command.add_argument("--html", metavar="FILE", help="write the page to FILE and exit instead of serving")
    command.set_defaults(run=run)


def run(arguments: argparse.Namespace) -> int:
    """Write the page, or serve until Ctrl-C or SIGTERM (the meshcat server stopped either way)."""
    from biped_gaits import viz

    from ..solve.result import GaitResult

    html = output_file(arguments.html, "--html", ".html") if arguments.html else None
    result = GaitResult.load(arguments.result)
    if not result.optimal:
        print(f"biped-gaits: warning: {arguments.result} is not an optimal gait (status {result.status}: "
              f"{result.message}); the motion shown may break its constraints (biped-gaits check says which)",
              file=sys.stderr)
    if html:
        print(f"page {viz.export_html(result, html)}")
        return 0
    playback = viz.play(result)
    print("biped-gaits: serving on 127.0.0.1; press Ctrl-C to stop", file=sys.stderr)
    try:  # until Ctrl-C (exit 130) or SIGTERM (143: ``common.terminated_as_interrupted``), the server stopped
        playback.server.wait()
    finally:
        playback.close()
    return 0
