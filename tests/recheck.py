"""The re-check of a reference result file, shared by the tests of every robot (DESIGN.md section 4)."""

from pathlib import Path

import pytest

from biped_gaits.audit.verify import Check, check_result
from biped_gaits.solve.result import GaitResult

GRID_STRIDE = 11
"""Reference files hold 210 samples per phase: the 20-point optimization grid is every 11th."""
EQUATIONS_TOLERANCE = 1e-8
PERIODICITY_TOLERANCE = 1e-8
GRID_TOLERANCE = 1e-6
COST_TOLERANCE = 1e-3
UNDER_ACTUATION_TOLERANCE = 1e-8


def grid_only(result: GaitResult) -> GaitResult:
    """The result restricted to its optimization grid (every ``GRID_STRIDE``-th sample), in place."""
    for phase in result.phases:
        for key in ("t", "q", "v", "a", "tau"):
            phase[key] = phase[key][::GRID_STRIDE]
        for c in phase["contacts"]:
            c["point"], c["force"] = c["point"][::GRID_STRIDE], c["force"][::GRID_STRIDE]
    return result


SPEED_TOLERANCE = 1e-6
"""Relative agreement of d/T with the speed. The duration of a toe rotation is a quadrature of ds/ṡ, so on a
denser grid than the optimizer's it can move by the quadrature error (~1e-6)."""


def assert_rechecked(path: Path, speed: float, speed_tolerance: float = SPEED_TOLERANCE) -> Check:
    """Re-check a reference result from its file alone; return the dense check (violations between points)."""
    result = GaitResult.load(path)
    assert result.status == "optimal"
    assert result.speed == speed
    assert result.violations["grid.speed"] <= GRID_TOLERANCE  # d/T = v on the grid the optimizer saw
    assert result.step_length / result.duration == pytest.approx(speed, rel=speed_tolerance)
    assert all(len(p["t"]) >= 200 for p in result.phases)
    check = check_result(result)
    assert check.equations_of_motion <= EQUATIONS_TOLERANCE
    assert check.contact_velocity <= 1e-10
    assert check.periodicity_q <= PERIODICITY_TOLERANCE and check.periodicity_v <= PERIODICITY_TOLERANCE
    assert check.cost_relative_error <= COST_TOLERANCE
    if result.gait >= 4:  # the toe rotation: the robot turns freely about the toe (eq. (11)), the force acts there
        assert any(p["kind"] == "toe_rotation" for p in result.phases)
        assert check.under_actuation <= UNDER_ACTUATION_TOLERANCE
        assert check.toe_centre_of_pressure <= 1e-12
    # On the optimization grid every constraint holds; between its points the violation is reported.
    grid_check = check_result(grid_only(GaitResult.load(path)))
    assert max(grid_check.violations.values()) <= GRID_TOLERANCE, grid_check.violations
    return check
