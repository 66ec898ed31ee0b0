"""The force contract shared by every force in motes.

How to add a force
------------------
Write a small keyword-only dataclass with the force's parameters and implement

* ``accumulate(ctx, out)``: **add** this force (newtons) for the positions and velocities
  in ``ctx`` into ``out`` (shape (n, d)). ``ctx`` may hold an intermediate Runge–Kutta
  stage rather than the particles' own arrays, so read state only from ``ctx``.
* ``energy(ctx) -> float`` for a conservative force: the potential energy (joules) whose
  negative gradient is the force; tests check ``f = −∇E`` by finite differences.

Loops over particles belong in a Numba kernel in the package's ``_kernels.py``; gather
per particle (``prange`` over the receiving particle) so that no two threads write the
same entry and results do not depend on the thread count.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from motes.neighbors.grid import NeighborList, NeighborSearch
from motes.state import Particles

__all__ = ["ConservativeForce", "Force", "ForceContext", "UniformAcceleration"]


@dataclass(frozen=True, slots=True)
class ForceContext:
    """The state at which forces are evaluated.

    Attributes
    ----------
    t : float
        Time, s.
    position, velocity : ndarray, shape (n, d)
        Possibly an intermediate stage, not the particles' stored state.
    mass : ndarray, shape (n,)
    particles : Particles
        For per-particle fields other than position and velocity.
    search : NeighborSearch, optional
        The system's shared neighbour search (spatial forces call :meth:`neighbors`).
    """

    t: float
    position: NDArray[np.float64]
    velocity: NDArray[np.float64]
    mass: NDArray[np.float64]
    particles: Particles
    search: NeighborSearch | None = None

    def neighbors(self, radius: float) -> NeighborList:
        """Neighbour lists complete for ``radius`` at this context's positions.

        Every spatial force of one evaluation shares the system's search, which rebuilds
        only when its Verlet skin is used up.
        """
        if self.search is None:
            raise ValueError("this force needs neighbours: give the ParticleSystem a "
                             "NeighborSearch (neighbors=...)")
        return self.search.query(self.position, radius)

    @property
    def n(self) -> int:
        """Number of particles."""
        return int(self.position.shape[0])

    @property
    def dim(self) -> int:
        """Spatial dimension."""
        return int(self.position.shape[1])


@runtime_checkable
class Force(Protocol):
    """Anything that adds forces into an accumulator."""

    def accumulate(self, ctx: ForceContext, out: NDArray[np.float64]) -> None:
        """Add this force at ``ctx`` into ``out``, shape (n, d), newtons."""


@runtime_checkable
class ConservativeForce(Force, Protocol):
    """A force derived from a potential energy."""

    def energy(self, ctx: ForceContext) -> float:
        """Potential energy at ``ctx``, joules."""


@runtime_checkable
class UniformAcceleration(Force, Protocol):
    """A force that accelerates every particle alike (gravity).

    Colliders tell a resting contact from a bounce by the speed such forces add in one
    step, so a body at rest on the floor stays at rest instead of jittering.
    """

    def uniform_acceleration(self) -> float:
        """The size of the acceleration, m/s²."""
