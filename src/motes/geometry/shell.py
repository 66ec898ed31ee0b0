"""The outer layers of a solid filled with a lattice: boundary samples that are frozen
fluid.

A fluid resting against a lattice of samples of the fluid's own spacing, each standing for
its cell's volume, reads its rest density there, as against more fluid — the way motes'
tank walls work (two lattice layers outside the tank). A solid sampled so (its lattice
cells whose centres lie inside it, the outer ``layers`` of them) presents the same wall:
no sample-density artefacts at faces or corners (Akinci et al. 2012's volumes for a
single surface layer overestimate what it replaces by ~50 %, so fluid rests off the
face and a body displaces more water than its volume), and no hollow inside for fluid to
leak into. Its surface is the cells' boundary: exact for a box of whole cells, a staircase
within half a cell of a curved surface otherwise.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["lattice_shell"]


def lattice_shell(inside: Callable[[NDArray[np.float64]], NDArray[np.bool_]],
                  lower: ArrayLike, upper: ArrayLike, spacing: float, layers: int
                  ) -> tuple[NDArray[np.float64], float]:
    """The cell centres inside a solid within ``layers`` cells of its outside, and the
    cells' volume.

    Parameters
    ----------
    inside : callable
        Which points (n, d) lie inside the solid.
    lower, upper : array_like, shape (d,)
        A box holding the solid, m; split into whole cells of about ``spacing`` on each
        axis (their edges fit the box exactly: a box-shaped solid is whole cells).
    spacing : float
        m.
    layers : int
        How many cells deep the shell is.

    Returns
    -------
    points : ndarray, shape (m, d)
    volume : float
        Each cell's volume, m^d.
    """
    if not spacing > 0 or layers < 1:
        raise ValueError(f"a lattice shell needs spacing > 0 and layers ≥ 1, got {spacing}, "
                         f"{layers}")
    low, high = np.asarray(lower, dtype=np.float64), np.asarray(upper, dtype=np.float64)
    counts = np.maximum(1, np.round((high - low) / spacing)).astype(int)
    steps = (high - low) / counts
    axes = [lo + (np.arange(n) + 0.5) * h for lo, n, h in zip(low, counts, steps, strict=True)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)
    solid = inside(grid.reshape(-1, len(counts))).reshape(grid.shape[:-1])
    if not solid.any():
        raise ValueError(f"the solid holds no lattice cell of spacing {spacing}")
    # Eroded: every cell within `layers` along each axis is inside too (outside the box
    # counts as outside); the shell is what erosion removes.
    padded = np.pad(solid, layers, constant_values=False)
    eroded = padded.copy()
    for axis in range(solid.ndim):
        for shift in range(1, layers + 1):
            eroded &= np.roll(padded, shift, axis=axis) & np.roll(padded, -shift, axis=axis)
    core = eroded[tuple(slice(layers, -layers) for _ in range(solid.ndim))]
    shell = solid & ~core
    return np.asarray(grid[shell]), float(np.prod(steps))
