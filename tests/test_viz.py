"""Browser playback: the walk's frames, the self-contained page in headless Chromium, the live server."""

import colorsys
import re
import shutil
import subprocess
import urllib.request
from pathlib import Path

import matplotlib.image
import numpy as np
import pytest
from biped_gaits.viz.animation import walk
from biped_gaits.viz.meshcat_scene import MARK_SPACING
from biped_gaits.viz.robot_geometry import stick_figure, visual_model

from biped_gaits import load_robot, viz
from biped_gaits.cli import main
from biped_gaits.solve.result import GaitResult

DATA = Path(__file__).parent / "data"
GAIT1 = DATA / "table3_gait1_0.5.json"
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
WINDOW = (960, 540)
HUES = {"torso": (200.0, 230.0), "left leg": (5.0, 25.0), "right leg": (30.0, 50.0)}
"""Hue ranges (degrees) of the shipped URDFs' colours under meshcat's lights: blue, orange, yellow."""
MIN_SATURATION = 0.4
MIN_PIXELS = 200
"""Fewest pixels of each robot colour in a 960 x 540 screenshot."""
CENTRE_BAND = 0.15
"""Largest distance of the robot's centroid from the middle of the screenshot, as a fraction of its width."""
GROUND_ROW = -10
"""Row of the screenshot where the ground's lines are measured (near the bottom: the ground is in front)."""


@pytest.fixture(scope="module")
def gait1() -> GaitResult:
    return GaitResult.load(GAIT1)


@pytest.mark.parametrize("name", ["table3_gait1_0.5", "table3_gait3_0.7"])
def test_half_steps_advance_by_the_step_length_with_the_legs_exchanged(name, table3):
    result = GaitResult.load(DATA / f"{name}.json")
    period = 40  # frames a half step
    motion = walk(result, table3, half_steps=4, fps=period / result.duration)
    assert len(motion.t) == 4 * period + 1
    assert motion.t[-1] == pytest.approx(4 * result.duration)
    for frame in range(len(motion.t) - period - 1):  # the last frame ends a half step, the others start one
        later = frame + period
        np.testing.assert_allclose(motion.q[later], table3.exchange(motion.q[frame], -result.step_length),
                                   atol=1e-9)
        for side, other in (("left", "right"), ("right", "left")):
            np.testing.assert_allclose(motion.contact_force[other][later], motion.contact_force[side][frame],
                                       atol=1e-9)
            if np.any(motion.contact_force[side][frame]):
                np.testing.assert_allclose(motion.contact_point[other][later],
                                           motion.contact_point[side][frame] + [result.step_length, 0.0],
                                           atol=1e-9)
    # The first half step is the file's own: its first sample, its stance foot, its force.
    first = result.phases[0]
    np.testing.assert_allclose(motion.q[0], first["q"][0])
    np.testing.assert_allclose(motion.contact_force[result.stance_leg][0], first["contacts"][0]["force"][0])
    assert motion.q[-1, 0] - motion.q[0, 0] == pytest.approx(4 * result.step_length)


def test_zmp_is_the_flat_foot_centre_of_pressure(gait1, table3):
    motion = walk(gait1, table3, half_steps=1, fps=50.0)
    np.testing.assert_allclose(motion.zmp[0], gait1.phases[0]["contacts"][0]["point"][0][0])


def test_stick_figure_when_the_urdf_has_no_visuals(tmp_path, table3):
    urdf = (Path(__file__).parents[1] / "urdf" / "table3.urdf").read_text()
    bare = tmp_path / "bare.urdf"
    bare.write_text(re.sub(r"<visual>.*?</visual>", "", urdf, flags=re.S))
    robot = load_robot(bare)
    geometry = visual_model(robot)
    assert geometry.ngeoms == stick_figure(robot).ngeoms > 12
    assert visual_model(table3).ngeoms == 7  # the shipped boxes: torso and three per leg


def _screenshot(page: Path, seconds: float, out: Path, profile: Path) -> np.ndarray:
    command = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
               "--disable-background-networking", f"--user-data-dir={profile}", "--hide-scrollbars",
               f"--window-size={WINDOW[0]},{WINDOW[1]}", "--virtual-time-budget=3000", f"--screenshot={out}",
               f"{page.resolve().as_uri()}#t={seconds}"]
    subprocess.run(command, check=True, capture_output=True, timeout=60)
    return matplotlib.image.imread(out)[..., :3]


def _robot_pixels(image: np.ndarray) -> dict[str, np.ndarray]:
    """Boolean masks of the pixels of each robot colour."""
    hsv = np.apply_along_axis(lambda rgb: colorsys.rgb_to_hsv(*rgb), 2, image[::2, ::2])
    hue, saturation = hsv[..., 0] * 360.0, hsv[..., 1]
    return {part: (saturation > MIN_SATURATION) & (low <= hue) & (hue <= high)
            for part, (low, high) in HUES.items()}


@pytest.mark.skipif(not CHROMIUM, reason="needs a headless browser: install the package chromium "
                    "(apt-get install chromium; .ci/run installs it)")
def test_exported_page_shows_the_robot_walking(gait1, tmp_path):
    page = viz.export_html(gait1, tmp_path / "gait1.html")
    text = page.read_text()
    assert set(re.findall(r"https?://[^\s\"'<>)]+", text)) <= {"http://www.w3.org/1999/xhtml"}
    assert not re.search(r"<(script|link|img)[^>]+(src|href)=", text)

    times = (0.2, 5.5 * gait1.duration)  # the second in the last half step of six (the page stops after them)
    shots = [_screenshot(page, t, tmp_path / f"at_{t}.png", tmp_path / "profile") for t in times]
    for t, image in zip(times, shots, strict=True):
        masks = _robot_pixels(image)
        for part, mask in masks.items():
            assert 4 * mask.sum() > MIN_PIXELS, f"no {part} drawn at t = {t} s"
        _, columns = np.nonzero(masks["left leg"] | masks["right leg"] | masks["torso"])
        # The camera follows: the robot stays in the middle of the view, however far it has walked.
        assert abs(2 * columns.mean() / WINDOW[0] - 0.5) < CENTRE_BAND, f"the robot is off centre at t = {t} s"
        # The legs stand under the torso: their pixels are below the torso's in the image.
        assert np.nonzero(masks["left leg"])[0].mean() > np.nonzero(masks["torso"])[0].mean()
    # It walks: the ground's lines (every MARK_SPACING) slide back by the distance walked, modulo their spacing.
    early, late = (_line_columns(image[GROUND_ROW]) for image in shots)
    spacing = float(np.median(np.diff(early)))
    walked = gait1.step_length / gait1.duration * (times[1] - times[0]) / MARK_SPACING * spacing  # pixels
    measured = (late[0] - early[0]) % spacing
    expected = -walked % spacing
    assert min(abs(measured - expected), spacing - abs(measured - expected)) < 0.1 * spacing, (measured, expected)


def _line_columns(row: np.ndarray) -> np.ndarray:
    """Middle columns of the dark grey runs of one image row (the ground's lines)."""
    dark = (row.max(axis=1) < 0.45) & (np.ptp(row, axis=1) < 0.08)
    edges = np.diff(dark.astype(int))
    starts, ends = np.nonzero(edges == 1)[0] + 1, np.nonzero(edges == -1)[0] + 1
    if dark[0]:
        ends = ends[1:]
    return np.array([0.5 * (a + b) for a, b in zip(starts, ends, strict=False)])


def test_live_server_listens_on_localhost_only(gait1):
    playback = viz.play(gait1, half_steps=1)
    try:
        assert playback.url.startswith("http://127.0.0.1:")
        port = int(playback.url.split(":")[2].split("/")[0])
        with urllib.request.urlopen(playback.url, timeout=10) as response:
            assert response.status == 200
        listening = _listening_addresses(port)
        assert listening and listening <= {"0100007F"}, f"port {port} listens on {listening}"
    finally:
        playback.close()


def _listening_addresses(port: int) -> set[str]:
    """Local addresses (hex, as in /proc/net/tcp*) of the sockets listening on ``port``."""
    found = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        for line in Path(table).read_text().splitlines()[1:]:
            local, state = line.split()[1], line.split()[3]
            address, hex_port = local.split(":")
            if state == "0A" and int(hex_port, 16) == port:
                found.add(address)
    return found


def test_cli_play_html(tmp_path, capsys):
    out = tmp_path / "page.html"
    assert main(["play", str(GAIT1), "--html", str(out)]) == 0
    assert out.stat().st_size > 100_000
    assert str(out) in capsys.readouterr().out


@pytest.mark.parametrize("content", [None, "{not json", '{"schema": "other"}'])
def test_cli_play_bad_input_is_one_line(tmp_path, capsys, content):
    path = tmp_path / "bad.json"
    if content is not None:
        path.write_text(content)
    assert main(["play", str(path), "--html", str(tmp_path / "x.html")]) == 2
    error = capsys.readouterr().err
    assert error.startswith("biped-gaits: error:") and error.count("\n") == 1
    assert not (tmp_path / "x.html").exists()
