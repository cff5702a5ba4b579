"""The ``biped-gaits`` command line (DESIGN.md section 5): one module per command, each with ``add`` and ``run``."""

from __future__ import annotations

import argparse
import os
import re
import sys
import warnings
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from typing import Any

from ..errors import BipedGaitsError, BipedGaitsWarning, DiskFull
from ..files import NO_SPACE
from . import check, explain, optimize, play, plot, reduce, report, robots, sweep
from .common import (
    EXIT_BAD_INPUT,
    EXIT_DISK_FULL,
    EXIT_INTERRUPTED,
    EXIT_TERMINATED,
    Terminated,
    terminated_as_interrupted,
)

COMMANDS = (robots, reduce, optimize, sweep, plot, report, play, check, explain)
"""The subcommands, in the order ``--help`` lists them."""

EPILOG = """examples:
  biped-gaits robots                                   the shipped robots and their parameters
  biped-gaits reduce romeo --out robots/               a humanoid of example-robot-data as a planar biped
  biped-gaits optimize --gait 1 --speed 0.5 --out g1.json --plots plots/
  biped-gaits optimize --robot my_biped.urdf --gait 4 --speed 1.0
  biped-gaits check g1.json                            re-check its physics from the URDF and the file alone
  biped-gaits explain g1.json                          what limits it, and what each limit costs
  biped-gaits play g1.json                             watch it in the browser (meshcat, Ctrl-C to stop)
  biped-gaits play g1.json --html g1.html              the same as one self-contained HTML page
  biped-gaits sweep --gaits 1,4 --speeds 0.2:1.2:0.2 && biped-gaits report    both in sweep/table3

Gaits (Table 1 of the paper): 1 flat foot + impact, 2 flat foot impactless, 3 flat foot + finite double
support, 4 toe rotation + impact, 5 toe rotation impactless, 6 toe rotation + finite double support.
Exit code 0 when the result is optimal (check: consistent), 1 when it is not, 2 on bad input, 3 when a sweep's
worker process died, 4 when a sweep's Dask cluster was lost, 5 when the disk is full, 130 on Ctrl-C, 143 on
SIGTERM."""
NEGATIVE_VALUE = re.compile(r"^-\.?\d")
"""A value that starts like a negative number (``-0.4:1.2:0.2``), which argparse would take for an option."""


def parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    top = argparse.ArgumentParser(
        prog="biped-gaits", description="Optimal cyclic walking gaits of planar bipeds with feet.",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    top.add_argument("--version", action=_Version, nargs=0, help="print the version and exit")
    commands = top.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for command in COMMANDS:
        command.add(commands)
    return top


class _Version(argparse.Action):
    """``--version``: the installed distribution's version, read only when asked."""

    def __call__(self, parser: argparse.ArgumentParser, *args: Any) -> None:
        from importlib.metadata import version

        print(f"biped-gaits {version('biped-gaits')}")
        parser.exit()


@contextmanager
def one_line_warnings() -> Iterator[None]:
    """Show each ``BipedGaitsWarning`` once, as one line ``biped-gaits: warning: ...`` on stderr.

    A command may load its robot several times (re-checking, figures, playback): the same text is shown once.
    Other warnings keep Python's own display.
    """
    shown: set[str] = set()
    default = warnings.showwarning

    def show(message: Warning | str, category: type[Warning], *where: Any, **options: Any) -> None:
        if not issubclass(category, BipedGaitsWarning):
            default(message, category, *where, **options)
        elif str(message) not in shown:
            shown.add(str(message))
            print(f"biped-gaits: warning: {message}", file=sys.stderr)

    with warnings.catch_warnings():
        warnings.simplefilter("always", BipedGaitsWarning)
        warnings.showwarning = show
        yield


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code (as the program, ``argv`` None, end the process on Ctrl-C)."""
    words = list(sys.argv[1:] if argv is None else argv)
    arguments = parser().parse_args(_attach_negative_values(words))
    arguments.command_line = words
    try:
        with one_line_warnings(), terminated_as_interrupted():
            code = int(arguments.run(arguments))
        sys.stdout.flush()  # here, so that a reader that stopped early is met below
    except DiskFull as error:
        print(f"biped-gaits: error: {error}", file=sys.stderr)
        return EXIT_DISK_FULL
    except BipedGaitsError as error:
        print(f"biped-gaits: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except Terminated:
        print("biped-gaits: terminated (SIGTERM)", file=sys.stderr)
        code = EXIT_TERMINATED
    except KeyboardInterrupt:
        print("biped-gaits: interrupted", file=sys.stderr)
        code = EXIT_INTERRUPTED
    except BrokenPipeError:  # the reader of stdout stopped (`biped-gaits check FILE | head`): nothing more to say
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # no second error when Python flushes it
        return 0
    except OSError as error:  # a full disk where a file is written without files.replaced_atomically
        if error.errno not in NO_SPACE:
            raise
        print(f"biped-gaits: error: {DiskFull(error.filename or '.', error.strerror or str(error))}", file=sys.stderr)
        return EXIT_DISK_FULL
    if code in (EXIT_INTERRUPTED, EXIT_TERMINATED) and argv is None:
        # An interrupt that passed through a C extension's import (Pinocchio's, at about 0.5 s) leaves CPython
        # marked to re-raise SIGINT at exit, which would replace 130 by a death by signal: end here.
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    return code


def _attach_negative_values(words: list[str]) -> list[str]:
    """``--option -0.4:...`` as ``--option=-0.4:...``, so that the command's own check explains a negative value."""
    out: list[str] = []
    for word in words:
        if out and NEGATIVE_VALUE.match(word) and out[-1].startswith("--") and "=" not in out[-1]:
            out[-1] = f"{out[-1]}={word}"
        else:
            out.append(word)
    return out
