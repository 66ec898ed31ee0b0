"""The geometry of a deformable porous lattice: its springs, its cells and how much each
sample's volume has changed.

A soft porous body's samples are the nodes of a lattice of spacing d. The cells are the
lattice cubes (squares in 2-D) whose 2^dim corners are all samples; a sample's **volume
ratio** is ``J_i = Σ_c V_c / Σ_c V_c⁰`` over the cells it is a corner of (current over
rest volume), so a uniform compression to a fraction f of the volume gives J = f at
every sample, and a sample of no cell keeps J = 1.
"""

from __future__ import annotations

from itertools import product

import numpy as np
from numpy.typing import NDArray

__all__ = ["cell_volumes", "lattice_cells", "lattice_springs", "volume_ratio"]

# A cube's corners in binary order (bit k: +1 along axis k), split into six tetrahedra
# about its main diagonal 0–7: each is (0, a, b, 7) with a, b consecutive corners on a path
# 0 → a → b → 7 that raises one axis at a time (positive volume for an undistorted cube).
_CUBE_TETRAHEDRA = np.array([[0, 1, 3, 7], [0, 3, 2, 7], [0, 2, 6, 7],
                             [0, 6, 4, 7], [0, 4, 5, 7], [0, 5, 1, 7]], dtype=np.int64)
# A square's corners in binary order, walked round: 0, 1, 3, 2.
_SQUARE_LOOP = np.array([0, 1, 3, 2], dtype=np.int64)


def _index_grid(position: NDArray[np.float64], spacing: float
                ) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Each sample's lattice cell, and a padded grid of sample indices (−1: none)."""
    cells = np.rint((position - position.min(axis=0)) / spacing).astype(np.int64) + 1
    grid = np.full(tuple(cells.max(axis=0) + 2), -1, dtype=np.int64)
    grid[tuple(cells.T)] = np.arange(len(position))
    if np.count_nonzero(grid >= 0) != len(position):
        raise ValueError("lattice samples must lie on distinct cells of the spacing")
    return cells, grid


def lattice_springs(position: NDArray[np.float64], spacing: float) -> NDArray[np.int64]:
    """Springs between lattice samples: axis neighbours and every cell diagonal (face
    diagonals, and in 3-D body diagonals, which keep a squeezed cube from folding),
    shape (m, 2).

    Parameters
    ----------
    position : ndarray, shape (n, dim)
        Samples on a lattice of the spacing (a box, or the cells inside a mesh), m.
    spacing : float
        d, m.
    """
    cells, grid = _index_grid(position, spacing)
    dim = position.shape[1]
    pairs = []
    for offset in product((-1, 0, 1), repeat=dim):
        squared = sum(o * o for o in offset)
        # Each undirected offset once: its first non-zero component positive.
        if squared == 0 or next(o for o in offset if o != 0) < 0:
            continue
        other = grid[tuple((cells + np.array(offset)).T)]
        found = other >= 0
        pairs.append(np.column_stack([np.flatnonzero(found), other[found]]))
    return np.concatenate(pairs).astype(np.int64)


def lattice_cells(position: NDArray[np.float64], spacing: float) -> NDArray[np.int64]:
    """The lattice's full cells: their 2^dim corner samples in binary order, (c, 2^dim).

    Corner k of a cell is its lowest corner moved one spacing along each axis whose bit
    is set in k (bit 0: x).
    """
    cells, grid = _index_grid(position, spacing)
    dim = position.shape[1]
    corners = np.stack([grid[tuple((cells + np.array([(k >> a) & 1 for a in range(dim)])).T)]
                        for k in range(2**dim)], axis=1)
    return np.asarray(corners[np.all(corners >= 0, axis=1)], dtype=np.int64)


def cell_volumes(position: NDArray[np.float64], cells: NDArray[np.int64]
                 ) -> NDArray[np.float64]:
    """Volumes of the cells at ``position``, (c,), m³ (areas in 2-D, m²).

    2-D: the shoelace area of the quadrilateral. 3-D: the sum of the six tetrahedra about
    the cell's main diagonal (exact for any hexahedron whose faces stay planar, and a
    consistent measure when they warp).
    """
    if position.shape[1] == 2:
        loop = position[cells[:, _SQUARE_LOOP]]  # (c, 4, 2)
        x, y = loop[..., 0], loop[..., 1]
        return np.asarray(0.5 * np.sum(x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y,
                                       axis=1))
    corner = position[cells]  # (c, 8, 3)
    tets = corner[:, _CUBE_TETRAHEDRA]  # (c, 6, 4, 3)
    edges = tets[:, :, 1:] - tets[:, :, :1]
    return np.asarray(np.linalg.det(edges).sum(axis=1) / 6.0)


def volume_ratio(volume: NDArray[np.float64], cells: NDArray[np.int64],
                 rest_volume: NDArray[np.float64], n: int) -> NDArray[np.float64]:
    """Each of ``n`` samples' ``J_i``: current over rest volume of the cells it is a
    corner of (``volume`` and ``rest_volume`` per cell, from :func:`cell_volumes`),
    shape (n,) (1 for a sample of no cell)."""
    now, rest = np.zeros(n), np.zeros(n)
    corners = cells.ravel()
    np.add.at(now, corners, np.repeat(volume, cells.shape[1]))
    np.add.at(rest, corners, np.repeat(rest_volume, cells.shape[1]))
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.asarray(np.where(rest > 0, now / np.where(rest > 0, rest, 1.0), 1.0))
