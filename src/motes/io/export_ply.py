"""Binary PLY point clouds, one file per frame (Blender, Houdini, MeshLab read them)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from motes.io.runfile import FrameData

__all__ = ["RENAMED", "srgb_bytes", "write_ply"]


def _points3(position: np.ndarray) -> np.ndarray:
    points = np.zeros((position.shape[0], 3))
    points[:, : position.shape[1]] = position
    return points


RENAMED = {"alpha": "opacity"}
"""Scalars whose names readers take for something else: ``alpha`` is the colour's alpha
channel to ParaView (which divides 1.0 by 255) and Blender (which drops it)."""


def srgb_bytes(linear: NDArray[np.float64]) -> NDArray[np.uint8]:
    """Linear RGB in [0, 1] as 8-bit sRGB, the encoding PLY readers assume for ``uchar``
    colours (IEC 61966-2-1: ``12.92 c`` below 0.0031308, else ``1.055 c^(1/2.4) − 0.055``)."""
    c = np.clip(np.asarray(linear, dtype=np.float64), 0.0, 1.0)
    encoded = np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1.0 / 2.4) - 0.055)
    return np.asarray(np.clip(np.round(encoded * 255.0), 0, 255), dtype=np.uint8)


def write_ply(path: Path, frame: FrameData) -> None:
    """Write one frame: x y z, vx vy vz, id, red green blue, the scalars (mass, radius, …)
    and the components of any other vector field (``tint_x tint_y tint_z``).

    Colours are 8-bit sRGB (the arrays hold linear RGB); a scalar ``alpha`` is written as
    ``opacity`` (:data:`RENAMED`). PLY has no 64-bit integer type, so ids are stored as
    ``uint32`` (refused above 2³²−1).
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
        rgb = srgb_bytes(arrays["color"])
        columns += [("red", "uchar", rgb[:, 0]), ("green", "uchar", rgb[:, 1]),
                    ("blue", "uchar", rgb[:, 2])]
    for name, values in arrays.items():
        if name in ("position", "velocity", "id", "color") or values.ndim > 2:
            continue
        if values.ndim == 1:
            columns.append((RENAMED.get(name, name), "double", values.astype(np.float64)))
            continue
        width = values.shape[1]
        suffixes = "xyz" if width <= 3 else [str(k) for k in range(width)]
        columns += [(f"{name}_{suffix}", "double", values[:, k].astype(np.float64))
                    for k, suffix in zip(range(width), suffixes, strict=False)]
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
