"""``BoundarySamples``: the plain record a solid hands to a fluid.

A fluid sees every solid it touches only through this record, so a fluid never imports a
solid and a solid never imports the fluid (Akinci et al. 2012, *Versatile rigid-fluid
coupling for incompressible SPH*: a solid is a set of boundary particles with volumes
Ψ_b; the fluid's density, pressure and friction terms sum over them).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

__all__ = ["BoundarySamples"]


@dataclass(frozen=True, kw_only=True, eq=False)
class BoundarySamples:
    """Boundary samples of one or more solids at one instant.

    Attributes
    ----------
    position : ndarray, shape (k, d)
        Sample positions, m.
    velocity : ndarray, shape (k, d)
        Sample velocities, m/s (the fluid's density rate and friction use v_i − v_b).
    volume : ndarray, shape (k,)
        Akinci volumes Ψ_b, m³ (m² in 2-D): the fluid volume each sample stands for.
    owner : ndarray of int, shape (k,)
        Index of the body each sample belongs to, within the solid model.
    moving : bool
        False when the samples never move (the fluid may keep them binned).
    """

    position: NDArray[np.float64]
    velocity: NDArray[np.float64]
    volume: NDArray[np.float64]
    owner: NDArray[np.int64] = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    moving: bool = True

    def __post_init__(self) -> None:
        k = len(self.position)
        if self.velocity.shape != self.position.shape or self.volume.shape != (k,):
            raise ValueError("boundary samples need position (k, d), velocity (k, d) and "
                             "volume (k,)")
        if self.owner.size == 0 and k:
            object.__setattr__(self, "owner", np.zeros(k, dtype=np.int64))

    def __len__(self) -> int:
        return len(self.position)
