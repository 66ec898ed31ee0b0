"""The registry of scene kinds: the value of a scene's top-level ``model`` key → its
schema class, a plain name → class map. Each schema builds its own world
(:meth:`~motes.scene.common.SceneBase.build`).

How to add a scene kind
-----------------------
Make a sub-package of :mod:`motes.scene` with a ``schema`` module (a
:class:`~motes.scene.common.SceneBase` subclass with ``model: Literal["…"]``, its tables,
its ``particle_count`` and a ``build`` that imports its builder) and a ``build`` module
(scene → :class:`~motes.scene.built.BuiltScene`, whose ``world`` holds the models); add
the class here and a built-in TOML under ``builtin/``. The scene tests (validate, show,
run a few frames against a physical property, resume bit for bit) and ``docs/scenes.md``
pick it up.
"""

from __future__ import annotations

from motes.scene.common import SceneBase
from motes.scene.flock.schema import FlockScene, VicsekScene
from motes.scene.fluid.schema import FluidScene
from motes.scene.md.schema import MDScene
from motes.scene.particles.schema import ParticleScene

__all__ = ["SCENE_KINDS"]

SCENE_KINDS: dict[str, type[SceneBase]] = {
    "particles": ParticleScene, "md": MDScene, "vicsek": VicsekScene, "flock": FlockScene,
    "fluid": FluidScene}
"""Every scene kind by its ``model`` name."""
