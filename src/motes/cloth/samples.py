"""Points spread over a cloth, carried by its nodes: what a fluid sees of the cloth.

A cloth grid's cells are quads of four nodes; a point at ``(u, w) ∈ [0, 1]²`` in a cell
is the bilinear blend ``x = Σ_k N_k(u, w) x_k`` of its corners, and a force ``f`` on it
goes to the corners as ``N_k f`` — so the points move with the cloth, the cloth feels
exactly the forces on them (their sum and moments about any point are kept), and the
blend is the transpose of the spread (Akinci et al. 2012's boundary samples on a
deforming solid; the barycentric weights of Patkar & Chaudhuri's cloth particles).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["SheetSamples", "grid_samples"]


@dataclass(frozen=True)
class SheetSamples:
    """Points carried by a sheet's nodes.

    Attributes
    ----------
    nodes : ndarray of int, shape (s, 4)
        The nodes carrying each point.
    weights : ndarray, shape (s, 4)
        Their weights, each row summing to 1.
    area : ndarray, shape (s,)
        The patch of the sheet each point stands for, at rest, m².
    """

    nodes: NDArray[np.int64]
    weights: NDArray[np.float64]
    area: NDArray[np.float64]

    def __len__(self) -> int:
        return int(self.nodes.shape[0])

    def blend(self, values: NDArray[np.float64]) -> NDArray[np.float64]:
        """The points' values from the nodes' (n, d) — positions or velocities, (s, d)."""
        return np.asarray(np.einsum("sk,skd->sd", self.weights, values[self.nodes]))

    def normals(self, position: NDArray[np.float64]) -> NDArray[np.float64]:
        """Unit normals of the points' cells from the nodes' ``position`` (n, 3): the cross
        product of the quad's two mid-lines, (s, 3)."""
        x = position[self.nodes]
        normal = np.cross(x[:, 1] - x[:, 0] + x[:, 2] - x[:, 3],
                          x[:, 3] - x[:, 0] + x[:, 2] - x[:, 1])
        length = np.linalg.norm(normal, axis=1, keepdims=True)
        return np.asarray(normal / np.maximum(length, 1e-300))

    def spread(self, values: NDArray[np.float64], count: int) -> NDArray[np.float64]:
        """The nodes' share of the points' values (s, d) — forces, (count, d)."""
        share = self.weights[:, :, None] * values[:, None, :]
        out = np.empty((count, values.shape[1]))
        flat = self.nodes.ravel()
        for axis in range(values.shape[1]):  # bincount sums in a fixed order
            out[:, axis] = np.bincount(flat, weights=share[:, :, axis].ravel(),
                                       minlength=count)
        return out


def grid_samples(counts: tuple[int, int], spacing: float, per_cell: int) -> SheetSamples:
    """``per_cell × per_cell`` points in every cell of an ``nx × ny`` cloth grid of node
    ``spacing`` (m), at the cell coordinates ``(a + ½)/m``, so the points lie ``spacing /
    m`` apart across the whole sheet, each standing for ``(spacing / m)²`` of it (node
    ``(i, j)`` is row ``i·ny + j``, as :func:`motes.cloth.cloth_grid`).
    """
    nx, ny = counts
    m = int(per_cell)
    if m < 1 or nx < 2 or ny < 2:
        raise ValueError("a sheet needs 2 × 2 nodes or more and one point per cell or more")
    i, j = np.meshgrid(np.arange(nx - 1), np.arange(ny - 1), indexing="ij")
    corner = (i * ny + j).ravel()
    nodes = np.column_stack([corner, corner + ny, corner + ny + 1, corner + 1])
    along = (np.arange(m) + 0.5) / m
    u, w = (np.ravel(c) for c in np.meshgrid(along, along, indexing="ij"))
    weights = np.column_stack([(1 - u) * (1 - w), u * (1 - w), u * w, (1 - u) * w])
    cells, points = len(corner), len(u)
    return SheetSamples(nodes=np.repeat(nodes, points, axis=0).astype(np.int64),
                        weights=np.tile(weights, (cells, 1)),
                        area=np.full(cells * points, (spacing / m) ** 2))
