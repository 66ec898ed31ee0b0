"""Pins that move: nodes held on a keyframed path (a rail lifting a towel out of a pool)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from motes.geometry.keyframes import Keyframes
from motes.particles.operators import Operator, StepContext
from motes.state import Particles

__all__ = ["MovingPins"]


class MovingPins(Operator):
    """After every step, put pinned particles where their path has them.

    The particles must also be pinned for the integrator (the ``pinned`` field), so its
    solve leaves their velocity alone; this operator sets position ``x₀ + p(t)`` and
    velocity ``p′(t)`` (:class:`~motes.geometry.keyframes.Keyframes`), exactly at every
    step's end, so they never drift from the path.

    Parameters
    ----------
    index : array_like of int, shape (k,)
        The pinned particles (their rows never change: nothing is removed before them).
    rest : array_like, shape (k, d)
        Where they are when the path's offset is zero, m.
    path : Keyframes
        The offset, m, over time, s.
    """

    def __init__(self, index: NDArray[np.int64], rest: NDArray[np.float64],
                 path: Keyframes) -> None:
        self.index = np.asarray(index, dtype=np.int64)
        self.rest = np.asarray(rest, dtype=np.float64).reshape(len(self.index), -1)
        if path.dim != self.rest.shape[1]:
            raise ValueError(f"a {self.rest.shape[1]}-D pin needs a {self.rest.shape[1]}-D "
                             f"path, got {path.dim}")
        self.path = path

    def place(self, particles: Particles, t: float) -> None:
        """Pins to where the path has them at ``t``."""
        particles.position[self.index] = self.rest + self.path.at(t)
        particles.velocity[self.index] = self.path.velocity(t)

    def apply(self, particles: Particles, step: StepContext) -> bool:
        self.place(particles, step.t)
        return False

    def get_state(self) -> dict[str, Any]:
        return {}
