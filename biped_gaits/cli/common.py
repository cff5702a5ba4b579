"""What several commands share: exit codes, the problem options, the progress display."""

from __future__ import annotations

import argparse
import math
import signal
import sys
import tempfile
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

from ..errors import InvalidInput, UnknownGait
from ..options import CLEARANCE_PROFILES, PRESETS, GaitOptions, JointRange, check_output_samples
from ..solve.live import Leading

GAIT_NUMBERS = range(1, 7)
"""The gaits of Table 1 (checked here, before the robot and the gaits' modules are loaded)."""

EXIT_NOT_OPTIMAL = 1
"""A result that is not optimal (or, for ``check``, not consistent)."""
EXIT_BAD_INPUT = 2
"""Bad input: one line on stderr, nothing written."""
EXIT_WORKER_LOST = 3
"""A sweep's worker process died (killed, out of memory): the results so far are kept; ``--resume`` continues."""
EXIT_CLUSTER_LOST = 4
"""A sweep's Dask cluster was lost (its scheduler, or every worker for ``--worker-timeout``): the results so far
are kept; ``--resume`` continues."""
EXIT_DISK_FULL = 5
"""No room left on the disk (or in the quota) for a file: nothing partial is written; a sweep keeps its results
and ``--resume`` continues once there is room."""
EXIT_INTERRUPTED = 130
"""Ctrl-C: 128 + SIGINT, the shell's convention."""
EXIT_TERMINATED = 143
"""SIGTERM (``kill``): 128 + SIGTERM, the shell's convention; handled as Ctrl-C is (a sweep keeps its results and
prints the command that resumes it)."""


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main thread (``terminated_as_interrupted``): stopped as Ctrl-C stops a command."""


@contextmanager
def terminated_as_interrupted() -> Iterator[None]:
    """While the block runs, SIGTERM raises ``Terminated`` (a ``KeyboardInterrupt``) instead of killing the process.

    So a command ends on ``kill`` as on Ctrl-C: its workers and servers stopped, what is written kept. Only in the
    main thread (where Python runs signal handlers); the previous handler comes back after the block.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def stop(number: int, frame: object) -> None:
        raise Terminated

    previous = signal.signal(signal.SIGTERM, stop)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)

Commands = argparse._SubParsersAction  # the object ``add_subparsers`` returns


class HelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """``--help`` with each default once: none shown where the help names it or where there is none."""

    def _get_help_string(self, action: argparse.Action) -> str | None:
        text = action.help or ""
        if "default" in text or action.default in (None, [], False) or action.default is argparse.SUPPRESS:
            return text
        return super()._get_help_string(action)


def checked_gait(gait: int) -> int:
    """``gait`` when it is one of Table 1's, else ``UnknownGait``."""
    if gait not in GAIT_NUMBERS:
        raise UnknownGait(gait)
    return gait


def checked_speed(speed: float, option: str = "--speed") -> float:
    """``speed`` (m/s) when finite and positive, else ``InvalidInput``."""
    if not (math.isfinite(speed) and speed > 0.0):
        raise InvalidInput(f"{option} {speed:g}: give a finite positive walking speed in m/s, e.g. 0.5")
    return speed


def checked_samples(samples: int) -> int:
    """``--samples`` within ``options.OUTPUT_SAMPLES``, checked before any work."""
    return check_output_samples(samples, "--samples")


def robot_stem(robot: str) -> str:
    """The name a robot argument gives its files: a shipped name, or a URDF's file name without ``.urdf``."""
    return Path(robot).stem if robot.endswith(".urdf") else robot


def add_problem_options(command: argparse.ArgumentParser,
                        first: Callable[[argparse.ArgumentParser], None] | None = None) -> None:
    """The options of every command that optimizes: robot, output samples, solver, constraint grid.

    ``first`` adds the command's own first options right after ``--robot`` (``--help`` lists them in that order).
    """
    command.add_argument("--robot", default="table3", help="shipped robot name or path of a planar biped .urdf")
    if first is not None:
        first(command)
    command.add_argument("--samples", type=int, default=50, help="evenly spaced output samples per phase (3 to 1000)")
    command.add_argument("--solver", choices=("optim", "slsqp"), default="optim",
                         help="this project's SQP, or SciPy's SLSQP for comparison")
    command.add_argument("--grid", type=int, default=GaitOptions.samples,
                         help="constraint grid points per phase (the paper's 20)")
    command.add_argument("--clearance-profile", choices=CLEARANCE_PROFILES, default=GaitOptions.clearance_profile,
                         help="the swing foot stays above 3 cm × sin(π p): p its horizontal progress from lift-off "
                              "to touchdown (position), or the time through the single support (time)")
    command.add_argument("--min-toe-rotation", type=float, default=GaitOptions.min_toe_rotation, metavar="SECONDS",
                         help="shortest toe rotation of gaits 4 to 6, s (0: none); a rotation that vanishes makes "
                              "its time law singular (e.g. 0.01)")
    command.add_argument("--joint-range", action="append", default=[], metavar="JOINT=LOW:HIGH",
                         help="replace a joint's position range, degrees, JOINT a role (hip, knee, ankle: both legs) "
                              "or a URDF joint name; an empty end keeps the URDF's (knee=0: lets the knees "
                              "stretch fully); repeat for several joints")
    command.add_argument("--preset", choices=sorted(PRESETS),
                         help="named joint ranges: straight-knees = knee=0: (the release before the 6° knee range)")


def default_sweep_folder(robot: str) -> Path:
    """The folder ``sweep`` writes and ``report`` reads by default: ``sweep/NAME`` (a URDF's file name)."""
    return Path("sweep") / robot_stem(robot)


def output_file(path: str | Path, option: str, suffix: str = ".json") -> Path:
    """The file an option names, checked before any work: not a folder, in a folder that can be written.

    Its folder may be missing (it is then created), not the folder above it.

    Raises:
        InvalidInput: ``path`` is a folder, lies below a file or a missing folder, or its folder cannot be written.
    """
    target = Path(path)
    if target.is_dir():
        raise InvalidInput(f"{option} {path}: that is a folder; give a file name in it, e.g. "
                           f"{target / ('gait' + suffix)}")
    _check_last_folder(target.parent, option, path)
    _check_writable(target.parent, option, path)
    return target


def output_folder(path: str | Path, option: str, parents: bool = False) -> Path:
    """The folder an option names, checked before any work: not a file, and it or its parent can be written.

    The folder may be missing (it is then created), not the one above it unless ``parents`` (a default folder).

    Raises:
        InvalidInput: ``path`` is a file, lies below a file or a missing folder, or cannot be created or written.
    """
    target = Path(path)
    if target.exists() and not target.is_dir():
        raise InvalidInput(f"{option} {path}: that is a file, not a folder; give a folder")
    if not parents:
        _check_last_folder(target, option, path)
    _check_writable(target, option, path)
    return target


def _check_last_folder(folder: Path, option: str, path: str | Path) -> None:
    """Raise ``InvalidInput`` when ``folder`` and the folder above it are both missing.

    A mistyped path, most likely: a command creates the last folder of a path at most.
    """
    above = folder.absolute().parent
    if not folder.exists() and not above.exists():
        raise InvalidInput(f"{option} {path}: the folder '{above}' does not exist; create it first, or give a path "
                           "in an existing folder (only the last folder is created)")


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


def problem_options(arguments: argparse.Namespace) -> GaitOptions:
    """The constraint settings of ``add_problem_options``'s arguments."""
    if arguments.grid < 3:
        raise InvalidInput(f"--grid {arguments.grid}: give at least 3 grid points per phase")
    checked_samples(arguments.samples)
    ranges: tuple[JointRange, ...] = PRESETS[arguments.preset] if arguments.preset else ()
    given = tuple(parse_joint_range(text) for text in arguments.joint_range)
    for joint, _, _ in given:
        if any(joint == preset_joint for preset_joint, _, _ in ranges):
            raise InvalidInput(f"--joint-range {joint}=... and --preset {arguments.preset} both set the range of "
                               f"'{joint}': give one of them")
    ranges += given
    return GaitOptions(samples=arguments.grid, clearance_profile=arguments.clearance_profile, joint_ranges=ranges,
                       min_toe_rotation=arguments.min_toe_rotation)


def parse_joint_range(text: str) -> JointRange:
    """``JOINT=LOW:HIGH`` in degrees (an end may be empty: the URDF's) as a ``JointRange`` in rad."""
    joint, _, ends = text.partition("=")
    low, colon, high = ends.partition(":")
    try:
        if not joint or not colon:
            raise ValueError
        degrees = [None if not end.strip() else float(end) for end in (low, high)]
    except ValueError:
        raise InvalidInput(f"--joint-range '{text}': write JOINT=LOW:HIGH in degrees, e.g. knee=6:140 or knee=0:"
                           ) from None
    if any(end is not None and not math.isfinite(end) for end in degrees):
        raise InvalidInput(f"--joint-range '{text}': give finite angles in degrees, e.g. knee=6:140")
    if degrees[0] is not None and degrees[1] is not None and not degrees[0] < degrees[1]:
        raise InvalidInput(f"--joint-range '{text}': the lower end {degrees[0]:g}° must be below the upper end "
                           f"{degrees[1]:g}°")
    values = [None if end is None else math.radians(end) for end in degrees]
    return joint.strip(), values[0], values[1]


@contextmanager
def progress(what: str) -> Iterator[Callable[[Leading], None] | None]:
    """On a terminal, a line on stderr while a solve runs: the elapsed time and the leading start's iteration.

    Yields ``optimize``'s ``progress`` callback (None when stderr is not a terminal: no carriage-return updates
    in a redirected log). With no monitor thread: ``optimize`` forks its starts' processes meanwhile
    (``biped_gaits.solve.forks``).
    """
    if not sys.stderr.isatty():
        yield None
        return
    from tqdm import tqdm

    tqdm.monitor_interval = 0
    with tqdm(desc=f"optimizing {what}", bar_format="{desc}: {elapsed}{postfix}", file=sys.stderr,
              leave=False) as bar:
        yield lambda leading: bar.set_postfix_str(str(leading))
        bar.update()
