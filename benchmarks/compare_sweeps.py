"""Compare two sweep folders of one robot speed by speed: costs, statuses, and where the time went.

Each folder is a store written by ``biped-gaits sweep`` or ``benchmarks/study.py``, or a report folder of the
study (``docs/study/ROBOT``: its ``index.json`` alone, without the times). For every (gait, speed) that both
hold, the costs of two optimal results are the same when within ``--within`` (0.5 %); otherwise the row is
listed, as is every speed optimal in one folder only. Then the time of the kept results' ``optimize`` calls
(``solver.time_s``: every start, the refinement) per status and per gait, in each folder: a lower bound of the
sweep's work, which also solved starts and neighbours it discarded.

    python benchmarks/compare_sweeps.py study_slow/table3 study/table3
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass
from pathlib import Path

from biped_gaits.study.store import INDEX, Store


@dataclass(frozen=True)
class Row:
    """One (gait, speed) of a sweep: its status, cost and, from a result file, its optimize time (s)."""

    status: str
    cost: float
    time_s: float | None

    @property
    def optimal(self) -> bool:
        return self.status == "optimal"


def _rows(folder: Path) -> dict[tuple[int, float], Row]:
    """The folder's results by (gait, speed): from its result files, else (a report folder) from its ``index.json``."""
    if not any(folder.glob("gait*_*.json")):
        index = json.loads((folder / INDEX).read_text())
        return {(row["gait"], row["speed"]): Row(row["status"], row["cost"], None) for row in index["results"]}
    return {(r.gait, r.speed): Row(r.status, r.cost, r.solver["time_s"]) for r in Store(folder).results()}


def _shown(result: Row | None) -> str:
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
    reference, candidate = _rows(arguments.reference), _rows(arguments.candidate)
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
    for name, store in (("reference", reference), ("candidate", candidate)):
        print(f"{name}: " + _time_spent(store))
    return 0


def _time_spent(rows: dict[tuple[int, float], Row]) -> str:
    """The kept results' optimize time, s, per status and per gait, in words."""
    if any(row.time_s is None for row in rows.values()):
        return "no result files, no times"

    def total(selected: list[Row]) -> str:
        return f"{sum(row.time_s or 0.0 for row in selected):.0f} s"

    statuses = sorted({row.status for row in rows.values()})
    gaits = sorted({gait for gait, _ in rows})
    return (f"{total(list(rows.values()))} in {len(rows)} results; " + ", ".join(
        f"{status} {total([r for r in rows.values() if r.status == status])} "
        f"({sum(r.status == status for r in rows.values())})" for status in statuses)
        + "; by gait " + ", ".join(f"{g}: {total([r for (h, _), r in rows.items() if h == g])}" for g in gaits))


if __name__ == "__main__":
    sys.exit(main())
