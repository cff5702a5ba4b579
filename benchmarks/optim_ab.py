"""One release of ``optim`` against another, the rest of the checkout the same: the six headline calls' CPU time.

    git archive REV optim | tar -x -C /tmp/old        # the optim folder of the commit to compare with
    ln -s "$(python -c 'import biped_gaits.optim._linalg as m; print(m.__file__)')" /tmp/old/optim/
    python benchmarks/optim_ab.py /tmp/old/optim; python benchmarks/optim_ab.py new   # alternate, a few times

With a folder, ``biped_gaits.optim`` is imported from it (its compiled ``_linalg`` linked in beside it); with
``new``, from the checkout. Each run solves the six headline cases of table3, their starts in turn (``workers=1``),
after one call outside the figure, and prints the CPU seconds, the SQP iterations of every start and refinement, the
CPU per iteration and the six costs. Alternate the two in one session: the ratio of their CPU is the figure.
"""

from __future__ import annotations

import importlib.machinery
import importlib.util
import sys
import time
from typing import Any

from biped_gaits.robot.paper_robots import HEADLINE_SPEEDS

CASES = tuple(HEADLINE_SPEEDS.items())


class _OldOptim:
    """A meta-path finder that serves ``biped_gaits.optim`` and its modules from another folder."""

    def __init__(self, folder: str):
        self.folder = folder

    def find_spec(self, name: str, path: Any = None, target: Any = None) -> Any:
        if name == "biped_gaits.optim":
            return importlib.util.spec_from_file_location(name, f"{self.folder}/__init__.py",
                                                          submodule_search_locations=[self.folder])
        if name.startswith("biped_gaits.optim."):
            return importlib.machinery.PathFinder.find_spec(name, [self.folder])
        return None


def main() -> int:
    import pinocchio  # noqa: F401  (loads eigenpy's library, which a linked-in _linalg finds by its RPATH otherwise)

    which = sys.argv[1] if len(sys.argv) > 1 else "new"
    if which != "new":
        sys.meta_path.insert(0, _OldOptim(which))
    import biped_gaits.optim.sqp  # after the finder: from the folder given

    import biped_gaits

    biped_gaits.optimize("table3", gait=2, speed=0.4, workers=1)
    cpu, iterations, costs = 0.0, 0, []
    for gait, speed in CASES:
        began = time.process_time()
        result = biped_gaits.optimize("table3", gait=gait, speed=speed, workers=1)
        cpu += time.process_time() - began
        solver = result.solver
        iterations += sum(a["iterations"] for a in solver["attempts"]) + solver["refinement"]["iterations"]
        costs.append(round(result.cost, 3))
    print(f"{which} (optim from {biped_gaits.optim.sqp.__file__}): CPU {cpu:.2f} s, {iterations} iterations, "
          f"{1e3 * cpu / iterations:.2f} ms an iteration, costs {costs}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
