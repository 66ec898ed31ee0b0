"""The registry of scene kinds: the value of a scene's top-level ``model`` key → its
schema class, a plain name → class map. Each schema builds its own world
(:meth:`~motes.scene.common.SceneBase.build`).

The map imports a kind's schema when the kind is first looked up, so that loading an
MD scene does not build the fluid's tables (the schemas of all five kinds take about
half a second to import; a one-step run should not wait for the four it does not use).

How to add a scene kind
-----------------------
Make a sub-package of :mod:`motes.scene` with a ``schema`` module (a
:class:`~motes.scene.common.SceneBase` subclass with ``model: Literal["…"]``, its tables,
its ``particle_count`` and a ``build`` that imports its builder) and a ``build`` module
(scene → :class:`~motes.scene.built.BuiltScene`, whose ``world`` holds the models); add
its name and ``"module:Class"`` here and a built-in TOML under ``builtin/``. The scene
tests (validate, show, run a few frames against a physical property, resume bit for bit)
and ``docs/scenes.md`` pick it up.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from importlib import import_module
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from motes.scene.common import SceneBase

__all__ = ["SCENE_KINDS"]


class _SchemaMap(Mapping[str, "type[SceneBase]"]):
    """Name → schema class, each class imported from its ``"module:Class"`` on first use."""

    def __init__(self, paths: dict[str, str]) -> None:
        self._paths = paths
        self._classes: dict[str, type[SceneBase]] = {}

    def __getitem__(self, name: str) -> type[SceneBase]:
        if name not in self._classes:
            module, _, attribute = self._paths[name].partition(":")  # KeyError if unknown
            self._classes[name] = getattr(import_module(module), attribute)
        return self._classes[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._paths)

    def __len__(self) -> int:
        return len(self._paths)


SCENE_KINDS: Mapping[str, type[SceneBase]] = _SchemaMap({
    "particles": "motes.scene.particles.schema:ParticleScene",
    "md": "motes.scene.md.schema:MDScene",
    "vicsek": "motes.scene.flock.schema:VicsekScene",
    "flock": "motes.scene.flock.schema:FlockScene",
    "fluid": "motes.scene.fluid.schema:FluidScene"})
"""Every scene kind by its ``model`` name."""
