"""Projections: rules that reset part of the state between steps.

Some models are not forces: "geometric flight" caps a boid's speed (Reynolds 1987) and the
Vicsek model replaces headings outright. Projections are between-step operators
(:mod:`motes.particles.operators`, where the contract is) that run after the colliders
on the particles' stored state.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from motes.particles.operators import Operator, StepContext
from motes.state import Particles

__all__ = ["SpatialSort", "SpeedLimit"]


@dataclass(frozen=True, kw_only=True)
class SpeedLimit(Operator):
    """Clamp every speed into ``[minimum, maximum]``, keeping the direction.

    A particle at rest stays at rest (it has no direction to speed up along).
    """

    minimum: float = 0.0
    maximum: float = float("inf")

    def __post_init__(self) -> None:
        if not 0 <= self.minimum <= self.maximum:
            raise ValueError(f"speed limits need 0 ≤ minimum ≤ maximum, got {self.minimum}, "
                             f"{self.maximum}")

    def apply(self, particles: Particles, step: StepContext) -> bool:
        velocity = particles.velocity
        speed = np.sqrt(np.einsum("ij,ij->i", velocity, velocity))
        clamped = np.clip(speed, self.minimum, self.maximum)
        change = (clamped != speed) & (speed > 0)
        if not change.any():
            return False
        velocity[change] *= (clamped[change] / speed[change])[:, None]
        return True


@dataclass(kw_only=True)
class SpatialSort(Operator):
    """Every ``every`` steps, store the particles in grid-cell order (LAMMPS ``atom_modify sort``).

    Neighbour gathers then read memory close together, which keeps large systems of moving
    particles (boids, gases) from slowing down as they mix. Only for systems whose forces
    do not refer to particles by index (springs do): the order changes, the ids do not.

    Parameters
    ----------
    every : int
        Steps between sorts.
    cell : float
        Edge of the sorting cells, m (about the interaction radius).
    """

    every: int = 20
    cell: float = 1.0
    steps: int = 0

    def __post_init__(self) -> None:
        if self.every < 1 or not self.cell > 0:
            raise ValueError("SpatialSort needs every ≥ 1 and cell > 0")

    def apply(self, particles: Particles, step: StepContext) -> bool:
        self.steps += 1
        if (self.steps - 1) % self.every or particles.n < 2:
            return False
        position = particles.position
        cells = np.floor((position - position.min(axis=0)) / self.cell).astype(np.int64)
        key = cells[:, 0]
        for axis in range(1, particles.dim):
            key = key * (int(cells[:, axis].max()) + 1) + cells[:, axis]
        order = np.argsort(key, kind="stable")
        particles.reorder(order)
        if step.search is not None:
            step.search.invalidate()
        return True

    def get_state(self) -> dict[str, Any]:
        """The step counter (it sets when the next sort happens)."""
        return {"steps": self.steps}

    def set_state(self, state: dict[str, Any]) -> None:
        """Restore :meth:`get_state`."""
        self.steps = int(state["steps"])
