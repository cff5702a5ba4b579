"""``biped-gaits sweep``: gaits over speeds by continuation, into a resumable directory."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from tqdm import tqdm

from ..errors import InvalidInput
from ..gaits import check_gait
from ..sweep import Store, parse_speeds, sweep
from .common import Commands, add_problem_options, problem_options


def add(commands: Commands) -> None:
    """Register the command and its options."""
    command = commands.add_parser(
        "sweep", help="optimize gaits over a range of speeds by continuation into a resumable directory",
        description="Solve each gait at each speed, warm-starting every speed from its solved neighbour; one "
                    "result file per (gait, speed) and an index.json in --out. A killed run continues with "
                    "--resume.", formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    add_problem_options(command)
    command.add_argument("--gaits", default="1,2,3,4,5,6", help="comma-separated gaits of Table 1")
    command.add_argument("--speeds", default="0.1:1.5:0.1", help="START:STOP:STEP (m/s, STOP included) or a list")
    command.add_argument("--out", default="sweep", help="directory of the results")
    command.add_argument("--workers", type=int, default=2, help="worker processes (one gait each)")
    command.add_argument("--resume", action="store_true", help="keep the results already in --out")
    command.add_argument("--resolution", type=float, default=0.025,
                         help="refine each gait's largest speed by bisection past the fastest optimal one to this "
                              "(m/s); 0: no refinement")
    command.add_argument("--neighbour-only", action="store_true",
                         help="solve each speed from its solved neighbour alone, the kinematic guess only when that "
                              "fails (faster; by default both, the cheaper kept)")
    command.add_argument("--scheduler", metavar="ADDRESS",
                         help="run on an existing Dask cluster, e.g. tcp://host:8786 (its workers must see --out; "
                              "pip install 'biped-gaits[dask]')")
    command.set_defaults(run=run)


def run(arguments: argparse.Namespace) -> int:
    """Run the sweep with a progress bar; print each gait's optimal speeds."""
    try:
        speeds = parse_speeds(arguments.speeds)
        gaits = [int(g) for g in arguments.gaits.split(",")]
    except ValueError as error:
        raise InvalidInput(str(error) if "speeds" in str(error) else
                           f"gaits '{arguments.gaits}': write gait numbers separated by commas, e.g. 1,4") from error
    for gait in gaits:
        check_gait(gait)
    store = Store(Path(arguments.out))
    if store.directory.is_dir() and any(store.directory.glob("gait*_*.json")) and not arguments.resume:
        raise InvalidInput(f"'{arguments.out}' already holds results: pass --resume to continue that sweep, "
                           "or choose another --out")
    with tqdm(total=len(speeds) * len(gaits), desc=f"sweep {arguments.robot}", unit="gait",
              file=sys.stderr) as bar:
        def advance(done: int, total: int) -> None:
            bar.n = done
            bar.refresh()

        results = sweep(arguments.robot, gaits, speeds, store.directory, workers=arguments.workers,
                        progress=advance, scheduler=arguments.scheduler, resolution=arguments.resolution or None,
                        samples=arguments.samples, solvers=(arguments.solver,), options=problem_options(arguments),
                        compare_starts=not arguments.neighbour_only)
    for gait in gaits:
        reached = [r.speed for r in results if r.gait == gait and r.optimal]
        top = f"up to {max(reached):g} m/s" if reached else "no optimal speed"
        print(f"gait {gait}: {len(set(reached) & set(speeds))} of {len(speeds)} speeds optimal, {top}")
    print(f"results and index.json in {store.directory}")
    return 0
