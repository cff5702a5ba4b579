"""``biped-gaits sweep``: gaits over speeds by continuation, into a resumable directory."""

from __future__ import annotations

import argparse
import shlex
import sys
from concurrent.futures import BrokenExecutor

from ..errors import DiskFull, InvalidInput, SweepStopped
from ..options import PORTFOLIO_EVERY, WORKER_TIMEOUT
from .common import (
    EXIT_CLUSTER_LOST,
    EXIT_DISK_FULL,
    EXIT_INTERRUPTED,
    EXIT_TERMINATED,
    EXIT_WORKER_LOST,
    Commands,
    HelpFormatter,
    Terminated,
    add_problem_options,
    default_sweep_folder,
    output_folder,
    problem_options,
)


def add(commands: Commands) -> None:
    """Register the command and its options."""
    command = commands.add_parser(
        "sweep", help="optimize gaits over a range of speeds by continuation into a resumable directory",
        description="Solve each gait at each speed: its anchor speed (0.35 sqrt(g l)) from the default starts, "
                    "then up and down from there, warm-starting every speed from the optima carried from its "
                    "solved neighbour; one result file per (gait, speed) and an index.json (robot, gaits, speeds, "
                    "options) in --out. A killed or interrupted run continues with --resume and the same options.",
        formatter_class=HelpFormatter)
    add_problem_options(command)
    command.add_argument("--gaits", default="1,2,3,4,5,6", help="comma-separated gaits of Table 1")
    command.add_argument("--speeds", default="0.1:1.5:0.1",
                         help="START:STOP:STEP (m/s, STOP included, START <= STOP) or a list")
    command.add_argument("--out", help="directory of the results (default sweep/ROBOT, where report looks)")
    command.add_argument("--workers", type=int, default=2,
                         help="worker processes, at least 1 (each gait's anchor, ways up and down, and consistency "
                              "pass are tasks of their own)")
    command.add_argument("--resume", action="store_true",
                         help="continue the sweep in --out (same robot, gaits, speeds and options)")
    command.add_argument("--resolution", type=float, default=0.025,
                         help="refine each gait's largest speed by bisection past the fastest optimal one to this "
                              "(m/s); 0: no refinement")
    command.add_argument("--portfolio-every", type=int, default=PORTFOLIO_EVERY, metavar="K",
                         help="besides continuation from the carried optima, solve every K-th speed from the anchor "
                              "speed from the default starts too (1: every speed, slowest and surest; 0: the anchor "
                              "and the speeds where continuation fails only)")
    command.add_argument("--scheduler", metavar="ADDRESS",
                         help="run on an existing Dask cluster, e.g. tcp://host:8786 (its workers must see --out; "
                              "pip install 'biped-gaits[dask]')")
    command.add_argument("--worker-timeout", type=float, default=WORKER_TIMEOUT, metavar="SECONDS",
                         help="with --scheduler: stop (exit 4, results kept) when the cluster has had no worker "
                              "for this long")
    command.set_defaults(run=run)


def run(arguments: argparse.Namespace) -> int:
    """Run the sweep with a progress bar; print each gait's optimal speeds.

    Ends with the command that resumes it, and what is stored kept: 130 on Ctrl-C, 143 on SIGTERM, 3 when a worker
    died, 4 when the Dask cluster was lost, 5 when the disk is full.
    """
    from tqdm import tqdm

    from ..study.store import INDEX
    from ..study.sweeps import largest_optimal_speeds, parse_speeds, sweep

    speeds = parse_speeds(arguments.speeds)
    try:
        gaits = [int(g) for g in arguments.gaits.split(",")]
    except ValueError as error:
        raise InvalidInput(f"--gaits '{arguments.gaits}': write gait numbers separated by commas, e.g. 1,4") from error
    if arguments.resolution < 0:
        raise InvalidInput(f"--resolution {arguments.resolution:g}: give a positive resolution in m/s, or 0 for none")
    out = output_folder(arguments.out or default_sweep_folder(arguments.robot), "--out", parents=not arguments.out)
    if not arguments.resume and ((out / INDEX).is_file() or any(out.glob("gait*_*.json"))):
        raise InvalidInput(f"'{out}' already holds results: pass --resume to continue that sweep, "
                           "or choose another --out")
    if arguments.resume and not (out / INDEX).is_file():
        raise InvalidInput(f"--resume: '{out}' holds no sweep to continue (no {INDEX}"
                           f"{'' if out.is_dir() else '; the folder does not exist'}); run without --resume to start "
                           "one, or give the folder of the interrupted sweep with --out")
    bars: list[tqdm] = []  # shown from the first report on: bad input is refused before, without a bar

    logged = [0]  # results already announced in a log (stderr not a terminal): one line per stored speed

    def advance(done: int, total: int) -> None:
        if not sys.stderr.isatty():
            if done > logged[0]:
                print(f"sweep {arguments.robot}: {done} of {max(total, done)} results stored in {out}",
                      file=sys.stderr, flush=True)
                logged[0] = done
            return
        if not bars:
            bars.append(tqdm(total=total, initial=done, desc=f"sweep {arguments.robot}", unit="result",
                             file=sys.stderr))
        bars[0].total = max(total, done)
        bars[0].n = done
        if done >= total:  # the grid is full; the consistency pass and the bisection go on
            bars[0].set_description(f"sweep {arguments.robot}: re-solving from neighbours, refining the largest "
                                    "speeds", refresh=False)
        bars[0].refresh()

    try:
        results = sweep(arguments.robot, gaits, speeds, out, workers=arguments.workers, progress=advance,
                        scheduler=arguments.scheduler, resolution=arguments.resolution or None,
                        output_samples=arguments.samples, solvers=(arguments.solver,),
                        options=problem_options(arguments), portfolio_every=arguments.portfolio_every,
                        worker_timeout=arguments.worker_timeout)
    except (KeyboardInterrupt, BrokenExecutor, SweepStopped, DiskFull) as stopped:
        for bar in bars:
            bar.close()
        what, code = _stopped(stopped)
        kept = len(list(out.glob("gait*_*.json")))
        print(f"biped-gaits: {what} (results kept in {out}: {kept}); continue with: "
              f"{_resume_command(arguments.command_line)}", file=sys.stderr)
        return code
    for bar in bars:
        bar.total = bar.n = len(results)  # a gait that gave up early solves fewer speeds, refinement more
        bar.close()
    largest = largest_optimal_speeds(results)
    for gait in gaits:
        solved = len({r.speed for r in results if r.gait == gait and r.optimal} & set(speeds))
        if gait in largest:
            fastest, capped = largest[gait]
            reach = f"up to {fastest.speed:g} m/s" + (
                " (capped: the sweep tried no faster speed; it may go faster)" if capped else "")
        else:
            reach = "no optimal speed"
        print(f"gait {gait}: {solved} of {len(speeds)} speeds optimal, {reach}")
    print(f"results and {INDEX} in {out}")
    page = ["biped-gaits", "report", str(out), "--html", str(out / "study.html")]
    print(f"explore them in a browser: {shlex.join(page)}")
    return 0


def _stopped(stopped: BaseException) -> tuple[str, int]:
    """What stopped a sweep, in words, and the exit code it gives."""
    if isinstance(stopped, Terminated):
        return "terminated (SIGTERM)", EXIT_TERMINATED
    if isinstance(stopped, KeyboardInterrupt):
        return "interrupted", EXIT_INTERRUPTED
    if isinstance(stopped, SweepStopped):
        return f"error: {stopped}", EXIT_CLUSTER_LOST
    if isinstance(stopped, DiskFull):
        return f"error: {stopped}", EXIT_DISK_FULL
    return "error: a worker process died (killed, or out of memory?)", EXIT_WORKER_LOST


def _resume_command(command_line: list[str]) -> str:
    """The command that continues an interrupted sweep: the same, with ``--resume``."""
    words = ["biped-gaits", *command_line]
    return shlex.join(words if "--resume" in words else [*words, "--resume"])
