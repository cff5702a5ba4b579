"""The ``biped-gaits`` command line (DESIGN.md section 5)."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path

from tqdm import tqdm

from .biped import load_robot, shipped_robots
from .errors import BipedGaitsError, InvalidInput
from .gaits import check_gait
from .options import GaitOptions

EXIT_NOT_OPTIMAL = 1
EXIT_BAD_INPUT = 2

EPILOG = """examples:
  biped-gaits robots                                   the shipped robots and their parameters
  biped-gaits optimize --gait 1 --speed 0.5 --out g1.json --plots plots/
  biped-gaits optimize --robot my_biped.urdf --gait 4 --speed 1.0
  biped-gaits play g1.json                             watch it in the browser (meshcat, Ctrl-C to stop)
  biped-gaits play g1.json --html g1.html              the same as one self-contained HTML page

Gaits (Table 1 of the paper): 1 flat foot + impact, 2 flat foot impactless, 3 flat foot + finite double
support, 4 toe rotation + impact, 5 toe rotation impactless, 6 toe rotation + finite double support.
Exit code 0 when the result is optimal, 1 when it is not, 2 on bad input."""


def robots_table() -> str:
    """A text table of the shipped robots: mass, leg length, foot, limits."""
    header = (f"{'robot':8} {'mass kg':>8} {'leg m':>6} {'foot h_p/l_d/l_g m':>19} "
              f"{'torque hip/knee/ankle N m':>26} {'speed hip/knee/ankle rad/s':>27} {'armature kg m²':>15}")
    rows = [header, "-" * len(header)]
    for name in shipped_robots():
        robot = load_robot(name)
        leg = robot.legs["left"]
        foot = f"{leg.ankle_height:.2f}/{leg.toe_length:.2f}/{leg.heel_length:.2f}"
        torque = "/".join(f"{x:g}" for x in robot.torque_limit[:3])
        speed = "/".join(f"{x:g}" for x in robot.velocity_limit[:3])
        armature = "/".join(f"{x:g}" for x in robot.armature[:3])
        rows.append(f"{name:8} {robot.mass:8.2f} {robot.leg_length:6.2f} {foot:>19} {torque:>26} {speed:>27} "
                    f"{armature:>15}")
    return "\n".join(rows)


def _robots(_: argparse.Namespace) -> int:
    print(robots_table())
    return 0


def _optimize(arguments: argparse.Namespace) -> int:
    from .optimize import optimize  # imported here: `biped-gaits robots` stays fast

    with progress(f"gait {arguments.gait} at {arguments.speed:g} m/s on {arguments.robot}"):
        result = optimize(arguments.robot, arguments.gait, arguments.speed, samples=arguments.samples,
                          solver=arguments.solver, options=grid_options(arguments.grid),
                          derivatives=arguments.derivatives)
    out = arguments.out or f"{result.robot['name']}_gait{result.gait}_{result.speed:g}.json"
    result.save(out)
    print(f"{result.status}: cost {result.cost:.6g} N² m s, step {result.step_length:.4f} m, half step "
          f"{result.duration:.4f} s, max violation {result.max_violation:.2g}, {result.solver['iterations']} "
          f"iterations, {result.solver['time_s']:.2f} s -> {out}")
    if result.status != "optimal":
        print(f"biped-gaits: {result.message}", file=sys.stderr)
    if arguments.plots:
        from viz.figures import result_figures

        for path in result_figures(result, arguments.plots):
            print(f"figure {path}")
    if arguments.html:
        from viz import export_html

        print(f"page {export_html(result, arguments.html)}")
    return 0 if result.optimal else EXIT_NOT_OPTIMAL


def _plot(arguments: argparse.Namespace) -> int:
    from viz.figures import result_figures
    from viz.sweep_figures import sweep_figures

    from .result import GaitResult
    from .sweep import Store

    source = Path(arguments.source)
    if source.is_dir():
        results = Store(source).results()
        if not results:
            raise InvalidInput(f"'{source}' holds no result files: give a sweep directory (biped-gaits sweep --out)")
        written = sweep_figures(results, arguments.out or source)
    else:
        written = result_figures(GaitResult.load(source), arguments.out or source.parent)
    for path in written:
        print(f"figure {path}")
    return 0


def _report(arguments: argparse.Namespace) -> int:
    from viz.report import write_report

    from .sweep import Store

    source = Path(arguments.source or f"sweep/{arguments.robot}")
    results = Store(source).results() if source.is_dir() else []
    if not results:
        raise InvalidInput(f"'{source}' holds no result files: run `biped-gaits sweep --robot {arguments.robot} "
                           f"--out {source}` first, or give a sweep directory")
    print(f"report {write_report(results, arguments.out or source)}")
    return 0


def _play(arguments: argparse.Namespace) -> int:
    import viz

    from .result import GaitResult

    result = GaitResult.load(arguments.result)
    if arguments.html:
        print(f"page {viz.export_html(result, arguments.html)}")
        return 0
    playback = viz.play(result)
    print("biped-gaits: serving on 127.0.0.1; press Ctrl-C to stop", file=sys.stderr)
    try:
        playback.server.wait()
    except KeyboardInterrupt:
        pass
    finally:
        playback.close()
    return 0


def grid_options(points: int) -> GaitOptions:
    """Default constraint settings with ``points`` grid points per phase."""
    if points < 3:
        raise InvalidInput(f"--grid {points}: give at least 3 grid points per phase")
    return GaitOptions(samples=points)


def _sweep(arguments: argparse.Namespace) -> int:
    from .sweep import Store, parse_speeds, sweep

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
                        samples=arguments.samples, solvers=(arguments.solver,), options=grid_options(arguments.grid))
    for gait in gaits:
        reached = [r.speed for r in results if r.gait == gait and r.optimal]
        top = f"up to {max(reached):g} m/s" if reached else "no optimal speed"
        print(f"gait {gait}: {len(set(reached) & set(speeds))} of {len(speeds)} speeds optimal, {top}")
    print(f"results and index.json in {store.directory}")
    return 0


@contextmanager
def progress(what: str) -> Iterator[None]:
    """Show a spinner with the elapsed time on stderr while a solve runs."""
    with tqdm(desc=f"optimizing {what}", bar_format="{desc}: {elapsed}", file=sys.stderr, leave=False) as bar:
        yield
        bar.update()


def _add_problem_options(command: argparse.ArgumentParser) -> None:
    """The options of every command that optimizes: robot, output samples, solver, constraint grid."""
    command.add_argument("--robot", default="table3", help="shipped robot name or path of a planar biped .urdf")
    command.add_argument("--samples", type=int, default=50, help="evenly spaced output samples per phase")
    command.add_argument("--solver", choices=("optim", "slsqp"), default="optim",
                         help="this project's SQP, or SciPy's SLSQP for comparison")
    command.add_argument("--grid", type=int, default=GaitOptions.samples,
                         help="constraint grid points per phase (the paper's 20)")


def parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    top = argparse.ArgumentParser(
        prog="biped-gaits", description="Optimal cyclic walking gaits of planar bipeds with feet.",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = top.add_subparsers(dest="command", required=True, metavar="COMMAND")
    robots = commands.add_parser("robots", help="list the robots and their parameters")
    robots.set_defaults(run=_robots)
    run = commands.add_parser(
        "optimize", help="optimize one gait at one speed and write its result file",
        description="Optimize the cyclic gait GAIT of ROBOT at SPEED; write the result file (DESIGN.md section 4).",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    _add_problem_options(run)
    run.add_argument("--gait", type=int, default=6, help="gait of Table 1 (1..6)")
    run.add_argument("--speed", type=float, default=1.2, help="walking speed d/T, m/s")
    run.add_argument("--out", help="result file (default ROBOT_gaitG_SPEED.json)")
    run.add_argument("--derivatives", choices=("exact", "finite_differences"), default="exact",
                     help="exact: chained from Pinocchio's analytic derivatives; finite_differences: the solver's")
    run.add_argument("--plots", metavar="DIR", help="write a stick diagram and time histories (PNG, SVG) there")
    run.add_argument("--html", metavar="FILE", help="also write a self-contained HTML page of the gait in 3D")
    run.set_defaults(run=_optimize)
    play = commands.add_parser(
        "play", help="watch a result in the browser: live meshcat, or a self-contained HTML page",
        description="Show several steps of the gait of RESULT in meshcat (served on 127.0.0.1 until Ctrl-C), "
                    "or write them as one HTML page that needs no server (--html).")
    play.add_argument("result", metavar="RESULT.json", help="a result file (biped-gaits optimize --out)")
    play.add_argument("--html", metavar="FILE", help="write the page to FILE and exit instead of serving")
    play.set_defaults(run=_play)
    plot = commands.add_parser(
        "plot", help="figures of a result (stick diagram, torques, forces, ZMP) or of a sweep (cost-speed curves)",
        description="Draw the figures of RESULT.json, or of every result in SWEEP_DIR, as PNG and SVG.")
    plot.add_argument("source", metavar="RESULT.json|SWEEP_DIR", help="a result file or a sweep directory")
    plot.add_argument("--out", metavar="DIR", help="where to write the figures (default: beside the source)")
    plot.set_defaults(run=_plot)
    report = commands.add_parser(
        "report", help="one Markdown page of a sweep: figures, best gait per speed, maximum speeds, toe gains",
        description="Write REPORT.md and its figures for the sweep in SWEEP_DIR (default sweep/ROBOT).")
    report.add_argument("source", nargs="?", metavar="SWEEP_DIR", help="a sweep directory")
    report.add_argument("--robot", default="table3", help="the robot, for the default directory sweep/ROBOT")
    report.add_argument("--out", metavar="DIR", help="where to write the report (default: the sweep directory)")
    report.set_defaults(run=_report)
    sweep = commands.add_parser(
        "sweep", help="optimize gaits over a range of speeds by continuation into a resumable directory",
        description="Solve each gait at each speed, warm-starting every speed from its solved neighbour; one "
                    "result file per (gait, speed) and an index.json in --out. A killed run continues with "
                    "--resume.", formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    _add_problem_options(sweep)
    sweep.add_argument("--gaits", default="1,2,3,4,5,6", help="comma-separated gaits of Table 1")
    sweep.add_argument("--speeds", default="0.1:1.5:0.1", help="START:STOP:STEP (m/s, STOP included) or a list")
    sweep.add_argument("--out", default="sweep", help="directory of the results")
    sweep.add_argument("--workers", type=int, default=2, help="worker processes (one gait each)")
    sweep.add_argument("--resume", action="store_true", help="keep the results already in --out")
    sweep.add_argument("--resolution", type=float, default=0.025,
                       help="refine each gait's largest speed by bisection past the fastest optimal one to this (m/s); "
                            "0: no refinement")
    sweep.add_argument("--scheduler", metavar="ADDRESS",
                       help="run on an existing Dask cluster, e.g. tcp://host:8786 (its workers must see --out; "
                            "pip install 'biped-gaits[dask]')")
    sweep.set_defaults(run=_sweep)
    return top


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code."""
    arguments = parser().parse_args(argv)
    try:
        return int(arguments.run(arguments))
    except BipedGaitsError as error:
        print(f"biped-gaits: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
