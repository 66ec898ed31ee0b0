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

__all__ = ["BoundarySamples", "FreeBodies"]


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


@dataclass(frozen=True, kw_only=True, eq=False)
class FreeBodies:
    """Free rigid bodies behind some of a fluid's boundary samples, and how those samples'
    velocities answer an impulse on them: what a pressure solver needs to couple the bodies
    strongly, moving them with the pressure it is solving for (Gissler et al. 2019,
    *Interlinked SPH pressure solvers for strong fluid-rigid coupling*, ACM TOG 38(1)).

    A sample of body B at arm r from its centre of mass, after impulses J_s at its samples
    s, moves by ``Δv_B + Δω_B × r`` with ``Δv_B = Σ_s J_s / M_B`` and ``Δω_B = I_B⁻¹ Σ_s
    r_s × J_s``.

    Attributes
    ----------
    sample : ndarray of int, shape (k,)
        Each sample's index among the fluid's boundary samples.
    owner : ndarray of int, shape (k,)
        Its body, 0 … B − 1.
    centre : ndarray, shape (B, 3)
        Centres of mass, m (z = 0 in 2-D).
    inverse_mass : ndarray, shape (B,)
        1/M_B, 1/kg (kg per metre of depth in 2-D).
    inverse_inertia : ndarray, shape (B, 3, 3)
        I_B⁻¹ in the world frame, 1/(kg m²); in 2-D only the zz entry is nonzero.
    acceleration : ndarray, shape (B, 3)
        What everything but the fluid does to each centre of mass this step (gravity),
        m/s².
    """

    sample: NDArray[np.int64]
    owner: NDArray[np.int64]
    centre: NDArray[np.float64]
    inverse_mass: NDArray[np.float64]
    inverse_inertia: NDArray[np.float64]
    acceleration: NDArray[np.float64]

    def __post_init__(self) -> None:
        count = len(self.inverse_mass)
        if (self.sample.shape != self.owner.shape or self.centre.shape != (count, 3)
                or self.inverse_inertia.shape != (count, 3, 3)
                or self.acceleration.shape != (count, 3)):
            raise ValueError("free bodies need sample and owner (k,), centre and "
                             "acceleration (B, 3), inverse_mass (B,), inverse_inertia "
                             "(B, 3, 3)")
