"""The study explorer page (``report --html``): in headless Chromium from ``file://`` with the network cut, and its
bad input.

The study is a real tiny sweep (gaits 1 and 4 at two speeds, a coarse grid: about 30 s), plus a copy of one of its
results marked not optimal, made once for the session.
"""

import json
import re
import shutil
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest
from biped_gaits.viz.explorer import explorer_page, read_sweeps, study_data, write_explorer

from biped_gaits.files import speed_label
from biped_gaits.options import GaitOptions
from biped_gaits.study.store import Store, result_name
from biped_gaits.study.sweeps import sweep

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
needs_browser = pytest.mark.skipif(not CHROMIUM, reason="needs a headless browser: install the package chromium "
                                   "(apt-get install chromium; .ci/run installs it)")
CLI = [sys.executable, "-m", "biped_gaits.cli"]
DATA = Path(__file__).parent / "data"
GAITS, SPEEDS = (1, 4), (0.5, 0.7)
NOT_OPTIMAL_SPEED = 0.9
"""The speed of the copy of a result marked ``iteration_limit``: a hollow point of its own."""
LAUNCH = ["--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--disable-background-networking",
          "--no-first-run"]
CLICKS = 3
"""Clicks on a point before a test gives up on its opening (``Page.click_point``)."""
DOUBLE_CLICK_DELAY = 400
"""ms: longer than Plotly's ``doubleClickDelay`` (300 ms), within which a second click is a double click."""
LOAD_TIMEOUT = 20_000
"""ms: the longest wait for the first chart (it takes about 1 s)."""


@pytest.fixture(scope="session")
def study(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("study") / "table3"
    sweep("table3", GAITS, SPEEDS, folder, workers=2, solvers=("optim",), output_samples=12,
          options=GaitOptions(samples=8))
    store = Store(folder)
    stuck = replace(store.load(4, SPEEDS[-1]), speed=NOT_OPTIMAL_SPEED, status="iteration_limit", limits={},
                    message="iteration limit; largest violations: knee speed 0.01")
    store.save(stuck)
    return folder


@pytest.fixture(scope="session")
def page_file(study) -> Path:
    path, notes = write_explorer([study], study.parent / "study.html")
    assert notes == []
    return path


@pytest.fixture(scope="session")
def browser():
    if not CHROMIUM:
        pytest.skip("needs a headless browser: install the package chromium (apt-get install chromium)")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        launched = playwright.chromium.launch(executable_path=CHROMIUM, args=LAUNCH)
        yield launched
        launched.close()


class Page:
    """A page opened from ``file://`` with every other request refused, and the errors its console reported."""

    def __init__(self, browser, url: str):
        self.context = browser.new_context(offline=True, viewport={"width": 1500, "height": 1000})
        self.refused: list[str] = []
        self.context.route(re.compile(r"^(?!file:).*"), self._refuse)
        self.page = self.context.new_page()
        self.errors: list[str] = []
        self.page.on("console", lambda message: message.type == "error" and self.errors.append(message.text))
        self.page.on("pageerror", lambda error: self.errors.append(str(error)))
        self.page.goto(url)
        self.page.wait_for_function("performance.getEntriesByName('first-chart').length > 0", timeout=LOAD_TIMEOUT)

    def _refuse(self, route) -> None:
        self.refused.append(route.request.url)
        route.abort()

    def points(self) -> dict[str, int]:
        """Points drawn in the chart's SVG, per kind of scatter trace (``optimal``, ``failed``, ``largest``)."""
        return self.page.evaluate("""() => {
            const chart = document.getElementById("chart");
            const drawn = [...chart.querySelectorAll(".scatterlayer .trace")];
            const counts = {};
            chart._fullData.filter((t) => t.type === "scatter").forEach((t, i) => {
                counts[t.meta] = (counts[t.meta] || 0) + drawn[i].querySelectorAll("path.point").length;
            });
            return counts;
        }""")

    def click_point(self, gait: int, speed: float, expect: str, shift: bool = False, kind: str = "optimal") -> None:
        """Click the drawn point of (gait, speed) of the chart's traces of ``kind`` until the fragment has ``expect``.

        Waits for the chart to fit its pane (it is redrawn narrower when the gait's pane opens beside it), hovers
        the point and waits for its label, clicks; Plotly now and then loses a click while it redraws (1 in 12
        here), so a click that changed nothing is made again, as a user would (``CLICKS`` at most). After it,
        waits out Plotly's double-click delay, so that a next click is a click of its own.
        """
        self.page.wait_for_function("""() => {
            const chart = document.getElementById("chart");
            return Math.abs(chart._fullLayout.width - chart.getBoundingClientRect().width) < 2;
        }""")
        box = self.page.evaluate("""([gait, speed, kind]) => {
            const chart = document.getElementById("chart");
            const drawn = [...chart.querySelectorAll(".scatterlayer .trace")];
            const traces = chart._fullData.filter((t) => t.type === "scatter");
            for (let i = 0; i < traces.length; i++) {
                if (traces[i].meta !== kind) continue;
                const at = traces[i].customdata.findIndex((c) => c[0] === `${gait}@${speed}`);
                if (at < 0) continue;
                const r = drawn[i].querySelectorAll("path.point")[at].getBoundingClientRect();
                return [r.x + r.width / 2, r.y + r.height / 2];
            }
            return null;
        }""", [gait, speed_label(speed), kind])
        assert box, f"no point of gait {gait} at {speed} m/s in the chart"
        for _ in range(CLICKS):
            self.page.mouse.move(box[0] + 1, box[1] + 1)
            self.page.mouse.move(*box)
            self.page.wait_for_function(f"""() => [...document.querySelectorAll("#chart .hoverlayer .hovertext")]
                .some((label) => label.textContent.includes("{speed:g} m/s"))""")
            if shift:
                self.page.keyboard.down("Shift")
            self.page.mouse.down()
            self.page.mouse.up()
            if shift:
                self.page.keyboard.up("Shift")
            self.page.wait_for_timeout(DOUBLE_CLICK_DELAY)
            if expect in self.page.evaluate("location.hash"):
                return
        raise AssertionError(f"{CLICKS} clicks on gait {gait} at {speed} m/s: the fragment is "
                             f"{self.page.evaluate('location.hash')!r}, without {expect!r}")

    def frame_at(self, t: float) -> str:
        """The canvas's picture at walk time ``t`` (s), set on the time slider."""
        self.page.evaluate("""(t) => {
            const slider = document.getElementById("time");
            slider.value = String(t);
            slider.dispatchEvent(new Event("input"));
        }""", t)
        return self.page.evaluate("document.getElementById('stick').toDataURL()")

    def close(self) -> None:
        self.context.close()


@pytest.fixture
def opened(browser):
    pages: list[Page] = []

    def open_page(url: str) -> Page:
        pages.append(Page(browser, url))
        return pages[-1]

    yield open_page
    for page in pages:
        assert page.errors == [], f"the console reported errors: {page.errors}"
        assert page.refused == [], f"the page asked the network for {page.refused}"
        page.close()


@needs_browser
def test_the_chart_shows_every_optimal_result_and_a_click_opens_its_gait(page_file, study, opened):
    results = Store(study).results()
    page = opened(page_file.as_uri())
    drawn = page.points()
    assert drawn["optimal"] == sum(r.optimal for r in results) == len(GAITS) * len(SPEEDS)
    assert drawn["failed"] == 1 and drawn["largest"] == len(GAITS)
    assert page.page.locator("#gait-pane").is_hidden()
    page.click_point(4, SPEEDS[-1], expect=f"gait=4&speed={SPEEDS[-1]:g}")
    title = page.page.locator("#gait-title")
    title.wait_for()
    assert title.inner_text() == f"table3, gait 4 at {SPEEDS[-1]:g} m/s"
    assert re.search(rf"gait=4&speed={SPEEDS[-1]:g}$", page.page.evaluate("location.hash"))
    # A second point, shift-clicked, is overlaid: its torques dotted, its name in the fragment.
    page.click_point(1, SPEEDS[-1], expect="compare=", shift=True)
    assert page.page.evaluate("location.hash").endswith(f"compare=1@{SPEEDS[-1]:g}")
    assert page.page.evaluate("document.getElementById('histories').data.some((t) => t.line.dash === 'dot')")
    # A point that is not optimal opens its numbers and status, and says that its motion is not carried.
    page.click_point(4, NOT_OPTIMAL_SPEED, expect=f"speed={NOT_OPTIMAL_SPEED:g}", kind="failed")
    assert "iteration_limit" in page.page.locator("#gait-facts").inner_text()
    assert page.page.locator("#limits").inner_text().startswith("not optimal")
    assert page.page.locator("#stick").is_hidden()


@needs_browser
def test_a_fragment_opens_that_gait_and_its_animation_moves(page_file, study, opened):
    page = opened(f"{page_file.as_uri()}#robot=table3&gait=1&speed={SPEEDS[0]:g}")
    assert page.page.locator("#gait-title").inner_text() == f"table3, gait 1 at {SPEEDS[0]:g} m/s"
    assert page.page.locator("#gait-facts").inner_text().startswith(f"1 flat, impact, {SPEEDS[0]:g} m/s: optimal")
    duration = Store(study).load(1, SPEEDS[0]).duration
    start, middle, again = page.frame_at(0.0), page.frame_at(duration / 2), page.frame_at(0.0)
    assert start != middle, "the stick figure does not move between t = 0 and half a step"
    assert start == again
    assert page.page.locator("#play").inner_text() == "play"  # the slider paused it


@needs_browser
def test_the_limits_table_names_the_joints_of_the_binding_limits(page_file, study, opened):
    result = Store(study).load(4, SPEEDS[0])
    joints = {joint for entry in result.limits["binding"] for joint in entry["joints"]}
    assert joints, "the test needs a result whose binding limits include a joint's"
    page = opened(f"{page_file.as_uri()}#robot=table3&gait=4&speed={SPEEDS[0]:g}")
    cells = page.page.locator("#limits-table tr td:nth-child(2)").all_inner_texts()
    assert len(cells) == len(result.limits["binding"])
    assert joints == {joint for cell in cells for joint in cell.split(", ") if joint != "–"}
    command = page.page.locator("#play-command").inner_text()
    assert command == f"biped-gaits play table3/{result_name(4, SPEEDS[0])}"


@needs_browser
def test_a_result_without_limits_shows_what_it_can_and_says_what_it_left_out(study, tmp_path, opened):
    older = tmp_path / "older"
    result = Store(study).load(1, SPEEDS[0])
    replace(result, limits={}).save(older / result_name(1, SPEEDS[0]))
    (older / "gait2_0.5.json").write_text('{"schema": "another.tool/1"}')
    (older / "gait3_0.5.json").write_text('{"schema": "biped-gaits.result/1", "robot": {')
    path, notes = write_explorer([study, older], tmp_path / "page.html")
    assert any("gait2_0.5.json" in n and "not a biped-gaits.result/1" in n for n in notes)
    assert any("gait3_0.5.json" in n and "not complete JSON" in n for n in notes)
    assert any("carry no binding limits" in n for n in notes)
    page = opened(f"{path.as_uri()}#robot=table3:older&gait=1&speed={SPEEDS[0]:g}")
    assert page.page.locator("#views button").all_inner_texts() == ["table3 in table3", "table3 in older",
                                                                     "all robots: the cheapest gait"]
    assert page.page.locator("#limits").inner_text().startswith("not recorded")
    assert page.page.locator("#notes li").count() == len(notes)


def test_a_result_whose_urdf_is_gone_is_a_point_without_its_motion(tmp_path):
    folder = tmp_path / "strider"
    folder.mkdir()
    shutil.copy(DATA / "strider_gait5_0.5.json", folder / result_name(5, 0.5))  # without strider.urdf
    results, notes = read_sweeps([folder])
    data = study_data(results, notes)
    (robot,) = data["robots"]
    assert [p["key"] for p in robot["points"]] == ["5@0.5"] and robot["details"] == {}
    assert len(data["notes"]) == 1 and "strider gait 5 at 0.5 m/s: its motion left out (the URDF" in data["notes"][0]


def test_a_folder_with_nothing_to_show_is_one_line_and_writes_no_file(tmp_path):
    target = tmp_path / "page.html"
    target.write_text("the page before")
    (tmp_path / "empty").mkdir()
    (tmp_path / "foreign").mkdir()
    (tmp_path / "foreign" / "gait1_0.5.json").write_text("[1, 2]")
    for folders, said in (([tmp_path / "empty"], "holds no result files"), ([tmp_path / "missing"], "not a folder"),
                          ([tmp_path / "foreign"], "not a biped-gaits.result/1 result file")):
        run = subprocess.run([*CLI, "report", *map(str, folders), "--html", str(target)], capture_output=True,
                             text=True)
        assert run.returncode == 2 and run.stdout == ""
        assert run.stderr.count("\n") == 1 and said in run.stderr and "Traceback" not in run.stderr
    assert target.read_text() == "the page before"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["empty", "foreign", "page.html"]


def test_the_page_is_self_contained_and_its_data_holds_every_optimal_gait(study):
    results, notes = read_sweeps([study])
    text = explorer_page(results, notes)
    assert not re.search(r"<(script|link|img)[^>]+(src|href)=", text)
    data = json.loads(re.search(r'<script type="application/json" id="study-data">(.*?)</script>', text, re.S)
                      .group(1))
    (robot,) = data["robots"]
    assert sorted(robot["details"]) == sorted(f"{r.gait}@{speed_label(r.speed)}" for r in results.values()
                                              if r.optimal)
    assert {band["gait"] for band in robot["bands"]} <= set(GAITS)


def test_the_cli_writes_the_page_and_warns_of_what_it_left_out(study, tmp_path):
    shutil.copytree(study, tmp_path / "table3")
    (tmp_path / "table3" / "gait2_0.5.json").write_text("not json")
    run = subprocess.run([*CLI, "report", str(tmp_path / "table3"), "--html", str(tmp_path / "study.html")],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith(f"page {tmp_path / 'study.html'} (") and "gait2_0.5.json" in run.stderr
    assert (tmp_path / "study.html").stat().st_size > 1_000_000  # plotly.js is in it
