"""Watch a gait in the browser: live in meshcat, or as a self-contained HTML page.

Both show the same scene (``viz.meshcat_scene``): several steps of walking, the ground forces as arrows, the
ZMP as a marker, with meshcat's animation controls ("Open Controls", then "Animations") at the real speed.
"""

from __future__ import annotations

import subprocess
import webbrowser
from dataclasses import dataclass
from pathlib import Path

import meshcat

from biped_gaits.files import write_atomically
from biped_gaits.solve.result import GaitResult

from . import meshcat_server
from .animation import DEFAULT_HALF_STEPS, walk
from .meshcat_scene import draw
from .static_page import page_html, recorder

LOOPS = 1000
"""How many times the walk repeats before the animation stops."""


@dataclass
class LivePlayback:
    """A running meshcat server showing a gait.

    Attributes:
        url: the page to open, on 127.0.0.1.
        viewer: the meshcat visualizer connected to the server.
        server: the server process.

    """

    url: str
    viewer: meshcat.Visualizer
    server: subprocess.Popen[bytes]

    def close(self) -> None:
        """Stop the server."""
        self.server.terminate()
        self.server.wait()


def play(result: GaitResult, open_browser: bool = False, half_steps: int = DEFAULT_HALF_STEPS) -> LivePlayback:
    """Start a meshcat server on 127.0.0.1 showing the gait; print and return its URL.

    Args:
        result: the gait to show.
        open_browser: also open the page in the default web browser.
        half_steps: how many half steps to walk before the animation starts over.

    Returns:
        The running playback; ``close()`` it to stop the server (it also stops when Python exits).

    """
    server, zmq_url, url = meshcat_server.start()
    try:
        viewer = meshcat.Visualizer(zmq_url=zmq_url)
        robot = result.load_biped()
        draw(viewer, robot, walk(result, robot, half_steps), repetitions=LOOPS)
    except BaseException:
        server.terminate()
        raise
    if open_browser:
        webbrowser.open(url, new=2)
    return LivePlayback(url=url, viewer=viewer, server=server)


def export_html(result: GaitResult, path: str | Path, half_steps: int = DEFAULT_HALF_STEPS) -> Path:
    """Write a self-contained HTML page of the gait (nothing loaded from elsewhere); return its path.

    The page plays the walk in a loop; with the URL fragment ``#t=SECONDS`` it shows that instant, paused.
    The file is written atomically (a temporary file renamed over the target).

    Args:
        result: the gait to show.
        path: the HTML file to write.
        half_steps: how many half steps to walk before the animation starts over.

    """
    robot = result.load_biped()
    viewer = recorder()
    draw(viewer, robot, walk(result, robot, half_steps), repetitions=LOOPS)
    title = f"{result.robot['name']}, gait {result.gait}, {result.speed:g} m/s"
    return write_atomically(path, page_html(viewer, title))
