"""A tank drawn as surfaces: a tiled floor and the walls behind what it holds.

Only the inner faces the eye looks at from inside are drawn (the floor, and each wall
whose inside faces the camera); the near walls are left out, as in a cutaway, so the
water stays in view. The floor's tiles make refraction and depth readable.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from motes.render.meshes import MeshLayer

__all__ = ["tank_layer"]

FLOOR = ((0.62, 0.60, 0.56), (0.48, 0.47, 0.45))
"""The two tile colours of the floor (linear RGB)."""
WALL = (0.46, 0.49, 0.53)


def _quad(corner: NDArray[np.float64], u: NDArray[np.float64], v: NDArray[np.float64],
          cells: tuple[int, int], colors: tuple[tuple[float, float, float], ...]
          ) -> tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.float64]]:
    """A rectangle ``corner + s u + t v`` (s, t in [0, 1]) as cells × 2 triangles, each cell
    its own four vertices so that it can take a flat colour (alternating ``colors``)."""
    nu, nv = cells
    grid = np.meshgrid(np.arange(nu), np.arange(nv), indexing="ij")
    i, j = grid[0].ravel(), grid[1].ravel()
    corners = np.stack([np.stack([i, j], 1), np.stack([i + 1, j], 1),
                        np.stack([i + 1, j + 1], 1), np.stack([i, j + 1], 1)], axis=1)
    st = corners / np.array([nu, nv])
    vertices = (corner + st[..., :1] * u + st[..., 1:] * v).reshape(-1, 3)
    base = 4 * np.arange(len(i))[:, None]
    triangles = np.concatenate([base + np.array([0, 1, 2]), base + np.array([0, 2, 3])])
    palette = np.asarray(colors, dtype=np.float64)
    color = np.repeat(palette[(i + j) % len(palette)], 4, axis=0)
    return vertices, triangles.astype(np.int64), color


def tank_layer(bounds: NDArray[np.float64], eye: NDArray[np.float64], *,
               tile: float | None = None) -> MeshLayer:
    """The floor (z = bounds' lowest) and the walls seen from inside, as one opaque layer.

    Parameters
    ----------
    bounds : ndarray, shape (2, 3)
        Lower and upper corners of the tank, m.
    eye : ndarray, shape (3,)
        The camera's position: a wall is drawn where the eye is on its inner side.
    tile : float, optional
        Floor tile size, m (about a tenth of the floor's longer side by default).
    """
    lower, upper = np.asarray(bounds, dtype=np.float64)
    extent = upper - lower
    size = tile or float(max(extent[0], extent[1])) / 10.0
    pieces = []
    cells = (max(1, round(extent[0] / size)), max(1, round(extent[1] / size)))
    pieces.append(_quad(lower, np.array([extent[0], 0.0, 0.0]),
                        np.array([0.0, extent[1], 0.0]), cells, FLOOR))
    for axis in (0, 1):
        other = 1 - axis
        for side, plane in ((+1.0, lower[axis]), (-1.0, upper[axis])):
            # The wall at ``plane`` with its inside towards ``side``: drawn when the eye
            # is inside that half-space (it is then behind the contents).
            if side * (eye[axis] - plane) <= 0.0:
                continue
            corner = lower.copy()
            corner[axis] = plane
            u = np.zeros(3)
            u[other] = extent[other]
            pieces.append(_quad(corner, u, np.array([0.0, 0.0, extent[2]]), (1, 1), (WALL,)))
    starts = np.cumsum([0] + [len(p[0]) for p in pieces])
    return MeshLayer(np.concatenate([p[0] for p in pieces]),
                     np.concatenate([p[1] + s for p, s in zip(pieces, starts[:-1], strict=True)]),
                     colors=np.concatenate([p[2] for p in pieces]),
                     gloss=np.full(int(starts[-1]), 0.08), name="tank")
