"""Where the wall time of an ``optimize`` call goes: evaluations, QPs, phase 1, the rest.

Runs the default call on each case in one process (``workers=1``: the starts in turn, so that every function
below runs here), with these functions timed (each one's time less that of the others called inside it):

* ``evaluations``: the half steps the solvers ask for (``GaitProblem``'s evaluations, with derivatives in the
  SQP: ``half_step``), with their count and mean;
* ``dense checks``: the refinement's half steps on the dense grid (``refinement.dense_check``);
* ``QPs``: the SQP's subproblems (``optim.sqp.solve_qp`` and the elastic ``ElasticQP.solve``);
* ``phase 1``: the violation minimization (``optimize.smallest_violation``) less what the other labels count in it:
  on optim (the default) its evaluations, QPs and SQP work count as those, and this is its own glue; with
  ``--solver slsqp`` it is SLSQP's least-squares subproblems over every row;
* ``SQP other``: ``optim.solve`` less all of the above (its line search, merit, Hessian updates, KKT tests);
* ``other``: the rest of the call (starts, embedding, records, the output's samples).

usage: python benchmarks/time_split.py [--cases 3:0.7,6:1.2] [--robot table3] [--phase-one slsqp]
The default cases are the six headline cases of ``benchmarks/paper_cases.py``. The split is of the calls in turn:
``optimize``'s default runs the starts side by side, and its wall time is then less than the sum.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import defaultdict
from collections.abc import Callable
from typing import Any

import biped_gaits.optim.elastic
import biped_gaits.optim.sqp

import biped_gaits.solve.optimize  # the module, below (the package's ``optimize`` is the function)
import biped_gaits.solve.problem
import biped_gaits.solve.refinement
from biped_gaits import optim, optimize

CASES = "1:0.5,2:0.4,3:0.7,4:1.2,5:1.2,6:1.2"
LABELS = ("evaluations", "dense checks", "QPs", "phase 1", "SQP other", "other")


class Split:
    """Exclusive wall time per label of the functions it wraps (``wrap``), and their call counts."""

    def __init__(self) -> None:
        self.seconds: dict[str, float] = defaultdict(float)
        self.calls: dict[str, int] = defaultdict(int)
        self._inner: list[float] = []

    def wrap(self, owner: Any, name: str, label: str) -> None:
        """Replace ``owner.name`` by a timed call that counts towards ``label``."""
        original: Callable[..., Any] = getattr(owner, name)

        def timed(*args: Any, **kwargs: Any) -> Any:
            began = time.perf_counter()
            self._inner.append(0.0)
            try:
                return original(*args, **kwargs)
            finally:
                elapsed = time.perf_counter() - began
                self.seconds[label] += elapsed - self._inner.pop()
                self.calls[label] += 1
                if self._inner:
                    self._inner[-1] += elapsed

        setattr(owner, name, timed)


def _row(name: str, seconds: dict[str, float]) -> str:
    """A table row: the wall time, then each label's seconds and share of it."""
    wall = seconds["wall"]
    return f"{name:>8} {wall:>7.2f} " + " ".join(f"{seconds[label]:>7.2f} {seconds[label] / wall:>4.0%}"
                                                  for label in LABELS)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--cases", default=CASES, help="gait:speed pairs, comma-separated")
    parser.add_argument("--robot", default="table3")
    parser.add_argument("--phase-one", choices=("optim", "slsqp"), default="optim",
                        help="phase 1's engine under the default solver (slsqp: SciPy's SLSQP, as before issue 30)")
    arguments = parser.parse_args()
    split = Split()
    optimize_module = sys.modules["biped_gaits.solve.optimize"]
    optimize_module._PHASE_ONE["optim"] = optimize_module._PHASE_ONE[arguments.phase_one]
    split.wrap(biped_gaits.solve.problem, "half_step", "evaluations")
    split.wrap(biped_gaits.solve.refinement, "half_step", "dense checks")
    split.wrap(optim.sqp, "solve_qp", "QPs")
    split.wrap(optim.elastic.ElasticQP, "solve", "QPs")
    split.wrap(optimize_module, "smallest_violation", "phase 1")
    split.wrap(optim, "solve", "SQP other")
    optimize(arguments.robot, 1, 0.5, workers=1)  # imports and first calls outside the figures
    header = " ".join(f"{label:>12}" for label in LABELS)
    print(f"{'case':>8} {'wall s':>7} {header} {'evals':>6} {'ms/eval':>7}")
    totals: dict[str, float] = defaultdict(float)
    for case in arguments.cases.split(","):
        gait, speed = case.split(":")
        seconds_before, evaluations_before = dict(split.seconds), split.calls["evaluations"]
        began = time.perf_counter()
        optimize(arguments.robot, int(gait), float(speed), workers=1)
        seconds = {label: split.seconds[label] - seconds_before.get(label, 0.0) for label in LABELS[:-1]}
        wall = time.perf_counter() - began
        seconds["other"], seconds["wall"] = wall - sum(seconds.values()), wall
        evaluations = split.calls["evaluations"] - evaluations_before
        for label, value in seconds.items():
            totals[label] += value
        print(_row(case, seconds) + f" {evaluations:>6} {1e3 * seconds['evaluations'] / max(evaluations, 1):>7.2f}")
    print(_row("all", totals))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
