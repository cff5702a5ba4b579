"""Figures, meshcat playback and the study explorer page of gait results; reads results, never optimizes.

``explorer_page`` and ``write_explorer`` (``viz.explorer``) are imported on first use: they bring matplotlib,
which ``play`` does not need.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from biped_gaits.lazy import lazy_attributes

from .playback import LivePlayback, export_html, play

if TYPE_CHECKING:
    from .explorer import explorer_page, write_explorer

LAZY = {"explorer_page": "explorer", "write_explorer": "explorer"}
"""Names imported on first use: name to the module that defines it."""

__all__ = ["LivePlayback", "explorer_page", "export_html", "play", "write_explorer"]


__getattr__ = lazy_attributes(__name__, LAZY)
