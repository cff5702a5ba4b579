"""What several commands share: exit codes, the problem options, the progress display."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterator
from contextlib import contextmanager

from ..errors import InvalidInput
from ..options import GaitOptions

EXIT_NOT_OPTIMAL = 1
"""A result that is not optimal (or, for ``check``, not consistent)."""
EXIT_BAD_INPUT = 2
"""Bad input: one line on stderr, nothing written."""

Commands = argparse._SubParsersAction  # the object ``add_subparsers`` returns


def add_problem_options(command: argparse.ArgumentParser) -> None:
    """The options of every command that optimizes: robot, output samples, solver, constraint grid."""
    command.add_argument("--robot", default="table3", help="shipped robot name or path of a planar biped .urdf")
    command.add_argument("--samples", type=int, default=50, help="evenly spaced output samples per phase")
    command.add_argument("--solver", choices=("optim", "slsqp"), default="optim",
                         help="this project's SQP, or SciPy's SLSQP for comparison")
    command.add_argument("--grid", type=int, default=GaitOptions.samples,
                         help="constraint grid points per phase (the paper's 20)")


def grid_options(points: int) -> GaitOptions:
    """Default constraint settings with ``points`` grid points per phase."""
    if points < 3:
        raise InvalidInput(f"--grid {points}: give at least 3 grid points per phase")
    return GaitOptions(samples=points)


@contextmanager
def progress(what: str) -> Iterator[None]:
    """Show a spinner with the elapsed time on stderr while a solve runs."""
    from tqdm import tqdm

    with tqdm(desc=f"optimizing {what}", bar_format="{desc}: {elapsed}", file=sys.stderr, leave=False) as bar:
        yield
        bar.update()
