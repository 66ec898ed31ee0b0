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

import numpy as np
from numpy.typing import NDArray

from motes.surface import _kernels

__all__ = ["ParticleKernels", "anisotropic_kernels", "isotropic_kernels"]


@dataclass(frozen=True)
class ParticleKernels:
    """What the colour field needs per particle.

    Attributes
    ----------
    centre : ndarray, shape (n, 3)
        Kernel centres (smoothed for anisotropic kernels), m.
    transform : ndarray, shape (n, 3, 3)
        ``G_j``, 1/m: the kernel is ``det(G) P(|G r|)``.
    determinant : ndarray, shape (n,)
        ``det(G_j)``, 1/m³.
    reach : ndarray, shape (n,)
        Radius of a sphere holding the support ``|G r| < 2``, m.
    sparse : ndarray of bool, shape (n,)
        Particles with at most N_ε neighbours (spheres of k_n h).
    """

    centre: NDArray[np.float64]
    transform: NDArray[np.float64]
    determinant: NDArray[np.float64]
    reach: NDArray[np.float64]
    sparse: NDArray[np.bool_]


def isotropic_kernels(position: NDArray[np.float64], h: float) -> ParticleKernels:
    """Spheres of support 2h at the particles."""
    n = len(position)
    transform = np.broadcast_to(np.eye(3) / h, (n, 3, 3)).copy()
    return ParticleKernels(np.ascontiguousarray(position, dtype=np.float64), transform,
                           np.full(n, h**-3), np.full(n, 2.0 * h), np.zeros(n, dtype=bool))


NEIGHBOURHOOD = 4.0
"""The anisotropy's neighbourhood radius r_i in smoothing lengths h (twice the support)."""


def anisotropic_kernels(position: NDArray[np.float64], h: float, starts: NDArray[np.int64],
                        indices: NDArray[np.int64], *, stretch: float = 2.0,
                        sparse: int = 25, sparse_scale: float = 0.5,
                        smoothing: float = 0.0) -> ParticleKernels:
    """Yu & Turk's ellipsoids from neighbour lists complete to ``2h``.

    Parameters
    ----------
    position : ndarray, shape (n, 3)
    h : float
        Smoothing length, m (support 2h; the neighbourhood radius r_i =
        :data:`NEIGHBOURHOOD` h).
    starts, indices : ndarray
        CSR neighbour lists (both sides, no self) complete to r_i.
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
    mean, covariance = np.empty((n, 3)), np.empty((n, 3, 3))
    count = np.empty(n, dtype=np.int64)
    _kernels.weighted_moments(x, starts, indices, NEIGHBOURHOOD * h, mean, covariance, count)
    sigma, rotation = np.linalg.eigh(covariance)  # ascending eigenvalues, columns = axes
    sigma = np.maximum(sigma[:, ::-1], 0.0)
    rotation = rotation[:, :, ::-1]
    largest = np.maximum(sigma[:, :1], 1e-300)
    clamped = np.maximum(sigma, largest / stretch)
    full = count > sparse
    # Unit determinant (see above); a sparse neighbourhood's covariance may be all zero.
    clamped /= np.cbrt(np.prod(np.where(full[:, None], clamped, 1.0), axis=1))[:, None]
    axes = np.where(full[:, None], clamped, sparse_scale)
    # G = R Σ̃⁻¹ Rᵀ / h: an axis σ̃ long stretches the kernel by σ̃ along it (σ̃ = k_n for a
    # sparse sphere: it shrinks).
    transform = np.einsum("nab,nb,ncb->nac", rotation, 1.0 / axes, rotation) / h
    determinant = 1.0 / (np.prod(axes, axis=1) * h**3)
    reach = 2.0 * h * axes.max(axis=1)
    centre = (1.0 - smoothing) * x + smoothing * mean
    return ParticleKernels(np.ascontiguousarray(centre), np.ascontiguousarray(transform),
                           determinant, reach, ~full)
