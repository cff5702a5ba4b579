"""One writer per sweep folder: a lock file held (``fcntl.flock``) for the sweep's lifetime.

``.lock`` in the folder records the pid and host of the sweep that holds it and a run id; a second sweep of the
same folder is refused with that pid. The workers (a process pool's, or a Dask cluster's that sees the folder)
check before each write that the sweep they write for still runs (``still_running``): its run id is in the file
and the file is locked. So a worker that outlives its sweep (a Dask worker after its scheduler was lost, or
after the sweep ended on an error) writes nothing more: at most a write that had passed the check when the
sweep ended, within the time of one rename.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import socket
import uuid
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO

from ..errors import InvalidInput

LOCK = ".lock"
"""The lock file of a sweep folder."""


class SweepFolderLocked(InvalidInput):
    """A sweep folder that another running sweep writes."""


@dataclass
class SweepLock:
    """The lock of one sweep folder, held from ``acquire`` to ``release``.

    Attributes:
        directory: the sweep folder (created if need be).
        run: this sweep's id, written in the lock file for the workers to compare (``still_running``).
    """

    directory: Path
    run: str = field(default_factory=lambda: uuid.uuid4().hex)
    _stream: IO[str] | None = field(default=None, repr=False)

    @property
    def path(self) -> Path:
        """The lock file."""
        return self.directory / LOCK

    def acquire(self) -> SweepLock:
        """Take the folder's lock (creating the folder) and record who holds it.

        Raises:
            SweepFolderLocked: another sweep holds it (the message gives its pid and host).
        """
        self.directory.mkdir(parents=True, exist_ok=True)
        while True:
            stream = open(self.path, "a+", encoding="utf-8")
            try:
                fcntl.flock(stream, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                stream.seek(0)
                holder = _holder(stream.read())
                stream.close()
                raise SweepFolderLocked(f"'{self.directory}' is being written by another sweep ({holder}): wait "
                                        "for it to end or stop it, or choose another --out") from None
            # The holder before may have removed the file between our open and our lock: lock the one in place.
            if os.path.exists(self.path) and os.path.samestat(os.fstat(stream.fileno()), os.stat(self.path)):
                break
            stream.close()
        stream.seek(0)
        stream.truncate()
        stream.write(json.dumps({"pid": os.getpid(), "host": socket.gethostname(), "run": self.run}))
        stream.flush()
        self._stream = stream
        return self

    def release(self) -> None:
        """Remove the lock file and let the lock go (a worker still running then writes nothing more)."""
        if self._stream is not None:
            with contextlib.suppress(FileNotFoundError):
                self.path.unlink()
            self._stream.close()  # closing the last descriptor of the file lets the lock go
            self._stream = None

    def __enter__(self) -> SweepLock:
        return self.acquire()

    def __exit__(self, *error: object) -> None:
        self.release()


def _holder(text: str) -> str:
    """Who holds a lock, in words, from the lock file's text."""
    try:
        record = json.loads(text)
        return f"pid {record['pid']} on {record['host']}"
    except (ValueError, KeyError, TypeError):
        return "a process that has not yet written its pid"


def still_running(directory: Path, run: str) -> bool:
    """Whether the sweep ``run`` still holds the lock of ``directory`` (called by its workers before each write).

    The lock file names ``run``, and a lock is held on it (a shared lock cannot be taken beside the sweep's).
    """
    try:
        stream = open(directory / LOCK, encoding="utf-8")
    except FileNotFoundError:
        return False
    with stream:
        try:
            if json.loads(stream.read()).get("run") != run:
                return False
        except (ValueError, AttributeError):
            return False
        try:
            fcntl.flock(stream, fcntl.LOCK_SH | fcntl.LOCK_NB)
        except BlockingIOError:
            return True
        return False
