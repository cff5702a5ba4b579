"""The paper's headline cases and findings on table3, against this project's results.

    python benchmarks/findings.py --study study/table3          # the study's store of table3 (benchmarks/study.py)

Prints two Markdown tables: the six headline cases (cost, half-step duration T and step d) of the paper
against a fresh ``optimize`` with the default options, and each finding of the paper with what the study says.
The paper's figures are the published ones (section 4 of the paper, quoted in issue 15; the repository's
``method.md`` leaves the results out on purpose); nothing here is fitted to them.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from biped_gaits.viz.sweep_figures import best_gait_per_speed, optimal_by_gait

from biped_gaits import optimize
from biped_gaits.study.store import Store

PAPER_CASES = {  # gait: (speed m/s, cost N² m s, T s, d m)
    1: (0.5, 697.0, 0.46, 0.23), 2: (0.4, 1247.0, 0.48, 0.191), 3: (0.7, 1557.0, 0.563, 0.394),
    4: (1.2, 3224.0, 0.28, 0.336), 5: (1.2, 4105.0, 0.317, 0.381), 6: (1.2, 3570.0, 0.384, 0.460),
}


def replication() -> list[str]:
    """The six headline cases: the paper's cost, T and d, and ours."""
    lines = ["| gait @ m/s | paper: cost, T s, d m | biped_gaits: cost, T s, d m | cost ratio | status |",
             "|---|---|---|---|---|"]
    for gait, (speed, cost, duration, step) in PAPER_CASES.items():
        result = optimize("table3", gait, speed)
        lines.append(f"| {gait} @ {speed:g} | {cost:.0f}, {duration:.3f}, {step:.3f} | {result.cost:.0f}, "
                     f"{result.duration:.3f}, {result.step_length:.3f} | {result.cost / cost:.2f} | {result.status} |")
    return lines


def cheapest_between(best: dict, low: float, high: float) -> str:
    """Which gaits are the cheapest at the study's speeds in [low, high], with their speeds."""
    by_gait: dict[int, list[float]] = {}
    for speed, result in best.items():
        if low - 1e-9 <= speed <= high + 1e-9:
            by_gait.setdefault(result.gait, []).append(speed)
    return "; ".join(f"gait {g} at {', '.join(f'{s:g}' for s in speeds)}" for g, speeds in sorted(by_gait.items()))


def findings(store: Store) -> list[str]:
    """The paper's findings on table3, each with the study's numbers."""
    results = store.results()
    best = best_gait_per_speed(results)
    table = optimal_by_gait(results)
    fastest = {gait: rows[-1].speed for gait, rows in table.items()}
    costs = {gait: {r.speed: r.cost for r in rows} for gait, rows in table.items()}

    def ratio(dear: int, cheap: int) -> str:
        common = sorted(set(costs.get(dear, {})) & set(costs.get(cheap, {})))
        values = [costs[dear][s] / costs[cheap][s] for s in common]
        return (f"{min(values):.2f} to {max(values):.2f} ({common[0]:g}–{common[-1]:g} m/s)" if values
                else "no common speed")

    gait1 = [s for s, r in best.items() if r.gait == 1]
    lines = ["| the paper | the study (table3) |", "|---|---|",
             f"| gait 1 is the cheapest below 0.51 m/s | cheapest below 0.51: {cheapest_between(best, 0.0, 0.51)}; "
             f"gait 1 cheapest up to {max(gait1):g} m/s |" if gait1 else "| gait 1 cheapest below 0.51 | never |",
             f"| gait 3 is the cheapest from 0.6 to 0.8 m/s | {cheapest_between(best, 0.6, 0.8)} |",
             f"| gaits 4 and 6 are the cheapest from 0.8 to 1.8 m/s | {cheapest_between(best, 0.8, 1.8)} |",
             f"| impactless motions are only slightly dearer | gait 2 / gait 1: {ratio(2, 1)}; gait 5 / gait 4: "
             f"{ratio(5, 4)} |",
             "| the foot rotation raises the largest speed | largest optimal speed "
             + ", ".join(f"gait {g} {fastest[g]:g}" for g in sorted(fastest)) + " m/s |"]
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--study", type=Path, default=Path("study/table3"), help="table3's sweep store")
    parser.add_argument("--no-replication", action="store_true", help="skip the six fresh optimizations")
    arguments = parser.parse_args()
    if not arguments.no_replication:
        print("\n".join(replication()) + "\n")
    print("\n".join(findings(Store(arguments.study))))


if __name__ == "__main__":
    main()
