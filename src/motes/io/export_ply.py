"""Binary PLY point clouds, one file per frame (Blender, Houdini, MeshLab read them)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from motes.io.runfile import FrameData

__all__ = ["write_ply"]


def _points3(position: np.ndarray) -> np.ndarray:
    points = np.zeros((position.shape[0], 3))
    points[:, : position.shape[1]] = position
    return points


def write_ply(path: Path, frame: FrameData) -> None:
    """Write one frame: x y z, vx vy vz, id, mass, radius, red green blue, and other scalars.

    PLY has no 64-bit integer type, so ids are stored as ``uint32`` (refused above 2³²−1).
    """
    arrays = frame.arrays
    n = arrays["position"].shape[0]
    ids = arrays["id"]
    if n and int(ids.max()) >= 2**32:
        raise ValueError("particle ids above 2^32-1 do not fit PLY's uint32")
    columns: list[tuple[str, str, np.ndarray]] = []
    for axis, values in zip("xyz", _points3(arrays["position"]).T, strict=True):
        columns.append((axis, "double", values))
    for axis, values in zip(("vx", "vy", "vz"), _points3(arrays["velocity"]).T, strict=True):
        columns.append((axis, "double", values))
    columns.append(("id", "uint", ids.astype("<u4")))
    if "color" in arrays:
        rgb = np.clip(np.round(arrays["color"] * 255.0), 0, 255).astype(np.uint8)
        columns += [("red", "uchar", rgb[:, 0]), ("green", "uchar", rgb[:, 1]),
                    ("blue", "uchar", rgb[:, 2])]
    for name, values in arrays.items():
        if name in ("position", "velocity", "id", "color") or values.ndim != 1:
            continue
        columns.append((name, "double", values.astype(np.float64)))
    codes = {"double": "<f8", "uint": "<u4", "uchar": "u1"}
    record = np.empty(n, dtype=[(name, codes[kind]) for name, kind, _ in columns])
    for name, _, values in columns:
        record[name] = values
    header = ["ply", "format binary_little_endian 1.0",
              f"comment motes frame {frame.index} time {frame.time!r}", f"element vertex {n}"]
    header += [f"property {kind} {name}" for name, kind, _ in columns]
    header.append("end_header")
    with Path(path).open("wb") as file:
        file.write(("\n".join(header) + "\n").encode("ascii"))
        file.write(record.tobytes())
