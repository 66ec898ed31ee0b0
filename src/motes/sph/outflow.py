"""Outflow (a drain) for SPH fluids: particles whose centres enter a box leave the run."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motes.particles.operators import Operator, StepContext
from motes.sph.fluid import SPHFluid
from motes.state import Particles

__all__ = ["Outflow"]


@dataclass(kw_only=True, eq=False)
class Outflow(Operator):
    """A region that drains the fluid: between steps (a between-step operator), every
    particle whose centre lies in the box ``lower``–``upper`` is removed and counted, so
    long runs fed by inflows stay bounded and the water books still balance
    (:attr:`drained` particles of the fluid's mass).

    Parameters
    ----------
    fluid : SPHFluid
        The fluid drained (its solver memory follows the removals).
    lower, upper : array_like, shape (dim,)
        Corners of the drain, m.
    """

    fluid: SPHFluid
    lower: NDArray[np.float64]
    upper: NDArray[np.float64]
    drained: int = field(init=False, default=0)
    drained_mass: float = field(init=False, default=0.0)

    def __post_init__(self) -> None:
        dim = self.fluid.dim
        self.lower = np.asarray(self.lower, dtype=np.float64).reshape(dim)
        self.upper = np.asarray(self.upper, dtype=np.float64).reshape(dim)
        if np.any(self.upper <= self.lower):
            raise ValueError("an outflow's upper corner must exceed its lower on every axis")

    def apply(self, particles: Particles, step: StepContext) -> bool:
        if particles.n == 0:
            return False
        position = particles.position
        gone = np.all((position >= self.lower) & (position <= self.upper), axis=1)
        if not gone.any():
            return False
        self.drained += int(gone.sum())
        self.drained_mass += float(particles.mass[gone].sum())
        particles.remove(gone)
        return True

    def get_state(self) -> dict[str, Any]:
        return {"drained": self.drained, "drained_mass": self.drained_mass}

    def set_state(self, state: dict[str, Any]) -> None:
        self.drained = int(state["drained"])
        self.drained_mass = float(state["drained_mass"])
