"""Rendering: plots of studies and frames of scenes."""
