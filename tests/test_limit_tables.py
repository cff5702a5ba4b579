"""The study report's tables of limits, from the binding sets recorded in the result files."""

from dataclasses import replace
from pathlib import Path

from biped_gaits.viz.limit_tables import UNRECORDED, headline_cost_lines, max_speed_lines

import biped_gaits
from biped_gaits.solve.result import GaitResult

DATA = Path(__file__).parent / "data"


def headline_results() -> list[GaitResult]:
    """table3's six headline cases, each with its binding set recorded as ``optimize`` records it now."""
    results = [GaitResult.load(path) for path in sorted(DATA.glob("table3_gait*.json"))]
    return [replace(r, limits=biped_gaits.explain(r).record()) for r in results]


def test_the_headline_table_lists_each_gait_s_costliest_limits():
    results = headline_results()
    lines = headline_cost_lines(results)
    assert lines[0].startswith("| gait | speed (m/s) | cost (N² m s) | limit |")
    rows = lines[2:]
    assert {row.split(" | ")[1] for row in rows} == {"0.5", "0.4", "0.7", "1.2"}
    first = next(row for row in rows if row.startswith("| 1 flat, impact | 0.5 |"))
    assert "knee speed limit 4 rad/s | -341.6 N² m s per rad/s | -1.8 % |" in first
    assert len(rows) <= 3 * 6


def test_the_max_speed_table_names_what_binds_and_what_stopped_the_next_speed():
    fastest = headline_results()[0]  # gait 1 at 0.5 m/s
    stopped = replace(fastest, speed=0.6, status="infeasible", limits={},
                      message="cannot walk; largest violations: left_hip torque 152.8 N m > 150 in phase 0 "
                              "(flat_foot) at t = 0.381 s; right toe's clearance violated by 0.0006 m")
    lines = max_speed_lines([fastest, stopped])
    assert lines[2] == ("| 1 flat, impact | 0.5 | knee speed limit 4 rad/s: -1.8 % per +1 %; knee range, lower end "
                        "0.1047 rad: +0.82 % per +1 %; swing foot clearance 0.03 m: +0.462 % per +1 % | 0.6, "
                        "infeasible: left_hip torque 152.8 N m > 150 in phase 0 (flat_foot) at t = 0.381 s |")


def test_a_result_without_a_recorded_binding_set_says_so():
    old = GaitResult.load(DATA / "table3_gait1_0.5.json")
    assert not old.limits
    assert UNRECORDED in max_speed_lines([old])[2]
