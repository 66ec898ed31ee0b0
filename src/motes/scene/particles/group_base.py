"""The contract of ``[[particles]]`` groups: each checks itself and adds itself.

How to add a group
------------------
Subclass :class:`GroupBase` with a ``kind: Literal["…"]`` tag and the group's keys, and
implement :meth:`GroupBase.particle_count` and :meth:`GroupBase.add`; override
:meth:`GroupBase.check` for rules that need the scene's ``dim``, :meth:`GroupBase.reach`
when the group can move beyond where it starts, and list per-axis keys in
``vector_fields``. Add the class to :data:`motes.scene.particles.groups.GROUPS`: the
``kind`` union is derived from it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np
from numpy.typing import NDArray

from motes.forces.base import Force
from motes.forces.constraints import Constraint
from motes.scene.common import Strict
from motes.state import Particles

__all__ = ["GroupBase", "GroupBuild"]


@dataclass
class GroupBuild:
    """What groups add to as they are built, in scene order.

    Attributes
    ----------
    particles : Particles
    rng : numpy.random.Generator
        The scene's generator (random placements draw from it in group order).
    lattice_springs, sheet_springs : list of Force
        Springs of lattice bodies, and of cloth sheets (they follow the scene's forces, in
        that order).
    constraints : list of Constraint
        Rods and pins of chains (before the scene's own constraints).
    """

    particles: Particles
    rng: np.random.Generator
    lattice_springs: list[Force] = field(default_factory=list)
    sheet_springs: list[Force] = field(default_factory=list)
    constraints: list[Constraint] = field(default_factory=list)


class GroupBase(Strict):
    """Base of every ``[[particles]]`` group."""

    vector_fields: ClassVar[tuple[str, ...]] = ()
    """Keys holding one value per axis (checked against the scene's ``dim``)."""
    fields: ClassVar[tuple[str, ...]] = ()
    """Per-particle fields the group needs beyond colour and radius."""
    constrained: ClassVar[bool] = False
    """Whether the group brings hard constraints (which backward Euler cannot take)."""


    def particle_count(self) -> int:
        """Particles the group adds."""
        raise NotImplementedError

    def vectors(self) -> list[tuple[tuple[str | int, ...], list[float]]]:
        """Per-axis values other than ``vector_fields`` (lists of points), with their key
        paths inside the group."""
        return []

    def check(self, dim: int) -> str | None:
        """What is wrong with the group in a ``dim``-D scene, or None."""
        return None

    def reach(self) -> NDArray[np.float64] | None:
        """Points (k, d) the group may reach beyond its particles' start (for framing)."""
        return None

    def add(self, build: GroupBuild) -> None:
        """Add the group's particles (and its springs and constraints) to ``build``."""
        raise NotImplementedError
