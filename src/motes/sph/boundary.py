"""Boundary samples (Akinci et al. 2012) and fluid blocks: where the particles start.

Boundaries are static samples about one fluid spacing apart, one or more layers thick;
:func:`boundary_volumes` gives each its volume ``V_b = 1/Σ_k W_bk`` so that irregular
sampling (mesh corners, sphere poles) still presents a smooth wall to the fluid.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motes.forces.pair import three_columns
from motes.neighbors.grid import NeighborSearch
from motes.sph import _kernels
from motes.sph.kernels import KERNELS

__all__ = ["boundary_volumes", "container_samples", "fluid_block"]


def _lattice(lower: NDArray[np.float64], upper: NDArray[np.float64], spacing: float
             ) -> NDArray[np.float64]:
    axes = [np.arange(lo + 0.5 * spacing, hi - 1e-9 * spacing, spacing)
            for lo, hi in zip(lower, upper, strict=True)]
    return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, len(axes))


def fluid_block(lower: ArrayLike, upper: ArrayLike, spacing: float) -> NDArray[np.float64]:
    """Particle centres on a square lattice filling the box ``lower``–``upper``, shape (n, d).

    Centres sit half a spacing in from every face, so a block against a wall starts at
    the wall's rest distance and the block's volume is exactly ``n · spacing^d``.
    """
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    if lower.shape != upper.shape or np.any(upper - lower < spacing):
        raise ValueError(f"fluid block {lower.tolist()}–{upper.tolist()} is thinner than one "
                         f"spacing ({spacing})")
    return _lattice(lower, upper, spacing)


def container_samples(lower: ArrayLike, upper: ArrayLike, spacing: float, layers: int = 2,
                      open_top: bool = True) -> NDArray[np.float64]:
    """Samples of the walls of a box container whose inside is ``lower``–``upper``.

    ``layers`` rows ``spacing`` apart just outside the walls (the top, along the last axis,
    left open when ``open_top``), shape (m, d).
    """
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    pad = layers * spacing
    grid = _lattice(lower - pad, upper + pad, spacing)
    inside = np.all((grid > lower) & (grid < upper), axis=1)
    above = grid[:, -1] > upper[-1] if open_top else np.zeros(len(grid), bool)
    return np.asarray(grid[~inside & ~above])


def boundary_volumes(samples: NDArray[np.float64], support: float, dim: int
                     ) -> NDArray[np.float64]:
    """Akinci et al. 2012's ``V_b = 1 / Σ_k W(x_b − x_k)`` (k over all samples, b included).

    Uses the cubic spline of support ``support``; shape (m,), units m^d.
    """
    count = len(samples)
    if count == 0:
        return np.zeros(0)
    position = three_columns(np.asarray(samples, dtype=np.float64))
    lists = NeighborSearch().build(position[:, :dim], support)
    number_density = np.empty(count)
    # Unit masses and no boundary: the kernel sum is Σ_k W_bk.
    sigma = KERNELS["cubic"].normalisation[dim] / support**dim
    gradients = np.empty((lists.indices.shape[0], 3))  # not needed here
    _kernels.densities_and_gradients(position, np.ones(count), np.zeros(0), count,
                                     lists.starts, lists.indices, support, sigma, 1.0,
                                     number_density, gradients)
    return 1.0 / number_density
