"""The files the toolkit writes: atomic writes, readable by all, and the one way speeds appear in file names."""

from __future__ import annotations

import errno
import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from .errors import DiskFull

FILE_MODE = 0o644
"""Mode of every file written (``tempfile`` creates 0600): readable by all, like any file ``open`` creates."""
SPEED_DIGITS = 3
"""Speeds are rounded to mm/s in file names and comparisons."""
NO_SPACE = (errno.ENOSPC, errno.EDQUOT)
"""The errors of a write that found no room: the disk is full, or the user's quota is."""


@contextmanager
def replaced_atomically(path: str | Path) -> Iterator[Path]:
    """A temporary file beside ``path`` to write; renamed over ``path`` (mode ``FILE_MODE``) when the block ends.

    A reader never sees a partial file, and a failed write (an exception in the block, a full disk) leaves the
    previous file (or none) and no temporary one. The folder of ``path`` must exist.

    Raises:
        DiskFull: the disk (or the quota) had no room for the file.
    """
    path = Path(path)
    temporary: Path | None = None
    try:
        handle, name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        os.close(handle)
        temporary = Path(name)
        yield temporary
        os.chmod(temporary, FILE_MODE)
        os.replace(temporary, path)
    except OSError as error:
        if temporary is not None:
            temporary.unlink(missing_ok=True)
        if error.errno in NO_SPACE:
            raise DiskFull(str(path), error.strerror or str(error)) from error
        raise
    except BaseException:
        if temporary is not None:
            temporary.unlink(missing_ok=True)
        raise


def write_atomically(path: str | Path, text: str) -> Path:
    """Write ``text`` to ``path`` through ``replaced_atomically`` (its folder created if need be); return the path.

    Raises:
        DiskFull: the disk (or the quota) had no room for the file; nothing of it is left.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with replaced_atomically(path) as temporary:
        temporary.write_text(text, encoding="utf-8")
    return path


def speed_label(speed: float) -> str:
    """A speed (m/s) in a file name: rounded to mm/s, with at least one decimal (1.0, 1.2, 0.775)."""
    text = f"{speed:.{SPEED_DIGITS}f}".rstrip("0")
    return text + "0" if text.endswith(".") else text


def result_stem(robot: str, gait: int, speed: float) -> str:
    """The name of a result's files without extension, e.g. ``table3_gait4_1.2`` (its JSON, figures, page)."""
    return f"{robot}_gait{gait}_{speed_label(speed)}"
