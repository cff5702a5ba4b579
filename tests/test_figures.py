"""The figures say what they show: phases named, each foot its colour, the limits and the sole drawn, gaits apart."""

import dataclasses
import re
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pytest
from biped_gaits.viz.figures import FOOT_COLORS, time_history_figure
from biped_gaits.viz.sweep_figures import cost_speed_figure
from matplotlib.collections import PolyCollection
from matplotlib.colors import to_rgba

from biped_gaits.solve.result import GaitResult

DATA = Path(__file__).parent / "data"


@pytest.fixture(scope="module")
def gait6() -> GaitResult:
    return GaitResult.load(DATA / "table3_gait6_1.2.json")


@pytest.fixture(scope="module")
def panels(gait6):
    figure = time_history_figure(gait6)
    yield figure.axes
    plt.close(figure)


def _horizontal_lines(axes) -> set[float]:
    """The y of every horizontal line across the axes (``axhline``)."""
    return {round(float(line.get_ydata()[0]), 6) for line in axes.get_lines()
            if len(set(np.atleast_1d(line.get_ydata()))) == 1 and list(line.get_xdata()) == [0, 1]}


def test_the_phases_are_named_above_their_span(panels, gait6):
    names = {text.get_text(): text.get_position()[0] for text in panels[0].texts}
    expected = ["1. flat foot", "2. toe rotation", "3. double support"]
    assert [n for n in names if n[0].isdigit()] == expected
    for name, phase in zip(expected, gait6.phases, strict=True):
        assert phase["t"][0] < names[name] < phase["t"][-1]
    for axes in panels:  # a line at each boundary between phases
        boundaries = {round(float(line.get_xdata()[0]), 9) for line in axes.get_lines()
                      if list(line.get_ydata()) == [0, 1]}
        assert boundaries == {round(p["t"][0], 9) for p in gait6.phases[1:]}


def test_each_foot_has_its_colour_and_label_in_double_support(panels):
    _, _, forces, pressure = panels
    labels = {text.get_text() for text in forces.get_legend().get_texts()}
    assert {"left foot, vertical", "right foot, vertical", "left foot, horizontal", "right foot, horizontal"} <= labels
    colours = {line.get_label(): to_rgba(line.get_color()) for line in forces.get_lines()}
    assert colours["left foot, vertical"] != colours["right foot, vertical"]
    assert colours["right foot, vertical"] == to_rgba(FOOT_COLORS["right"])
    assert {"left foot", "right foot"} <= {text.get_text() for text in pressure.get_legend().get_texts()}


def test_the_centre_of_pressure_states_its_origin_and_its_bounds(panels, table3):
    pressure = panels[3]
    assert "from the stance ankle at t = 0" in pressure.get_ylabel()
    bands = [c for c in pressure.collections if isinstance(c, PolyCollection)]
    assert bands, "no sole band drawn"
    low, high = bands[0].get_paths()[0].vertices[:, 1].min(), bands[0].get_paths()[0].vertices[:, 1].max()
    leg = table3.legs["left"]
    assert (low, high) == pytest.approx((-leg.heel_length, leg.toe_length))  # the flat stance foot: heel to toe


def test_torque_and_speed_limits_are_drawn_and_named(panels, gait6):
    torque, speed = panels[0], panels[1]
    for axes, limits, unit in ((torque, gait6.robot["torque_limits"], "N m"),
                               (speed, gait6.robot["velocity_limits"], "rad/s")):
        values = set(limits.values())
        assert _horizontal_lines(axes) >= {round(sign * v, 6) for v in values for sign in (1, -1)}
        texts = " ".join(text.get_text() for text in axes.texts)
        assert all(f"±{v:g} {unit}" in texts for v in values)
    assert "hip ±150 N m" in " ".join(text.get_text() for text in torque.texts)


def test_cost_speed_lines_differ_in_colour_and_in_marker():
    base = GaitResult.load(DATA / "table3_gait1_0.5.json")
    results = [dataclasses.replace(base, gait=gait, speed=speed, cost=1000.0 * gait + speed)
               for gait in range(1, 7) for speed in (0.4, 0.8)]
    figure = cost_speed_figure(results)
    lines = figure.axes[0].get_lines()
    plt.close(figure)
    assert len(lines) == 6
    assert len({to_rgba(line.get_color()) for line in lines}) == 6
    assert len({line.get_marker() for line in lines}) == 6


def _outside(figure, axes) -> bool:
    """Whether the axes' legend lies right of the axes (it covers no curve and no limit line)."""
    figure.canvas.draw()
    return axes.get_legend().get_window_extent().x0 >= axes.get_window_extent().x1


def test_legends_cover_no_curve_and_no_limit_line(gait6):
    """Issue 28 point 17: the torque, speed, force and centre-of-pressure legends sit beside their panels."""
    figure = time_history_figure(gait6)
    assert all(_outside(figure, axes) for axes in figure.axes)
    plt.close(figure)


def test_the_cost_axis_speaks_words_and_plain_numbers():
    """Issue 28 point 17: 'cost (torque² per metre)', ticks such as 500 and 1000 instead of 5×10²."""
    base = GaitResult.load(DATA / "table3_gait1_0.5.json")
    results = [dataclasses.replace(base, gait=gait, speed=speed, cost=300.0 * gait * (1 + speed))
               for gait in (1, 4) for speed in (0.4, 0.8, 1.2)]
    figure = cost_speed_figure(results)
    axes = figure.axes[0]
    figure.canvas.draw()
    labels = [tick.get_text() for tick in axes.get_yticklabels() if tick.get_text()]
    assert axes.get_ylabel() == "cost (torque² per metre), N² m s" and _outside(figure, axes)
    assert labels and all(re.fullmatch(r"\d+", label) for label in labels), labels
    plt.close(figure)


def test_the_best_gait_figure_lists_the_swept_gaits_only(tmp_path, monkeypatch):
    """Issue 28 point 17: two gaits swept, two rows."""
    from biped_gaits.viz import sweep_figures

    base = GaitResult.load(DATA / "table3_gait1_0.5.json")
    results = [dataclasses.replace(base, gait=gait, speed=speed, cost=1000.0 * gait + speed)
               for gait in (1, 4) for speed in (0.4, 0.8)]
    shown = []
    monkeypatch.setattr(sweep_figures, "save_figure",
                        lambda figure, path: shown.append([t.get_text() for t in figure.axes[0].get_yticklabels()]))
    sweep_figures.best_gait(results, tmp_path / "best")
    assert shown == [[sweep_figures.GAIT_LABELS[1], sweep_figures.GAIT_LABELS[4]]]
