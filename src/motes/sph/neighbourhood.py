"""The record an SPH fluid hands its pressure solver: who neighbours whom, and the sums
every solver needs, at the start of a step."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from motes.geometry.samples import FreeBodies
from motes.sph import _boundary_kernels

__all__ = ["Neighbourhood"]


@dataclass(frozen=True, slots=True, eq=False)
class Neighbourhood:
    """Fluid particles and boundary samples with their neighbour lists and kernel sums.

    Index ``i < n`` is a fluid particle, ``n ≤ i < n + m`` a boundary sample. Arrays are
    (·, 3), z = 0 in 2-D.

    Attributes
    ----------
    position : ndarray, shape (n + m, 3)
        Fluid positions, then the boundary samples', m.
    mass : ndarray, shape (n,)
        Fluid particle masses m_i, kg.
    density : ndarray, shape (n,)
        ρ_i from the fluid and the samples (Akinci et al. 2012), kg/m^d.
    ids : ndarray of int, shape (n,)
        The fluid particles' stable ids (a solver's warm start follows them through births
        and deaths).
    boundary_volume : ndarray, shape (m,)
        Ψ_b of the samples, m^d.
    boundary_velocity : ndarray, shape (m, 3)
        v_b of the samples, m/s.
    starts, indices : ndarray of int
        CSR neighbour lists of the fluid particles (indices ≥ n are samples).
    gradients : ndarray, shape (pairs, 3)
        ∇W_ij of every listed pair, 1/m^(d+1).
    support : float
        Kernel support h, m.
    sigma : float
        Cubic-spline normalisation σ_d / h^d.
    rest_density : float
        ρ0, kg/m^d.
    spacing : float
        Particle spacing, m.
    dim : int
    free_bodies : FreeBodies or None
        The free rigid bodies behind some samples, for a solver that couples them
        strongly (None: every sample moves as it was told).
    gravity : ndarray, shape (3,), or None
        g, m/s², for the hydrostatic part of the samples' pressure
        (:func:`motes.sph.solver.hydrostatic_boundary`); None: mirrored pressure alone.
    hydrostatic : ndarray of bool, shape (m,), or None
        The samples that take it (None: all).
    """

    position: NDArray[np.float64]
    mass: NDArray[np.float64]
    density: NDArray[np.float64]
    ids: NDArray[np.int64]
    boundary_volume: NDArray[np.float64]
    boundary_velocity: NDArray[np.float64]
    starts: NDArray[np.int64]
    indices: NDArray[np.int64]
    gradients: NDArray[np.float64]
    support: float
    sigma: float
    rest_density: float
    spacing: float
    dim: int
    free_bodies: FreeBodies | None = None
    gravity: NDArray[np.float64] | None = None
    hydrostatic: NDArray[np.bool_] | None = None

    @property
    def n(self) -> int:
        """Fluid particles."""
        return int(self.mass.shape[0])

    def onto_samples(self, pairs: NDArray[np.float64]) -> NDArray[np.float64]:
        """Sum per-pair vectors (pairs, 3) onto the boundary samples of the pairs, (m, 3)
        (fluid–fluid pairs are ignored)."""
        return np.asarray(_boundary_kernels.sum_onto_samples(
            self.indices, self.n, pairs, len(self.boundary_volume)))
