"""Figures and meshcat playback of gait results; reads results, never optimizes."""
