"""A meshcat server that listens on 127.0.0.1 only.

meshcat 0.3.2 binds its ZeroMQ socket to 127.0.0.1 but its web server (tornado's ``Application.listen``
without an address) to every interface, which would show the scene to the whole network. This module runs
meshcat's own server with the web server bound to ``HOST`` too: ``python -m viz.meshcat_server`` prints
``zmq_url=…`` and ``web_url=…`` like ``meshcat-server``; ``start()`` runs it as a subprocess.
"""

from __future__ import annotations

import functools
import os
import subprocess
import sys
from typing import Any

from meshcat.servers.zmqserver import ZMQWebSocketBridge, match_web_url, match_zmq_url

from biped_gaits.solve.forks import die_with_parent

HOST = "127.0.0.1"


class LocalBridge(ZMQWebSocketBridge):
    """meshcat's ZeroMQ-to-websocket bridge with its web server bound to ``HOST``."""

    def __init__(self) -> None:
        super().__init__(host=HOST)

    def make_app(self) -> Any:
        """The tornado application of meshcat, its ``listen`` bound to ``HOST`` instead of every interface."""
        app = super().make_app()
        app.listen = functools.partial(app.listen, address=HOST)
        return app


def start() -> tuple[subprocess.Popen[bytes], str, str]:
    """Start the server in a subprocess; return it, its ZeroMQ URL and its web URL.

    The server ends with this process, however it ends (``kill -9`` too: ``forks.die_with_parent``).
    """
    process = subprocess.Popen([sys.executable, "-u", "-m", "biped_gaits.viz.meshcat_server"], stdout=subprocess.PIPE,
                               stderr=subprocess.DEVNULL, start_new_session=True,
                               preexec_fn=functools.partial(die_with_parent, os.getpid()))
    assert process.stdout is not None
    zmq_line, web_line = process.stdout.readline().decode(), process.stdout.readline().decode()
    if process.poll() is not None or not web_line:
        raise RuntimeError(f"the meshcat server exited with code {process.wait()} before giving its URLs")
    return process, match_zmq_url(zmq_line.strip()), match_web_url(web_line.strip())


def main() -> None:
    """Serve until interrupted."""
    bridge = LocalBridge()
    print(f"zmq_url={bridge.zmq_url}")
    print(f"web_url={bridge.web_url}")
    try:
        bridge.run()
    except KeyboardInterrupt:
        pass


if __name__ == "__main__":
    main()
