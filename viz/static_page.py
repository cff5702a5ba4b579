"""A meshcat scene as one self-contained HTML page, recorded without a server.

``recorder()`` gives a ``meshcat.Visualizer`` whose commands are kept instead of sent; ``page_html(viewer)``
writes them, with meshcat's viewer script embedded, into a page that loads nothing from anywhere else. Unlike
meshcat's ``Visualizer.static_html()`` this needs no running server, and the page understands a URL fragment
``#t=SECONDS``: it then pauses the animation at that time (used by the browser tests, handy for sharing a
moment of a gait).
"""

from __future__ import annotations

import base64
import html
from importlib import resources
from typing import Any

import meshcat
import umsgpack

PAGE = """<!DOCTYPE html>
<html>
<head><meta charset="utf-8"><title>{title}</title>
<style>body {{ margin: 0; }} #meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}</style>
</head>
<body>
<div id="meshcat-pane"></div>
<script>{viewer_script}</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
function decode(text) {{ return Uint8Array.from(atob(text), (c) => c.charCodeAt(0)); }}
[{commands}].forEach((command) => viewer.handle_command_bytearray(decode(command)));
function seek_from_fragment() {{
  var t = new URLSearchParams(location.hash.slice(1)).get("t");
  if (t === null || isNaN(Number(t))) return;
  viewer.animator.pause();
  viewer.animator.seek(Number(t));
  viewer.animator.display_progress(Number(t));
}}
seek_from_fragment();
window.addEventListener("hashchange", seek_from_fragment);
</script>
</body>
</html>
"""


class RecordingWindow:
    """Stands in for meshcat's ``ViewerWindow``: keeps the last command of each kind for each path, in order."""

    def __init__(self) -> None:
        self.commands: dict[tuple[str, ...], bytes] = {}

    def send(self, command: Any) -> None:
        """Record one meshcat command (``SetObject``, ``SetTransform``, ``SetProperty``, ``SetAnimation``…)."""
        data = command.lower()
        path = data.get("path", "")
        if data["type"] == "delete":
            self.commands = {key: value for key, value in self.commands.items()
                             if key[1] != path and not key[1].startswith(path.rstrip("/") + "/")}
            return
        key = (data["type"], path, data.get("property", ""))
        self.commands.pop(key, None)
        self.commands[key] = umsgpack.packb(data)


def recorder() -> meshcat.Visualizer:
    """A meshcat visualizer that records its scene for ``page_html``."""
    return meshcat.Visualizer(window=RecordingWindow())


def page_html(viewer: meshcat.Visualizer, title: str = "biped_gaits") -> str:
    """The self-contained page of a recorded scene (see ``recorder``)."""
    script = resources.files("meshcat").joinpath("viewer/dist/main.min.js").read_text(encoding="utf-8")
    commands = ",\n".join(f'"{base64.b64encode(data).decode("ascii")}"'
                          for data in viewer.window.commands.values())
    return PAGE.format(title=html.escape(title), viewer_script=script, commands=commands)
