"""``biped-gaits report``: one Markdown page of a sweep, or one HTML page to explore one or several sweeps."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..errors import InvalidInput
from .common import Commands, default_sweep_folder, output_file, output_folder


def add(commands: Commands) -> None:
    """Register the command and its options."""
    command = commands.add_parser(
        "report", help="a sweep's Markdown report (figures, best gait per speed, maximum speeds, toe gains), or "
                       "with --html one offline page to explore several sweeps",
        description="Write REPORT.md and its figures for the sweep in SWEEP_DIR (default sweep/ROBOT, where "
                    "biped-gaits sweep writes by default); with --html, write instead one self-contained HTML page "
                    "of every SWEEP_DIR given (a robot a tab): each point of its cost-speed chart opens that gait "
                    "(its stick figure walking, its time histories, its binding limits).")
    command.add_argument("sources", nargs="*", metavar="SWEEP_DIR", help="sweep directories (several with --html)")
    command.add_argument("--robot", default="table3", help="the robot, for the default directory sweep/ROBOT")
    command.add_argument("--out", metavar="DIR", help="where to write the report (default: the sweep directory)")
    command.add_argument("--html", metavar="FILE.html", help="write the explorer page of the sweeps to FILE.html")
    command.set_defaults(run=run)


def run(arguments: argparse.Namespace) -> int:
    """Write the report, or the explorer page (saying on stderr what it left out)."""
    sources = [Path(s) for s in arguments.sources] or [default_sweep_folder(arguments.robot)]
    if arguments.html:
        from biped_gaits.viz.explorer import write_explorer

        if arguments.out:
            raise InvalidInput("--out is the Markdown report's folder: with --html, the page goes to --html's file")
        page, notes = write_explorer(sources, output_file(arguments.html, "--html", ".html"))
        for note in notes:
            print(f"biped-gaits: warning: {note}", file=sys.stderr)
        print(f"page {page} ({page.stat().st_size / 1e6:.1f} MB): open it in a browser")
        return 0
    from biped_gaits.viz.report import write_report

    from ..study.store import Store

    if len(sources) > 1:
        raise InvalidInput(f"{len(sources)} sweep directories: the Markdown report is of one; give one, or write "
                           "one page of them all with --html FILE.html")
    source = sources[0]
    out = output_folder(arguments.out or source, "--out")
    results = Store(source).results() if source.is_dir() else []
    if not results:
        raise InvalidInput(f"'{source}' holds no result files: run `biped-gaits sweep --robot {arguments.robot}` "
                           "first (it writes there), or give a sweep directory")
    print(f"report {write_report(results, out)}")
    return 0
