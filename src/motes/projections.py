"""Projections: rules that reset part of the state between steps.

Some models are not forces: "geometric flight" caps a boid's speed (Reynolds 1987) and the
Vicsek model replaces headings outright. A projection runs after each accepted step (after
periodic wrapping and colliders) on the particles' stored state.

How to add a projection
-----------------------
Write a keyword-only dataclass with ``apply(particles, t, search) -> bool`` that changes
``particles`` in place and returns True if it changed anything (so a stepper drops cached
derivatives). A projection that carries memory between steps (a step counter) adds
``get_state() -> dict`` and ``set_state(dict)`` so checkpoints resume bit for bit.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from motes.neighbors.grid import NeighborSearch
from motes.state import Particles

__all__ = ["Projection", "SpeedLimit"]


@runtime_checkable
class Projection(Protocol):
    """Changes the stored state after a step."""

    def apply(self, particles: Particles, t: float, search: NeighborSearch | None) -> bool:
        """Project ``particles`` in place at time ``t``; True if anything changed."""


@dataclass(frozen=True, kw_only=True)
class SpeedLimit:
    """Clamp every speed into ``[minimum, maximum]``, keeping the direction.

    A particle at rest stays at rest (it has no direction to speed up along).
    """

    minimum: float = 0.0
    maximum: float = float("inf")

    def __post_init__(self) -> None:
        if not 0 <= self.minimum <= self.maximum:
            raise ValueError(f"speed limits need 0 ≤ minimum ≤ maximum, got {self.minimum}, "
                             f"{self.maximum}")

    def apply(self, particles: Particles, t: float, search: NeighborSearch | None) -> bool:
        velocity = particles.velocity
        speed = np.sqrt(np.einsum("ij,ij->i", velocity, velocity))
        clamped = np.clip(speed, self.minimum, self.maximum)
        change = (clamped != speed) & (speed > 0)
        if not change.any():
            return False
        velocity[change] *= (clamped[change] / speed[change])[:, None]
        return True
