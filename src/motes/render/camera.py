"""Cameras: perspective and orthographic, framed from a scene's bounds unless given."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["Camera", "frame_bounds"]


def _unit(vector: NDArray[np.float64], name: str) -> NDArray[np.float64]:
    length = float(np.linalg.norm(vector))
    if length == 0.0 or not np.isfinite(length):
        raise ValueError(f"camera {name} has zero length")
    return vector / length


@dataclass(frozen=True, kw_only=True)
class Camera:
    """A pinhole or orthographic camera in world units (metres).

    Parameters
    ----------
    position, target, up : array_like, shape (3,)
        Eye point, point looked at, and the up direction.
    width, height : int
        Image size in pixels.
    fov : float
        Vertical field of view, degrees (perspective).
    projection : {"perspective", "orthographic"}
    view_height : float
        World height covered by the image (orthographic).
    """

    position: NDArray[np.float64]
    target: NDArray[np.float64]
    up: NDArray[np.float64]
    width: int
    height: int
    fov: float = 40.0
    projection: str = "perspective"
    view_height: float = 1.0

    def basis(self) -> NDArray[np.float64]:
        """Rows: right, up and forward unit vectors, shape (3, 3)."""
        forward = _unit(np.asarray(self.target, float) - np.asarray(self.position, float),
                        "direction")
        right = _unit(np.cross(forward, np.asarray(self.up, float)), "up (parallel to view)")
        return np.array([right, np.cross(right, forward), forward])

    @property
    def focal(self) -> float:
        """Pixels per unit of ``x/z`` (perspective) or per metre (orthographic)."""
        if self.projection == "orthographic":
            return self.height / self.view_height
        return 0.5 * self.height / np.tan(np.radians(self.fov) / 2.0)


def frame_bounds(
    bounds: NDArray[np.float64], dim: int, width: int, height: int, *, fov: float = 40.0,
    projection: str | None = None, position: NDArray[np.float64] | None = None,
    target: NDArray[np.float64] | None = None, up: NDArray[np.float64] | None = None,
) -> Camera:
    """A camera that shows the box ``bounds`` (shape (2, 3)); given values are kept.

    2-D scenes get an orthographic camera looking down the z axis; 3-D scenes a
    perspective view from the front-left, slightly above, with z up.
    """
    lower, upper = np.asarray(bounds[0], float), np.asarray(bounds[1], float)
    center = 0.5 * (lower + upper)
    extent = upper - lower
    if dim == 2:
        aspect = width / height
        view_height = 1.08 * max(extent[1], extent[0] / aspect, 1e-6)
        return Camera(position=center + np.array([0.0, 0.0, 10.0]) if position is None
                      else np.asarray(position, float),
                      target=center if target is None else np.asarray(target, float),
                      up=np.array([0.0, 1.0, 0.0]) if up is None else np.asarray(up, float),
                      width=width, height=height, fov=fov,
                      projection=projection or "orthographic", view_height=view_height)
    radius = 0.5 * float(np.linalg.norm(extent))
    aim = center if target is None else np.asarray(target, float)
    if position is None:
        azimuth, elevation = np.radians(-60.0), np.radians(22.0)
        direction = np.array([np.cos(elevation) * np.cos(azimuth),
                              np.cos(elevation) * np.sin(azimuth), np.sin(elevation)])
        half = np.radians(fov) / 2.0
        half = min(half, np.arctan(np.tan(half) * width / height))
        eye = aim + direction * (0.9 * radius / np.sin(half))
    else:
        eye = np.asarray(position, float)
    return Camera(position=eye, target=aim,
                  up=np.array([0.0, 0.0, 1.0]) if up is None else np.asarray(up, float),
                  width=width, height=height, fov=fov, projection=projection or "perspective",
                  view_height=2.2 * radius)
