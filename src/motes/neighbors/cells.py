"""Particles sorted into cubic cells, for kernels that gather from their cells directly.

A neighbour list stores every pair; a kernel that visits each pair once (a moment, a count)
does less work reading the particles from the cells around a point than writing and then
reading the list — at the 4h neighbourhood of Yu & Turk's kernels, ~225 pairs a particle,
the list costs five times the sums. :class:`CellGrid` is that sorted grid as plain data:
the particles of cell ``c`` are ``order[offsets[c]:offsets[c + 1]]`` (ascending index, so
sums over a cell run in a fixed order), at ``sorted_position[offsets[c]:offsets[c + 1]]``;
cells are numbered x-major, ``c = (i_x n_y + i_y) n_z + i_z``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from motes.neighbors import _kernels

__all__ = ["CellGrid"]


@dataclass(frozen=True)
class CellGrid:
    """Open (non-periodic) cubic cells over a set of points.

    Attributes
    ----------
    lower : ndarray, shape (d,)
        Corner of cell 0, m.
    size : float
        Side of a cell, m.
    cells : ndarray of int64, shape (d,)
        Cells per axis.
    offsets : ndarray of int64, shape (prod(cells) + 1,)
    order : ndarray of int64, shape (n,)
        Point indices, cell by cell.
    sorted_position : ndarray, shape (n, d)
        ``position[order]``: a cell's points are contiguous in memory.
    """

    lower: NDArray[np.float64]
    size: float
    cells: NDArray[np.int64]
    offsets: NDArray[np.int64]
    order: NDArray[np.int64]
    sorted_position: NDArray[np.float64]

    @classmethod
    def of(cls, position: NDArray[np.float64], size: float,
           max_cells_per_point: int = 8) -> CellGrid:
        """Sort ``position`` (n ≥ 1, d) into cells of side ``size`` (m) or, where the points
        are so spread out that there would be more than ``max_cells_per_point`` cells per
        point, of a multiple of it (a far-flung drop must not allocate a huge grid; kernels
        take their stencil's reach from the actual size)."""
        if not size > 0:
            raise ValueError(f"cell size must be > 0, got {size}")
        x = np.ascontiguousarray(position, dtype=np.float64)
        low, high = _kernels.bounds(x)
        cells = np.floor((high - low) / size).astype(np.int64) + 1
        while int(np.prod(cells)) > max(max_cells_per_point * len(x), 27):
            size *= 2.0
            cells = np.floor((high - low) / size).astype(np.int64) + 1
        dim = x.shape[1]
        _, offsets, order = _kernels.cell_sort(x, low, np.full(dim, size), cells,
                                               np.zeros(dim, dtype=np.bool_), np.ones(dim))
        return cls(low, float(size), cells, offsets, order, np.ascontiguousarray(x[order]))
