"""The files the toolkit writes: atomic writes, readable by all, and the one way speeds appear in file names."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

FILE_MODE = 0o644
"""Mode of every file written (``tempfile`` creates 0600): readable by all, like any file ``open`` creates."""
SPEED_DIGITS = 3
"""Speeds are rounded to mm/s in file names and comparisons."""


def write_atomically(path: str | Path, text: str) -> Path:
    """Write ``text`` to ``path`` through a temporary file renamed over it (mode ``FILE_MODE``); return the path.

    A reader never sees a partial file, and a failed write leaves the previous file (or none).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "w", encoding="utf-8") as stream:
            stream.write(text)
        os.chmod(temporary, FILE_MODE)
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise
    return path


def speed_label(speed: float) -> str:
    """A speed (m/s) in a file name: rounded to mm/s, with at least one decimal (1.0, 1.2, 0.775)."""
    text = f"{speed:.{SPEED_DIGITS}f}".rstrip("0")
    return text + "0" if text.endswith(".") else text


def result_stem(robot: str, gait: int, speed: float) -> str:
    """The name of a result's files without extension, e.g. ``table3_gait4_1.2`` (its JSON, figures, page)."""
    return f"{robot}_gait{gait}_{speed_label(speed)}"
