"""``biped-gaits report``: one Markdown page of a sweep."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..errors import InvalidInput
from .common import Commands, default_sweep_folder, output_folder


def add(commands: Commands) -> None:
    """Register the command and its options."""
    command = commands.add_parser(
        "report", help="one Markdown page of a sweep: figures, best gait per speed, maximum speeds, toe gains",
        description="Write REPORT.md and its figures for the sweep in SWEEP_DIR (default sweep/ROBOT, where "
                    "biped-gaits sweep writes by default).")
    command.add_argument("source", nargs="?", metavar="SWEEP_DIR", help="a sweep directory")
    command.add_argument("--robot", default="table3", help="the robot, for the default directory sweep/ROBOT")
    command.add_argument("--out", metavar="DIR", help="where to write the report (default: the sweep directory)")
    command.set_defaults(run=run)


def run(arguments: argparse.Namespace) -> int:
    """Write the report."""
    from biped_gaits.viz.report import write_report

    from ..study.store import Store

    source = Path(arguments.source) if arguments.source else default_sweep_folder(arguments.robot)
    out = output_folder(arguments.out or source, "--out")
    results = Store(source).results() if source.is_dir() else []
    if not results:
        raise InvalidInput(f"'{source}' holds no result files: run `biped-gaits sweep --robot {arguments.robot}` "
                           "first (it writes there), or give a sweep directory")
    print(f"report {write_report(results, out)}")
    return 0
