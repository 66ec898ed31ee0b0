"""Scene classes by the value of the top-level ``model`` key: a plain name → class map."""

from __future__ import annotations

from motes.scene.flock_schema import FlockScene, VicsekScene
from motes.scene.fluid_schema import FluidScene
from motes.scene.md_schema import MDScene
from motes.scene.schema import ParticleScene, SceneBase

__all__ = ["SCENE_MODELS"]

SCENE_MODELS: dict[str, type[SceneBase]] = {
    "particles": ParticleScene, "md": MDScene, "vicsek": VicsekScene, "flock": FlockScene,
    "fluid": FluidScene}
"""Every scene model; each has a builder in :data:`motes.scene.build.SCENE_BUILDERS`."""
