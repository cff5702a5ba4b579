"""``biped-gaits plot``: the figures of a result or of a sweep directory."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..errors import InvalidInput
from .common import Commands, output_folder


def add(commands: Commands) -> None:
    """Register the command and its options."""
    command = commands.add_parser(
        "plot", help="figures of a result (stick diagram, torques, forces, ZMP) or of a sweep (cost-speed curves)",
        description="Draw the figures of RESULT.json, or of every result in SWEEP_DIR, as PNG and SVG.")
    command.add_argument("source", metavar="RESULT.json|SWEEP_DIR", help="a result file or a sweep directory")
    command.add_argument("--out", metavar="DIR", help="where to write the figures (default: beside the source)")
    command.set_defaults(run=run)


def run(arguments: argparse.Namespace) -> int:
    """Draw and list the figures."""
    from biped_gaits.viz.figures import result_figures
    from biped_gaits.viz.sweep_figures import sweep_figures

    from ..solve.result import GaitResult
    from ..study.store import Store

    source = Path(arguments.source)
    out = output_folder(arguments.out or (source if source.is_dir() else source.parent), "--out")
    if source.is_dir():
        results = Store(source).results()
        if not results:
            raise InvalidInput(f"'{source}' holds no result files: give a sweep directory (biped-gaits sweep --out)")
        written = sweep_figures(results, out)
    else:
        written = result_figures(GaitResult.load(source), out)
    for path in written:
        print(f"figure {path}")
    return 0
