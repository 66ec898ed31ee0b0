"""Triangle meshes as generation shapes: OBJ and PLY loading, area-weighted surface samples."""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["TriangleMesh", "inside", "lattice_inside", "load_mesh"]


@dataclass(frozen=True)
class TriangleMesh:
    """Vertices (v, 3) and triangles (f, 3) of vertex indices."""

    vertices: NDArray[np.float64]
    triangles: NDArray[np.int64]

    def __post_init__(self) -> None:
        if self.triangles.size and (self.triangles.min() < 0
                                    or self.triangles.max() >= self.vertices.shape[0]):
            raise ValueError("mesh faces refer to vertices that do not exist")
        if self.areas().sum() <= 0:
            raise ValueError("mesh has no surface area")

    def placed(self, scale: float, offset: ArrayLike) -> TriangleMesh:
        """This mesh scaled about the origin by ``scale``, then moved by ``offset`` (3,), m."""
        return TriangleMesh(vertices=self.vertices * scale + np.asarray(offset, dtype=float),
                            triangles=self.triangles)

    def areas(self) -> NDArray[np.float64]:
        """Triangle areas, shape (f,)."""
        a, b, c = (self.vertices[self.triangles[:, k]] for k in range(3))
        return np.asarray(0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1))

    def normals(self) -> NDArray[np.float64]:
        """Unit face normals (right-hand rule), shape (f, 3)."""
        a, b, c = (self.vertices[self.triangles[:, k]] for k in range(3))
        n = np.cross(b - a, c - a)
        return np.asarray(n / np.linalg.norm(n, axis=1, keepdims=True))

    def sample(self, count: int, rng: np.random.Generator
               ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Points uniform by area on the surface and the normals there, each (count, 3).

        A triangle is picked with probability proportional to its area, then a point in it
        with barycentric coordinates ``(1 − √r₁, √r₁(1 − r₂), √r₁ r₂)`` (Turk 1990), which
        is uniform over the triangle.
        """
        areas = self.areas()
        cumulative = np.cumsum(areas) / areas.sum()
        faces = np.minimum(np.searchsorted(cumulative, rng.uniform(0.0, 1.0, count)),
                           len(areas) - 1)
        r1 = np.sqrt(rng.uniform(0.0, 1.0, count))
        r2 = rng.uniform(0.0, 1.0, count)
        a, b, c = (self.vertices[self.triangles[faces, k]] for k in range(3))
        points = (1 - r1)[:, None] * a + (r1 * (1 - r2))[:, None] * b + (r1 * r2)[:, None] * c
        return np.asarray(points), self.normals()[faces]


def inside(mesh: TriangleMesh, points: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Which points (n, 3) lie inside a closed mesh: an odd number of ray crossings."""
    from motes.geometry import _kernels as _mesh_kernels

    a, b, c = (np.ascontiguousarray(mesh.vertices[mesh.triangles[:, k]], dtype=np.float64)
               for k in range(3))
    points = np.ascontiguousarray(points, dtype=np.float64)
    return np.asarray(_mesh_kernels.crossings(points, a, b, c, _mesh_kernels._RAY) % 2 == 1)


MAX_LATTICE_CELLS = 50_000_000
"""Most lattice cells a mesh's bounding box may span when it is filled (a vertex far out,
or a mesh in millimetres read as metres, would ask for hundreds of GiB)."""


def lattice_inside(mesh: TriangleMesh, spacing: float) -> NDArray[np.float64]:
    """Centres of the lattice cells (side ``spacing``) inside a closed mesh, shape (n, 3).

    The lattice starts half a spacing in from the mesh's bounding box, as fluid blocks do,
    so a box-shaped mesh gives exactly the block's samples.
    """
    if not spacing > 0:
        raise ValueError(f"lattice spacing must be > 0, got {spacing}")
    low, high = mesh.vertices.min(axis=0), mesh.vertices.max(axis=0)
    cells = math.prod(max(1, math.ceil((hi - lo) / spacing)) for lo, hi in zip(low, high,
                                                                             strict=True))
    if cells > MAX_LATTICE_CELLS:
        size = " × ".join(f"{v:.3g}" for v in high - low)
        raise ValueError(f"a mesh of {size} m spans {cells:.3g} lattice cells of {spacing:g} m, "
                         f"more than {MAX_LATTICE_CELLS:,}; scale it down or coarsen the "
                         "spacing")
    axes = [np.arange(lo + 0.5 * spacing, hi, spacing) for lo, hi in zip(low, high, strict=True)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    return np.asarray(grid[inside(mesh, grid)])


def _fan(polygon: list[int]) -> list[list[int]]:
    return [[polygon[0], polygon[k], polygon[k + 1]] for k in range(1, len(polygon) - 1)]


def _load_obj(path: Path) -> TriangleMesh:
    vertices, triangles = [], []
    for number, line in enumerate(path.read_text(encoding="utf-8", errors="replace")
                                  .splitlines(), start=1):
        parts = line.split()
        if not parts:
            continue
        try:
            if parts[0] == "v":
                point = [float(x) for x in parts[1:4]]
                if len(point) != 3 or not all(math.isfinite(x) for x in point):
                    raise ValueError
                vertices.append(point)
            elif parts[0] == "f":
                # "f 1/2/3 4/5/6 ..." — vertex index first, 1-based, negative from the end.
                index = [int(p.split("/")[0]) for p in parts[1:]]
                index = [i - 1 if i > 0 else len(vertices) + i for i in index]
                triangles.extend(_fan(index))
        except ValueError:
            raise ValueError(f"{path}:{number}: cannot read {parts[0]!r} line") from None
    faces = np.array(triangles, dtype=np.int64).reshape(-1, 3)
    if len(faces) == 0:
        raise ValueError(f"{path}: no faces")
    if faces.min() < 0 or faces.max() >= len(vertices):
        raise ValueError(f"{path}: a face refers to a vertex it does not have (of "
                         f"{len(vertices)}); is the file cut short?")
    return TriangleMesh(np.array(vertices, dtype=np.float64).reshape(-1, 3), faces)


def _load_ply(path: Path) -> TriangleMesh:
    """ASCII or binary little-endian PLY with float x y z and a face index list."""
    data = path.read_bytes()
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        raise ValueError(f"{path}: not a PLY file")
    header = data[:end].decode("ascii", errors="replace").splitlines()
    body = data[data.index(b"\n", end) + 1 :]
    ascii_format = any(line.startswith("format ascii") for line in header)
    elements: list[tuple[str, int, list[list[str]]]] = []
    for line in header:
        words = line.split()
        if words[:1] == ["element"]:
            elements.append((words[1], int(words[2]), []))
        elif words[:1] == ["property"] and elements:
            elements[-1][2].append(words[1:])
    codes = {"char": "i1", "uchar": "u1", "int8": "i1", "uint8": "u1", "short": "i2",
             "ushort": "u2", "int16": "i2", "uint16": "u2", "int": "i4", "uint": "u4",
             "int32": "i4", "uint32": "u4", "float": "f4", "float32": "f4", "double": "f8",
             "float64": "f8"}
    vertices = np.zeros((0, 3))
    triangles: list[list[int]] = []
    if ascii_format:
        rows = iter(body.decode("ascii").split("\n"))
        points: list[list[float]] = []
        for name, count, props in elements:
            names = [p[-1] for p in props]
            for _ in range(count):
                values = next(rows).split()
                if name == "vertex":
                    points.append([float(values[names.index(a)]) for a in "xyz"])
                elif name == "face":
                    triangles.extend(_fan([int(v) for v in values[1 : 1 + int(values[0])]]))
        return TriangleMesh(np.array(points, dtype=np.float64).reshape(-1, 3),
                            np.array(triangles, dtype=np.int64).reshape(-1, 3))
    offset = 0
    for name, count, props in elements:
        if name == "face":
            size_code, index_code = codes[props[0][1]], codes[props[0][2]]
            for _ in range(count):
                k = int(np.frombuffer(body, "<" + size_code, 1, offset)[0])
                offset += np.dtype(size_code).itemsize
                index = np.frombuffer(body, "<" + index_code, k, offset)
                offset += k * np.dtype(index_code).itemsize
                triangles.extend(_fan([int(i) for i in index]))
            continue
        dtype = np.dtype([(p[-1], "<" + codes[p[0]]) for p in props])
        table = np.frombuffer(body, dtype, count, offset)
        offset += count * dtype.itemsize
        if name == "vertex":
            vertices = np.column_stack([table[a].astype(np.float64) for a in "xyz"])
    return TriangleMesh(vertices, np.array(triangles, dtype=np.int64).reshape(-1, 3))


def load_mesh(path: str | Path) -> TriangleMesh:
    """Read a triangle (or polygon, fan-triangulated) mesh from ``.obj`` or ``.ply``."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such mesh file")
    readers = {".obj": _load_obj, ".ply": _load_ply}
    reader = readers.get(path.suffix.lower())
    if reader is None:
        raise ValueError(f"{path}: meshes must be .obj or .ply")
    try:
        return reader(path)
    except (ValueError, IndexError, KeyError, TypeError, OverflowError, struct.error,
            UnicodeError) as error:
        # Whatever the bytes were, one message that names the file.
        message = str(error).strip("'\"")
        raise ValueError(message if str(path) in message
                         else f"{path}: not a readable mesh ({message})") from None
