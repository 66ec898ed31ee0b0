"""Per-particle kernels for the colour field: isotropic spheres or Yu & Turk's ellipsoids.

Yu, J. & Turk, G. (2013), "Reconstructing surfaces of particle-based fluids using
anisotropic kernels", ACM Trans. Graph. 32(1), 5. Symbols as there: the neighbourhood
radius ``r_i`` (here twice the kernel's support 2h: with the support alone an interior
lattice particle has only 26 neighbours, and every surface particle would count as sparse
against the paper's N_ε = 25), weights ``w_ij = 1 − (|x_ij|/r_i)³``,
the weighted covariance ``C_i = R Σ Rᵀ`` (eigenvalues σ₁ ≥ σ₂ ≥ σ₃), the clamped
``Σ̃ = diag(σ₁, max(σ₂, σ₁/k_r), max(σ₃, σ₁/k_r))`` for a full neighbourhood (more than
``N_ε`` neighbours) and ``k_n I`` for a sparse one, ``G_i = R Σ̃⁻¹ Rᵀ / h`` and the
smoothed centres ``x̄_i = (1 − λ) x_i + λ x_i^w`` (their eq. 6).

One choice differs from the paper: instead of its fixed scale ``k_s`` (1400, tuned to
their units), ``Σ̃`` of a full neighbourhood is scaled to unit determinant, so every
ellipsoid keeps the volume of the isotropic sphere — a flat sheet's kernels flatten and
widen without the field's total changing, whatever the spacing.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from motes.surface import _kernels

if TYPE_CHECKING:
    from motes.neighbors import CellGrid

__all__ = ["Neighbourhoods", "ParticleKernels", "anisotropic_kernels", "neighbourhoods"]


@dataclass(frozen=True)
class Neighbourhoods:
    """What a particle's neighbours say about it.

    Attributes
    ----------
    density : ndarray, shape (n,)
        SPH density ``ρ_i`` (cubic spline of support 2h), kg/m³.
    mean : ndarray, shape (n, 3)
        Yu & Turk's weighted mean ``x_i^w`` within r_i, m.
    covariance : ndarray, shape (n, 3, 3)
        Their weighted covariance ``C_i``, m².
    count : ndarray of int64, shape (n,)
        Neighbours within r_i.
    """

    density: NDArray[np.float64]
    mean: NDArray[np.float64]
    covariance: NDArray[np.float64]
    count: NDArray[np.int64]


def neighbourhoods(position: NDArray[np.float64], h: float, mass: float, radius: float,
                   grid: CellGrid | None = None) -> Neighbourhoods:
    """Densities, and the weighted moments within ``radius`` (m, at least 2h), of every
    particle, gathered from ``grid`` (these particles' cells; cells of side 2h are built
    where it is not given)."""
    from motes.neighbors import CellGrid

    x = np.ascontiguousarray(position, dtype=np.float64)
    n = len(x)
    grid = grid if grid is not None else CellGrid.of(x, 2.0 * h)
    density, mean = np.empty(n), np.empty((n, 3))
    covariance, count = np.empty((n, 3, 3)), np.empty(n, dtype=np.int64)
    _kernels.neighbourhood_moments(x, grid.lower, grid.size, grid.cells, grid.offsets,
                                   grid.order, grid.sorted_position, h, max(radius, 2.0 * h),
                                   mass, density, mean, covariance, count)
    return Neighbourhoods(density, mean, covariance, count)


@dataclass(frozen=True)
class ParticleKernels:
    """What the colour field needs per particle.

    Attributes
    ----------
    centre : ndarray, shape (n, 3)
        Kernel centres (smoothed for anisotropic kernels), m.
    quadric : ndarray, shape (n, 3, 3)
        ``M_j = G_jᵀ G_j``, 1/m²: the kernel is ``det(G) P(√(rᵀ M r))``.
    determinant : ndarray, shape (n,)
        ``det(G_j)``, 1/m³.
    extent : ndarray, shape (n, 3)
        Half-widths along x, y, z of the support ``rᵀ M r < 4`` (``2 √((M⁻¹)_aa)``), m.
    sparse : ndarray of bool, shape (n,)
        Particles with at most N_ε neighbours (spheres of k_n h).
    """

    centre: NDArray[np.float64]
    quadric: NDArray[np.float64]
    determinant: NDArray[np.float64]
    extent: NDArray[np.float64]
    sparse: NDArray[np.bool_]


NEIGHBOURHOOD = 4.0
"""The anisotropy's neighbourhood radius r_i in smoothing lengths h (twice the support)."""


def anisotropic_kernels(position: NDArray[np.float64], h: float, around: Neighbourhoods, *,
                        stretch: float = 2.0, sparse: int = 25, sparse_scale: float = 0.5,
                        smoothing: float = 0.0) -> ParticleKernels:
    """Yu & Turk's ellipsoids from the particles' :func:`neighbourhoods` within r_i.

    Parameters
    ----------
    position : ndarray, shape (n, 3)
    h : float
        Smoothing length, m (support 2h; the neighbourhood radius r_i =
        :data:`NEIGHBOURHOOD` h).
    around : Neighbourhoods
        Moments within r_i.
    stretch : float
        ``k_r``: the largest ratio of an ellipsoid's axes. The paper's 4, with the
        unit-determinant scaling, split a two-layer sheet into two surfaces and made
        droplets of a noisy pool's top (docs/surface.md); 2 keeps both whole.
    sparse : int
        ``N_ε``: at most this many neighbours and the kernel is a sphere ``k_n``·h.
    sparse_scale : float
        ``k_n``: a lone particle's sphere shrinks to this fraction (no blobs).
    smoothing : float
        ``λ`` of the centres' Laplacian smoothing.
    """
    x = np.ascontiguousarray(position, dtype=np.float64)
    n = len(x)
    full = around.count > sparse
    quadric, extent, determinant = np.empty((n, 3, 3)), np.empty((n, 3)), np.empty(n)
    # Σ̃ of a full neighbourhood scaled to unit determinant (see above); G = R Σ̃⁻¹ Rᵀ / h:
    # an axis σ̃ long stretches the kernel by σ̃ along it (σ̃ = k_n for a sparse sphere).
    _kernels.ellipsoids(np.ascontiguousarray(around.covariance), ~full, h, stretch,
                        sparse_scale, quadric, extent, determinant)
    centre = (1.0 - smoothing) * x + smoothing * around.mean
    return ParticleKernels(np.ascontiguousarray(centre), quadric, determinant, extent, ~full)
