"""The between-step operator contract: rules that change a particle model's stored state
after each accepted step.

Colliders' responses, Reeves' emitters and lifetimes, speed limits, the Vicsek heading
rule, nozzles and drains are all operators: discontinuous operations that run between
steps, never inside a derivative evaluation. A :class:`~motes.particles.ParticleSystem`
holds them in one explicit ordered list and runs them after every step in that order.

How to add an operator
----------------------
Subclass :class:`Operator` and implement :meth:`Operator.apply`: change ``particles`` in
place and return True if anything changed (the stepper then drops cached derivatives).
An operator that carries memory between steps (a generator, a step counter, a clock)
overrides :meth:`Operator.get_state` and :meth:`Operator.set_state`, so checkpoints
resume bit for bit; the defaults hold nothing.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from motes.contact.colliders import Collider
    from motes.neighbors.grid import NeighborSearch
    from motes.state import Particles

__all__ = ["Collisions", "Operator", "StepContext"]


@dataclass(frozen=True, slots=True)
class StepContext:
    """What an operator knows of the step that just ended.

    Attributes
    ----------
    t : float
        Time at the end of the step, s.
    dt : float
        The step, s.
    search : NeighborSearch, optional
        The model's shared neighbour search.
    resting_speed : float
        Speed the model's uniform accelerations (gravity) add in one step, m/s: below it a
        collider treats a contact as resting.
    """

    t: float
    dt: float
    search: NeighborSearch | None = None
    resting_speed: float = 0.0


class Operator:
    """Base of every between-step operator."""

    def apply(self, particles: Particles, step: StepContext) -> bool:
        """Change ``particles`` in place after a step; True if anything changed."""
        raise NotImplementedError

    def get_state(self) -> dict[str, Any]:
        """Memory carried between steps, for checkpoints (none by default)."""
        return {}

    def set_state(self, state: dict[str, Any]) -> None:
        """Restore :meth:`get_state`."""


class Collisions(Operator):
    """Resolve contacts with colliders (fixed shapes), one after another.

    Parameters
    ----------
    colliders : sequence of Collider

    Attributes
    ----------
    contacts : list of int
        Contacts each collider has resolved since this operator was made (a diagnostic,
        not part of the state: a fluid tank's safety-net box should never fire).
    """

    def __init__(self, colliders: Sequence[Collider]) -> None:
        self.colliders = list(colliders)
        self.contacts = [0] * len(self.colliders)

    def apply(self, particles: Particles, step: StepContext) -> bool:
        contacts = 0
        for k, collider in enumerate(self.colliders):
            made = collider.apply(particles.position, particles.velocity, step.resting_speed)
            self.contacts[k] += made
            contacts += made
        return contacts > 0
