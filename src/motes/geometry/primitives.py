"""Closed, outward-oriented triangle meshes of simple solids, centred on the origin: what a
box, a ball or a cylinder looks like when drawn or exported."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from motes.geometry.mesh import TriangleMesh

__all__ = ["box_mesh", "cylinder_mesh", "sphere_mesh"]


def box_mesh(size: NDArray[np.float64] | tuple[float, ...]) -> TriangleMesh:
    """A box of edge lengths ``size`` (3,), m: 8 corners, 12 triangles."""
    half = 0.5 * np.asarray(size, dtype=np.float64)
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)],
                       dtype=np.float64) * half
    # Corner index = 4 (x > 0) + 2 (y > 0) + (z > 0); each face counter-clockwise seen
    # from outside.
    faces = [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4],
             [1, 5, 7, 3]]
    triangles = [[f[0], f[1], f[2]] for f in faces] + [[f[0], f[2], f[3]] for f in faces]
    return TriangleMesh(vertices=corners, triangles=np.array(triangles, dtype=np.int64))


def sphere_mesh(radius: float, rings: int = 24, segments: int = 48) -> TriangleMesh:
    """A UV sphere of ``radius`` (m): ``rings`` bands from pole to pole."""
    theta = np.pi * np.arange(1, rings) / rings
    phi = 2.0 * np.pi * np.arange(segments) / segments
    ring = np.stack([np.outer(np.sin(theta), np.cos(phi)), np.outer(np.sin(theta), np.sin(phi)),
                     np.repeat(np.cos(theta)[:, None], segments, axis=1)], axis=-1)
    vertices = np.concatenate([[[0.0, 0.0, 1.0]], ring.reshape(-1, 3), [[0.0, 0.0, -1.0]]])
    return TriangleMesh(vertices=radius * vertices,
                        triangles=_banded(rings - 1, segments, caps=True))


def cylinder_mesh(radius: float, height: float, segments: int = 48) -> TriangleMesh:
    """A solid cylinder along z of ``radius`` and ``height`` (m), with flat caps."""
    phi = 2.0 * np.pi * np.arange(segments) / segments
    rim = np.column_stack([radius * np.cos(phi), radius * np.sin(phi)])
    top = np.column_stack([rim, np.full(segments, 0.5 * height)])
    bottom = np.column_stack([rim, np.full(segments, -0.5 * height)])
    vertices = np.concatenate([[[0.0, 0.0, 0.5 * height]], top, bottom,
                               [[0.0, 0.0, -0.5 * height]]])
    return TriangleMesh(vertices=vertices, triangles=_banded(2, segments, caps=True))


def _banded(bands: int, segments: int, *, caps: bool) -> NDArray[np.int64]:
    """Triangles of ``bands`` rings of ``segments`` vertices (rows 1.., top to bottom),
    joined ring to ring, with a fan to vertex 0 above and to the last vertex below."""
    j = np.arange(segments)
    k = (j + 1) % segments
    triangles = []
    for b in range(bands - 1):
        upper, lower = 1 + b * segments, 1 + (b + 1) * segments
        triangles += [np.column_stack([upper + j, lower + j, lower + k]),
                      np.column_stack([upper + j, lower + k, upper + k])]
    if caps:
        last = 1 + bands * segments
        triangles += [np.column_stack([np.zeros(segments, dtype=np.int64), 1 + j, 1 + k]),
                      np.column_stack([np.full(segments, last),
                                       1 + (bands - 1) * segments + k,
                                       1 + (bands - 1) * segments + j])]
    return np.concatenate(triangles).astype(np.int64)
