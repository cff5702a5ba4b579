"""Figures, meshcat playback and the study explorer page of gait results; reads results, never optimizes.

``explorer_page`` and ``write_explorer`` (``viz.explorer``) are imported on first use: they bring matplotlib,
which ``play`` does not need.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from .playback import LivePlayback, export_html, play

if TYPE_CHECKING:
    from .explorer import explorer_page, write_explorer

LAZY = {"explorer_page": "explorer", "write_explorer": "explorer"}
"""Names imported on first use: name to the module that defines it."""

__all__ = ["LivePlayback", "explorer_page", "export_html", "play", "write_explorer"]


def __getattr__(name: str) -> Any:
    """Import a name of ``LAZY`` from its module on first use."""
    if name not in LAZY:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{LAZY[name]}", __name__), name)
    globals()[name] = value
    return value
