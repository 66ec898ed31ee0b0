"""Scenes: TOML files validated by pydantic, built into simulations."""

from motes.scene.load import (
    LoadedScene,
    SceneError,
    builtin_scenes,
    load_scene,
    parse_scene,
    scene,
)

__all__ = ["LoadedScene", "SceneError", "builtin_scenes", "load_scene", "parse_scene", "scene"]
