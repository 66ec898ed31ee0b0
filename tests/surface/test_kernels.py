"""Yu & Turk's kernels against direct NumPy: the moments gathered from the cell grid equal
the brute-force sums over all pairs, and the Jacobi eigen-decomposition gives the same
ellipsoids as LAPACK's ``eigh`` (to round-off, 1e-9 relative)."""

from __future__ import annotations

import numpy as np

from motes.surface.kernels import NEIGHBOURHOOD, anisotropic_kernels, neighbourhoods

H = 0.02
MASS = 8e-3


def _cubic(q: np.ndarray) -> np.ndarray:
    return np.where(q < 1, 1 - 1.5 * q**2 + 0.75 * q**3,
                    np.where(q < 2, 0.25 * np.clip(2 - q, 0, None) ** 3, 0.0)) / np.pi


def _points() -> np.ndarray:
    # A jittered slab (flat ellipsoids inside, sparse ones at its rim) and a few lone drops.
    rng = np.random.default_rng(4)
    grid = np.stack(np.meshgrid(*(np.arange(k) * H for k in (12, 12, 3)), indexing="ij"), -1)
    slab = grid.reshape(-1, 3) + rng.normal(0.0, 0.1 * H, (12 * 12 * 3, 3))
    return np.vstack([slab, rng.uniform(-0.3, -0.2, (5, 3))])


def test_moments_from_the_cell_grid_equal_the_sums_over_all_pairs():
    x = _points()
    radius = NEIGHBOURHOOD * H
    around = neighbourhoods(x, H, MASS, radius)
    d = x[None, :, :] - x[:, None, :]  # d[i, j] = x_j − x_i
    r = np.linalg.norm(d, axis=2)
    density = MASS / H**3 * _cubic(r / H).sum(axis=1)
    w = np.where(r < radius, 1 - (r / radius) ** 3, 0.0)
    mean = x + np.einsum("ij,ija->ia", w, d) / w.sum(axis=1)[:, None]
    offset = x[None, :, :] - mean[:, None, :]
    covariance = np.einsum("ij,ija,ijb->iab", w, offset, offset) / w.sum(axis=1)[:, None, None]
    np.testing.assert_allclose(around.density, density, rtol=1e-12)
    np.testing.assert_allclose(around.mean, mean, rtol=0, atol=1e-15)
    np.testing.assert_allclose(around.covariance, covariance, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(around.count, (r < radius).sum(axis=1) - 1)


def test_jacobi_ellipsoids_equal_those_from_lapack():
    x = _points()
    around = neighbourhoods(x, H, MASS, NEIGHBOURHOOD * H)
    kernels = anisotropic_kernels(x, H, around)
    sigma, rotation = np.linalg.eigh(around.covariance)
    sigma = np.maximum(sigma, 0.0)
    axes = np.maximum(sigma, sigma.max(axis=1, keepdims=True) / 2.0)  # k_r = 2
    axes = np.where(kernels.sparse[:, None], 0.5,  # k_n = 0.5; a lone drop's C is zero
                    axes / np.cbrt(np.maximum(axes.prod(axis=1), 1e-300))[:, None])
    quadric = np.einsum("nab,nb,ncb->nac", rotation, axes**-2.0, rotation) / H**2
    assert kernels.sparse[-5:].all() and not kernels.sparse[:100].any()
    np.testing.assert_allclose(kernels.quadric, quadric, rtol=1e-9,
                               atol=1e-9 * np.abs(quadric).max())
    np.testing.assert_allclose(kernels.determinant, 1 / (axes.prod(axis=1) * H**3), rtol=1e-9)
    extent = 2 * H * np.sqrt(np.einsum("nab,nb->na", rotation**2, axes**2))
    np.testing.assert_allclose(kernels.extent, extent, rtol=1e-9)
