"""The coupling contract: what two or more models exchange, and the books of it.

How to add a coupling
---------------------
Subclass :class:`Coupling`; hold the models it joins (by reference, given at build time)
and override the phases it takes part in. A coupled world step from ``t`` to ``t + dt``
runs (:meth:`motes.world.World.step`):

1. :meth:`Coupling.publish` of every coupling at ``t`` — solids hand their boundary
   samples (:class:`motes.geometry.BoundarySamples`) to the fluid;
2. every model's :meth:`~motes.world.Model.step`, in the world's order (fluid first, then
   solids), each followed by :meth:`Coupling.after` of every coupling — where a coupling
   hands what the model just produced to the models after it (the reaction forces the
   fluid left on the samples, to the solids about to step);
3. :meth:`Coupling.exchange` of every coupling at ``t + dt`` — mass and its momentum
   (absorption into porous bodies, transport inside them, drops leaving them).

A coupling keeps books (:meth:`Coupling.books`) of everything it moved between models,
so a test can prove mass and momentum are conserved across it; it checkpoints its own
memory (generators, counters) in :meth:`Coupling.state_dict`. It may import the models it
joins (the coupling layer sits above the models); models never import couplings.
"""

from __future__ import annotations

from typing import Any

__all__ = ["Coupling"]


class Coupling:
    """Base of every coupling of a :class:`motes.world.World`; every phase a no-op."""

    name: str = "coupling"

    def publish(self, t: float) -> None:
        """Phase 1, before the models step from ``t``: hand over what they read."""

    def after(self, model: Any, t: float, dt: float) -> None:
        """Phase 2b, right after ``model`` stepped from ``t`` by ``dt``."""

    def exchange(self, t: float, dt: float) -> bool:
        """Phase 3, after the models stepped to ``t`` by ``dt``: move mass between them.

        Returns True if any model's state changed (its stepper then drops cached data).
        """
        return False

    def books(self) -> dict[str, float]:
        """Running totals of what the coupling moved (kg, kg·m/s, counts)."""
        return {}

    def state_dict(self) -> dict[str, Any]:
        """The coupling's own memory, for checkpoints."""
        return {}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore :meth:`state_dict`."""
