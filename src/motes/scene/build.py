"""Build a validated scene into a world ready to run."""

from __future__ import annotations

from motes.scene.built import BuiltScene
from motes.scene.common import SceneBase

__all__ = ["BuiltScene", "build_scene"]


def build_scene(scene: SceneBase) -> BuiltScene:
    """The world a scene of any kind describes (:meth:`SceneBase.build`)."""
    return scene.build()
