"""A result as the explorer page carries it (``viz.gait_digest``): its samples, its stick figure, its series."""

from pathlib import Path

import numpy as np
import pytest
from biped_gaits.viz.figures import STICK_POINTS
from biped_gaits.viz.gait_digest import LEVELS, SAMPLES, STICK_UNIT, digest, quantized, sample_indices

from biped_gaits.solve.result import GaitResult

GAIT4 = Path(__file__).parent / "data" / "table3_gait4_1.2.json"
GROUND = 1.5e-3
"""m: a sole point on the ground is within rounding to mm of z = 0."""


@pytest.fixture(scope="module")
def gait4() -> GaitResult:
    return GaitResult.load(GAIT4)


def _decoded(series: dict) -> np.ndarray:
    return np.array(series["values"], dtype=float) * series["scale"]


def test_a_quantized_series_is_within_half_a_step_of_its_values_and_keeps_its_gaps(rng):
    values = rng.normal(scale=80.0, size=(3, 50))
    values[1, 7] = np.nan
    series = quantized(values)
    back = _decoded(series)
    assert np.isnan(back[1, 7]) and series["values"][1][7] is None
    finite = np.isfinite(values)
    assert np.max(np.abs(back[finite] - values[finite])) <= series["scale"] / 2 + 1e-12
    assert abs(np.max(np.abs(np.array(series["values"], dtype=float)[finite])) - LEVELS) <= 1  # scale to 3 digits


def test_each_phase_keeps_its_ends_and_the_half_step_about_samples(gait4):
    kept = sample_indices(gait4.phases)
    for phase, rows in zip(gait4.phases, kept, strict=True):
        assert rows[0] == 0 and rows[-1] == len(phase["t"]) - 1
    assert abs(sum(map(len, kept)) - SAMPLES) <= len(kept)


def test_the_stick_figure_stands_on_its_stance_foot_and_the_series_are_the_files(gait4, table3):
    page = digest(gait4, table3)
    rows = sample_indices(gait4.phases)[0]
    flat = gait4.phases[0]
    points = np.array(page["stick"][:len(rows)], dtype=float).reshape(len(rows), len(STICK_POINTS), 2) * STICK_UNIT
    stance = [STICK_POINTS.index(f"{gait4.stance_leg} {point}") for point in ("heel", "toe")]
    assert np.max(np.abs(points[:, stance, 1])) < GROUND  # the stance foot is flat on the ground in phase 0
    np.testing.assert_allclose(points[:, 0], np.asarray(flat["q"])[rows, :2], atol=STICK_UNIT)  # the hip
    tau = _decoded(page["tau"])[:, :len(rows)]
    np.testing.assert_allclose(tau.T, np.asarray(flat["tau"])[rows], atol=page["tau"]["scale"])
    assert [p["kind"] for p in page["phases"]] == [p["kind"] for p in gait4.phases]
    assert page["limits"] is None  # this file predates the binding limits
