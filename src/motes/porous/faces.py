"""The faces of a porous lattice: neighbours across them, which open faces seep, where drops
leave, and how the drops on a bottom face run together.

Face column k of a sample is axis ``k // 2``, on its negative side for even k and its
positive side for odd k: (−x, +x, −y, +y[, −z, +z]); its outward normal in the body's rest
frame is ``±e_(k // 2)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["SeepageFaces", "coalesce_drops", "face_normals", "lattice_faces", "seepage_faces"]


def face_normals(dim: int) -> NDArray[np.float64]:
    """Outward unit normals of the face columns (−x, +x, −y, +y[, −z, +z]), (2·dim, dim)."""
    normals = np.zeros((2 * dim, dim))
    for k in range(2 * dim):
        normals[k, k // 2] = 1.0 if k % 2 else -1.0
    return normals


def lattice_faces(position: NDArray[np.float64], spacing: float) -> NDArray[np.int64]:
    """Face neighbours of lattice samples, shape (n, 2·dim): (−x, +x, −y, +y[, −z, +z]).

    −1 where a face has no neighbour (the body's surface).
    """
    n, dim = position.shape
    cells = np.rint((position - position.min(axis=0)) / spacing).astype(np.int64)
    shape = cells.max(axis=0) + 3  # one empty cell of padding on every side
    index = np.full(tuple(shape), -1, dtype=np.int64)
    padded = cells + 1
    index[tuple(padded.T)] = np.arange(n)
    if np.count_nonzero(index >= 0) != n:
        raise ValueError("porous samples must lie on distinct lattice cells of the spacing")
    faces = np.empty((n, 2 * dim), dtype=np.int64)
    for axis in range(dim):
        for side, step in enumerate((-1, 1)):
            neighbour = padded.copy()
            neighbour[:, axis] += step
            faces[:, 2 * axis + side] = index[tuple(neighbour.T)]
    return faces


@dataclass(frozen=True)
class SeepageFaces:
    """The open faces a saturated sample loses water through (all but those facing up).

    Attributes
    ----------
    count : ndarray of int, shape (n,)
        Open faces that seep: bottom and side faces (every open face without gravity).
    downhill : ndarray, shape (n,)
        ``Σ n_k·ĝ`` over them: how much of gravity's head drives the seepage (1 for a
        bottom face of a lattice aligned with gravity, 0 for side faces alone).
    bottom : ndarray of bool, shape (n,)
        Samples with an open face along gravity (whose drops gather and fall below them).
    outlet : ndarray, shape (n, dim)
        Unit direction in the rest frame in which a sample's drop leaves: along gravity
        for a bottom sample, else out of its open side faces.
    lateral : list of int
        Face columns across gravity (along a bottom face).
    mask : ndarray of bool, shape (n, 2·dim)
        Which of each sample's faces seep.
    """

    count: NDArray[np.int64]
    downhill: NDArray[np.float64]
    bottom: NDArray[np.bool_]
    outlet: NDArray[np.float64]
    lateral: list[int]
    mask: NDArray[np.bool_]


def seepage_faces(faces: NDArray[np.int64], gravity: NDArray[np.float64], *,
                  sides: bool = True) -> SeepageFaces:
    """Which open faces of ``faces`` (n, 2·dim) seep under ``gravity`` (dim,), m/s².

    A face whose outward normal points against gravity (a top face) holds its water; the
    others seep — a bottom face driven by the head of the buffered water and gravity,
    a side face by the head alone (:meth:`motes.porous.PorousBody.transport`); with
    ``sides`` False only faces with a component along gravity do.
    """
    columns = faces.shape[1]
    dim = columns // 2
    g = np.asarray(gravity, dtype=np.float64)
    down = g / np.linalg.norm(g) if np.any(g) else np.zeros(dim)
    normals = face_normals(dim)
    along = normals @ down  # (2·dim,): n_k·ĝ
    open_ = faces < 0
    seeping = open_ & ((along >= -1e-12) if sides else (along > 1e-12))[None, :]
    downhill = seeping.astype(np.float64) @ np.maximum(along, 0.0)
    bottom = downhill > 0
    side = seeping & (np.abs(along) <= 1e-12)[None, :]
    outlet = side.astype(np.float64) @ normals
    length = np.linalg.norm(outlet, axis=1)
    # Opposite open faces cancel (a slab one sample thick): take the first of them.
    lone = (length == 0) & side.any(axis=1)
    outlet[lone] = normals[np.argmax(side[lone], axis=1)]
    length[lone] = 1.0
    outlet = np.where(length[:, None] > 0, outlet / np.where(length > 0, length, 1.0)[:, None],
                      0.0)
    outlet[bottom] = down
    axis = int(np.argmax(np.abs(g))) if np.any(g) else -1
    return SeepageFaces(count=seeping.sum(axis=1).astype(np.int64), downhill=downhill,
                        bottom=bottom, outlet=outlet,
                        lateral=[k for k in range(columns) if k // 2 != axis], mask=seeping)


def coalesce_drops(drip: NDArray[np.float64], faces: NDArray[np.int64],
                   seepage: SeepageFaces) -> NDArray[np.float64]:
    """Water on a bottom face run into the biggest drop beside it, (n,), kg.

    Each bottom sample hands its drop to the face neighbour along the face (also a bottom
    sample) whose drop is larger, so that drops gather at a few points and fall one by
    one instead of as a curtain from the whole face.
    """
    bottom = seepage.bottom
    if not bottom.any():
        return drip
    index = np.arange(len(drip))
    target = index.copy()
    for k in seepage.lateral:
        neighbour = faces[:, k]
        valid = (neighbour >= 0) & bottom
        valid[valid] &= bottom[neighbour[valid]]
        candidate = np.where(valid, neighbour, index)
        bigger = drip[candidate] > drip[target]
        target = np.where(bigger, candidate, target)
    moving = bottom & (target != index)
    if not moving.any():
        return drip
    gathered = np.where(moving, 0.0, drip)
    np.add.at(gathered, target[moving], drip[moving])
    return gathered
