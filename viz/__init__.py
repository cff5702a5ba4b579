"""Figures and meshcat playback of gait results; reads results, never optimizes."""

from .playback import LivePlayback, export_html, play

__all__ = ["LivePlayback", "export_html", "play"]
