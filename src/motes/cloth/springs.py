"""Spring networks from geometry: cloth grids (structural, shear, bend) and chains."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["ClothGrid", "chain_pairs", "cloth_grid", "mesh_springs"]


@dataclass(frozen=True)
class ClothGrid:
    """A rectangular sheet of particles and its springs.

    Attributes
    ----------
    position : ndarray, shape (nx·ny, 3)
        Node ``(i, j)`` is row ``i·ny + j``.
    structural, shear, bend : ndarray of int, shape (m, 2)
        Axis neighbours; both diagonals of every cell; nodes two apart along an axis
        (resisting folding, Provot 1995's "flexion" springs).
    """

    counts: tuple[int, int]
    position: NDArray[np.float64]
    structural: NDArray[np.int64]
    shear: NDArray[np.int64]
    bend: NDArray[np.int64]

    def index(self, i: int, j: int) -> int:
        """Row of node ``(i, j)``; negative indices count from the far edge."""
        nx, ny = self.counts
        return (i % nx) * ny + (j % ny)

    def dual_cells(self, spacing: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The sheet's dual cells: the width of the face each structural spring crosses,
        shape (s,), m, and each node's area, shape (nx·ny,), m².

        A node's cell reaches half-way to its neighbours, so edge and corner nodes own a
        half and a quarter cell, and an edge along the sheet's border crosses a face half
        as wide (what a porous sheet's water flows through: :mod:`motes.porous.sheet`).
        """
        nx, ny = self.counts
        share = [np.where((np.arange(c) == 0) | (np.arange(c) == c - 1), 0.5, 1.0)
                 for c in (nx, ny)]
        area = (spacing * spacing * np.outer(share[0], share[1])).ravel()
        across_i = np.broadcast_to(share[1], (nx - 1, ny)).ravel()  # springs (i, j)–(i+1, j)
        across_j = np.broadcast_to(share[0][:, None], (nx, ny - 1)).ravel()
        return spacing * np.concatenate([across_i, across_j]), area


def _pairs(index: NDArray[np.int64], di: int, dj: int) -> NDArray[np.int64]:
    nx, ny = index.shape
    a = index[max(0, -di): nx - max(0, di), max(0, -dj): ny - max(0, dj)]
    b = index[max(0, di): nx + min(0, di), max(0, dj): ny + min(0, dj)]
    return np.column_stack([a.ravel(), b.ravel()]).astype(np.int64)


def cloth_grid(counts: tuple[int, int], spacing: float, center: NDArray[np.float64],
               vertical: bool = False) -> ClothGrid:
    """A sheet of ``nx × ny`` nodes ``spacing`` apart, centred on ``center``.

    Horizontal sheets lie in the x–y plane; vertical ones in the x–z plane, row ``j = ny − 1``
    at the top.
    """
    nx, ny = counts
    index = np.arange(nx * ny).reshape(nx, ny)
    i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    u = (i.ravel() - (nx - 1) / 2.0) * spacing
    w = (j.ravel() - (ny - 1) / 2.0) * spacing
    position = np.zeros((nx * ny, 3))
    position[:, 0] = u
    position[:, 2 if vertical else 1] = w
    position += np.asarray(center, dtype=np.float64)
    structural = np.concatenate([_pairs(index, 1, 0), _pairs(index, 0, 1)])
    shear = np.concatenate([_pairs(index, 1, 1), _pairs(index, 1, -1)])
    bend = np.concatenate([_pairs(index, 2, 0), _pairs(index, 0, 2)])
    return ClothGrid(counts=(nx, ny), position=position, structural=structural, shear=shear,
                     bend=bend)


def chain_pairs(count: int) -> NDArray[np.int64]:
    """Links ``(k, k + 1)`` of a chain of ``count`` particles, shape (count − 1, 2)."""
    k = np.arange(count - 1, dtype=np.int64)
    return np.column_stack([k, k + 1])


def mesh_springs(triangles: NDArray[np.int64]) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Springs of a triangle mesh: its edges, and bend springs across each interior edge.

    A bend spring joins the two vertices opposite a shared edge, so folding the two
    triangles about that edge stretches it (the mesh form of the grid's bend springs).

    Parameters
    ----------
    triangles : ndarray of int, shape (f, 3)

    Returns
    -------
    edges, bends : ndarray of int, shapes (e, 2) and (b, 2)
    """
    triangles = np.asarray(triangles, dtype=np.int64)
    corners = [(0, 1, 2), (1, 2, 0), (2, 0, 1)]
    half = np.concatenate([triangles[:, [a, b]] for a, b, _ in corners])
    opposite = np.concatenate([triangles[:, c] for _, _, c in corners])
    key = np.sort(half, axis=1)
    order = np.lexsort((key[:, 1], key[:, 0]))
    key, opposite = key[order], opposite[order]
    edges, first, counts = np.unique(key, axis=0, return_index=True, return_counts=True)
    shared = first[counts == 2]
    bends = np.column_stack([opposite[shared], opposite[shared + 1]])
    bends = bends[bends[:, 0] != bends[:, 1]]
    return edges.astype(np.int64), bends.astype(np.int64)
