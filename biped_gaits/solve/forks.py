"""Independent calls side by side on forked processes: the starts of one ``optimize`` call.

A forked child shares the parent's loaded robot and problem (nothing is pickled on the way in); only each
call's return value comes back, pickled through a pipe. Forking is used only where it is safe and useful:
on Linux (macOS's system libraries are not safe to fork), in the main thread of a process that is not itself
a pool's worker (a sweep's workers already use every core; a daemonic process may not fork), when this process
may run on more than one core.
"""

from __future__ import annotations

import ctypes
import multiprocessing
import os
import signal
import sys
import threading
from collections.abc import Callable, Sequence
from typing import Any, TypeVar

from ..errors import InvalidInput

Result = TypeVar("Result")
INTERRUPTED_EXIT = 130
"""A child's exit code on Ctrl-C: 128 + SIGINT, as the command line's."""


def checked_workers(workers: int | None) -> int | None:
    """``workers`` when it is None or a positive number of processes.

    Raises:
        InvalidInput: for anything else.
    """
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise InvalidInput(f"workers {workers!r}: give a positive number of processes (1 runs the starts in turn)")
    return workers


def available_cores() -> int:
    """The cores this process may run on (its affinity)."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


PR_SET_PDEATHSIG = 1
"""Linux's ``prctl`` option: the signal a process gets when its parent ends (``<linux/prctl.h>``)."""


def die_with_parent(parent: int) -> None:
    """In a child process: be killed (SIGKILL) when its parent ``parent`` (a pid) ends, however it ends.

    Linux's ``prctl(PR_SET_PDEATHSIG)``, so that a worker never outlives a sweep or an ``optimize`` killed with
    ``kill -9``; a parent that ended before the call ends the child at once. Elsewhere than on Linux, nothing.
    The signal comes when the thread that forked the child ends: the main thread, here.
    """
    if not sys.platform.startswith("linux"):
        return
    ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
    if os.getppid() != parent:
        os._exit(1)


_POOL_WORKER = False
"""Whether this process is a worker of a pool that already uses every core (``serve_in_turn``)."""


def serve_in_turn() -> None:
    """In a pool's worker process: run every call's starts in this process (``can_fork`` is False from now)."""
    global _POOL_WORKER
    _POOL_WORKER = True


def can_fork() -> bool:
    """Whether this process may fork workers: on Linux, in the main thread, not in a pool's (or daemonic) worker."""
    return (sys.platform.startswith("linux")
            and threading.current_thread() is threading.main_thread()
            and not _POOL_WORKER
            and not multiprocessing.current_process().daemon)


def default_workers(calls: int) -> int:
    """Processes for ``calls`` independent calls: one per call up to the available cores (1 without ``can_fork``)."""
    return max(1, min(calls, available_cores())) if can_fork() else 1


def run_all(calls: Sequence[Callable[[], Result]], workers: int) -> list[Result]:
    """``[call() for call in calls]``, the calls dealt in turn to this process and ``workers − 1`` forked children.

    This process takes the first call (and every ``workers``-th after it), child ``k`` the ``k``-th; each runs
    its share in order. An exception raised by a call is raised here once every child has ended (the first one
    in the calls' order); a child that dies without an answer raises ``ChildProcessError``.
    """
    workers = max(1, min(workers, len(calls)))
    if workers == 1:
        return [call() for call in calls]
    context = multiprocessing.get_context("fork")
    children = []
    for k in range(1, workers):
        receiver, sender = context.Pipe(duplex=False)
        share = list(range(k, len(calls), workers))
        process = context.Process(target=_serve, args=(sender, [calls[i] for i in share], os.getpid()),
                                  daemon=True)
        process.start()
        sender.close()
        children.append((process, receiver, share))
    outcomes: dict[int, tuple[bool, Any]] = {}
    try:
        for i in range(0, len(calls), workers):
            outcomes[i] = _outcome(calls[i])
    except BaseException:  # KeyboardInterrupt: stop the children, and wait for none
        for process, _, _ in children:
            process.terminate()
        raise
    finally:
        for process, receiver, share in children:
            try:
                answers = receiver.recv()
            except EOFError:
                answers = None
            receiver.close()
            process.join()
            outcomes |= dict(zip(share, answers or [(False, ChildProcessError(
                f"a worker process ended with code {process.exitcode} before it answered"))] * len(share),
                strict=True))
    for i in range(len(calls)):
        ok, value = outcomes[i]
        if not ok:
            raise value
    return [outcomes[i][1] for i in range(len(calls))]


def _outcome(call: Callable[[], Result]) -> tuple[bool, Any]:
    """``(True, call())``, or ``(False, the exception it raised)``."""
    try:
        return True, call()
    except Exception as error:
        return False, error


def _serve(sender: Any, calls: list[Callable[[], Any]], parent: int) -> None:
    """In a child of ``parent`` (a pid): run ``calls`` in order and send their outcomes back.

    Ctrl-C reaches the whole process group: the parent says so, and the child ends without a word (no
    ``Process ForkProcess-1: Traceback``), with the shell's code for SIGINT. SIGTERM (the parent's ``terminate``)
    ends it at once, and so does the end of its parent (``die_with_parent``).
    """
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    die_with_parent(parent)
    try:
        sender.send([_outcome(call) for call in calls])
        sender.close()
    except KeyboardInterrupt:
        os._exit(INTERRUPTED_EXIT)
