"""A fluid surface as a triangle mesh: a canonical order, its volume and its topology.

A mesh is plain data (vertices, triangles, per-vertex attributes). :meth:`SurfaceMesh.
canonical` sorts it into an order that depends only on the geometry, so two runs — or a run
and its resume — write byte-identical files; :meth:`SurfaceMesh.volume` is the divergence
theorem's signed volume; :meth:`SurfaceMesh.edge_report` says whether it is closed and
manifold (every edge in exactly two triangles, used once each way).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

__all__ = ["SurfaceMesh"]


@dataclass(frozen=True)
class SurfaceMesh:
    """Triangles over vertices, outward-facing (counter-clockwise seen from outside).

    Attributes
    ----------
    vertices : ndarray, shape (m, 3)
        m.
    triangles : ndarray of int64, shape (k, 3)
    attributes : dict of str to ndarray, shape (m,) or (m, 3)
        Per-vertex values (e.g. ``velocity``, m/s).
    """

    vertices: NDArray[np.float64]
    triangles: NDArray[np.int64]
    attributes: dict[str, NDArray[np.float64]] = field(default_factory=dict)

    @classmethod
    def empty(cls) -> SurfaceMesh:
        return cls(np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64))

    def canonical(self) -> SurfaceMesh:
        """The same mesh in an order fixed by its geometry alone.

        Vertices sorted by (x, y, z); each triangle rotated (orientation kept) to start at
        its smallest vertex index; triangles sorted by their indices.
        """
        if len(self.vertices) == 0:
            return self
        order = np.lexsort(self.vertices.T[::-1])
        rank = np.empty(len(order), dtype=np.int64)
        rank[order] = np.arange(len(order))
        tri = rank[self.triangles]
        first = np.argmin(tri, axis=1)
        rows = np.arange(len(tri))[:, None]
        tri = tri[rows, (first[:, None] + np.arange(3)) % 3]
        tri = tri[np.lexsort(tri.T[::-1])]
        return SurfaceMesh(self.vertices[order], tri,
                           {name: value[order] for name, value in self.attributes.items()})

    def volume(self) -> float:
        """``Σ (a · (b × c)) / 6`` over the triangles: the enclosed volume if closed, m³."""
        a, b, c = (self.vertices[self.triangles[:, k]] for k in range(3))
        return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)

    def area(self) -> float:
        """Total triangle area, m²."""
        a, b, c = (self.vertices[self.triangles[:, k]] for k in range(3))
        return float(0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1).sum())

    def edge_report(self) -> dict[str, int]:
        """Counts of directed edges: ``boundary`` (no twin), ``non_manifold`` (an undirected
        edge in more than two triangles, or the same direction twice); closed and manifold
        when both are 0. Also ``euler`` = V − E + F over the used vertices."""
        edges = np.concatenate([self.triangles[:, [0, 1]], self.triangles[:, [1, 2]],
                                self.triangles[:, [2, 0]]])
        undirected = np.sort(edges, axis=1)
        keys, counts = np.unique(undirected, axis=0, return_counts=True)
        _, directed_counts = np.unique(edges, axis=0, return_counts=True)
        used = np.unique(self.triangles)
        return {"boundary": int(np.count_nonzero(counts == 1)),
                "non_manifold": int(np.count_nonzero(counts > 2)
                                    + np.count_nonzero(directed_counts > 1)),
                "euler": int(len(used) - len(keys) + len(self.triangles))}

    def components(self) -> int:
        """Connected pieces (triangles sharing a vertex)."""
        if len(self.triangles) == 0:
            return 0
        parent = np.arange(len(self.vertices))

        def find(i: int) -> int:
            while parent[i] != i:
                parent[i] = parent[parent[i]]
                i = int(parent[i])
            return i

        for a, b, c in self.triangles:
            ra, rb, rc = find(int(a)), find(int(b)), find(int(c))
            parent[rb] = ra
            parent[find(rc)] = ra
        return len({find(int(v)) for v in np.unique(self.triangles)})

    def write_ply(self, path: Path) -> None:
        """Binary little-endian PLY: float32 positions (and attributes), int32 faces."""
        columns = [("x", self.vertices[:, 0]), ("y", self.vertices[:, 1]),
                   ("z", self.vertices[:, 2])]
        for name, value in self.attributes.items():
            if value.ndim == 1:
                columns.append((name, value))
            else:
                columns += [(f"{name}_{axis}", value[:, k]) for k, axis in enumerate("xyz")]
        header = ["ply", "format binary_little_endian 1.0", "comment motes fluid surface",
                  f"element vertex {len(self.vertices)}",
                  *(f"property float {name}" for name, _ in columns),
                  f"element face {len(self.triangles)}",
                  "property list uchar int vertex_indices", "end_header", ""]
        vertex = np.empty(len(self.vertices), dtype=[(name, "<f4") for name, _ in columns])
        for name, value in columns:
            vertex[name] = value
        face = np.empty(len(self.triangles), dtype=[("n", "u1"), ("v", "<i4", (3,))])
        face["n"], face["v"] = 3, self.triangles
        path.write_bytes("\n".join(header).encode() + vertex.tobytes() + face.tobytes())
