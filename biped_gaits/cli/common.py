"""What several commands share: exit codes, the problem options, the progress display."""

from __future__ import annotations

import argparse
import sys
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from ..errors import InvalidInput
from ..options import GaitOptions

EXIT_NOT_OPTIMAL = 1
"""A result that is not optimal (or, for ``check``, not consistent)."""
EXIT_BAD_INPUT = 2
"""Bad input: one line on stderr, nothing written."""
EXIT_INTERRUPTED = 130
"""Ctrl-C: 128 + SIGINT, the shell's convention."""

Commands = argparse._SubParsersAction  # the object ``add_subparsers`` returns


def add_problem_options(command: argparse.ArgumentParser) -> None:
    """The options of every command that optimizes: robot, output samples, solver, constraint grid."""
    command.add_argument("--robot", default="table3", help="shipped robot name or path of a planar biped .urdf")
    command.add_argument("--samples", type=int, default=50, help="evenly spaced output samples per phase")
    command.add_argument("--solver", choices=("optim", "slsqp"), default="optim",
                         help="this project's SQP, or SciPy's SLSQP for comparison")
    command.add_argument("--grid", type=int, default=GaitOptions.samples,
                         help="constraint grid points per phase (the paper's 20)")


def default_sweep_folder(robot: str) -> Path:
    """The folder ``sweep`` writes and ``report`` reads by default: ``sweep/NAME`` (a URDF's file name)."""
    return Path("sweep") / (Path(robot).stem if robot.endswith(".urdf") else robot)


def output_file(path: str | Path, option: str, suffix: str = ".json") -> Path:
    """The file an option names, checked before any work: not a folder, in a folder that can be written.

    Raises:
        InvalidInput: ``path`` is a folder, lies below a file, or its folder cannot be written.
    """
    target = Path(path)
    if target.is_dir():
        raise InvalidInput(f"{option} {path}: that is a folder; give a file name in it, e.g. "
                           f"{target / ('gait' + suffix)}")
    _check_writable(target.parent, option, path)
    return target


def output_folder(path: str | Path, option: str) -> Path:
    """The folder an option names, checked before any work: not a file, and it or its parent can be written.

    Raises:
        InvalidInput: ``path`` is a file, lies below a file, or cannot be created or written.
    """
    target = Path(path)
    if target.exists() and not target.is_dir():
        raise InvalidInput(f"{option} {path}: that is a file, not a folder; give a folder")
    _check_writable(target, option, path)
    return target


def _check_writable(folder: Path, option: str, path: str | Path) -> None:
    """Raise ``InvalidInput`` unless a file can be created in ``folder`` (or in its nearest existing ancestor).

    It tries: the permission bits alone miss /proc, read-only mounts and the root user.
    """
    existing = folder
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent
    if not existing.is_dir():
        raise InvalidInput(f"{option} {path}: '{existing}' is a file, not a folder")
    try:
        with tempfile.TemporaryFile(dir=existing):
            pass
    except OSError as error:
        raise InvalidInput(f"{option} {path}: cannot write in '{existing}' ({error.strerror or error})") from error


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
