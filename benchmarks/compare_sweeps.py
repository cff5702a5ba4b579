"""Compare two sweep folders of one robot speed by speed: costs, statuses and time.

Each folder is a store written by ``biped-gaits sweep`` or ``benchmarks/study.py`` (its ``index.json`` and result
files). For every (gait, speed) that both hold, the costs of two optimal results are the same when within
``--within`` (0.5 %); otherwise the row is listed, as is every speed optimal in one folder only.

    python benchmarks/compare_sweeps.py study_slow/table3 study/table3
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from biped_gaits.result import GaitResult
from biped_gaits.sweep import Store


def _shown(result: GaitResult | None) -> str:
    """A result's cost when optimal, else its status; ``-`` where there is none."""
    if result is None:
        return "-"
    return f"{result.cost:.0f}" if result.optimal else result.status


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("reference", type=Path, help="the sweep folder to compare against (the slow settings)")
    parser.add_argument("candidate", type=Path, help="the sweep folder compared")
    parser.add_argument("--within", type=float, default=0.005, help="relative cost difference taken as the same")
    arguments = parser.parse_args()
    reference = {(r.gait, r.speed): r for r in Store(arguments.reference).results()}
    candidate = {(r.gait, r.speed): r for r in Store(arguments.candidate).results()}
    same, rows, only = 0, [], {"reference": 0, "candidate": 0}
    for key in sorted(set(reference) | set(candidate)):
        old, new = reference.get(key), candidate.get(key)
        if old is not None and new is not None and old.optimal and new.optimal:
            change = new.cost / old.cost - 1.0
            if abs(change) <= arguments.within:
                same += 1
            else:
                rows.append((key, f"{old.cost:.0f}", f"{new.cost:.0f}", f"{100 * change:+.1f} %"))
        elif (old is not None and old.optimal) or (new is not None and new.optimal):
            only["reference" if old is not None and old.optimal else "candidate"] += 1
            rows.append((key, _shown(old), _shown(new), ""))
    print(f"{same} (gait, speed) optimal in both within {100 * arguments.within:g} %; the others:")
    print(f"{'gait':>4} {'speed':>6} {'reference':>16} {'candidate':>16} {'change':>8}")
    for (gait, speed), old_text, new_text, change in rows:
        print(f"{gait:>4} {speed:>6g} {old_text:>16} {new_text:>16} {change:>8}")
    cheaper = sum(1 for *_, change in rows if change.startswith("-"))
    dearer = sum(1 for *_, change in rows if change.startswith("+"))
    print(f"candidate cheaper at {cheaper}, dearer at {dearer}; optimal in the reference only at "
          f"{only['reference']}, in the candidate only at {only['candidate']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
