"""Render particle frames to RGB images with the Numba splatting kernels."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from motes.render import _kernels
from motes.render.camera import Camera
from motes.render.meshes import MeshLayer, WaterLook, draw_layers

__all__ = ["SPECULAR", "FrameStyle", "Props", "colors_from_field", "render_frame"]

SPECULAR = 0.35
"""Highlight strength of a shaded sphere unless told otherwise."""


@dataclass(frozen=True)
class Props:
    """Static scene geometry drawn with the particles.

    Attributes
    ----------
    spheres : ndarray, shape (k, 4)
        Centre (x, y, z) and radius of each solid sphere.
    segments : ndarray, shape (m, 2, 3)
        World-space line segments (box edges).
    """

    spheres: NDArray[np.float64]
    segments: NDArray[np.float64]

    def inset(self, fraction: float) -> Props:
        """The same props with every sphere's radius shrunk by ``fraction``: a sheet drawn
        as triangles between nodes that rest on a sphere cuts chords through it, and the
        inset (larger than the chords' sag) keeps the sphere beneath them."""
        spheres = self.spheres.copy()
        spheres[:, 3] *= 1.0 - fraction
        return Props(spheres=spheres, segments=self.segments)

LIGHT = np.array([-0.45, 0.55, 0.70]) / np.linalg.norm([-0.45, 0.55, 0.70])
"""Direction towards the light in camera coordinates (right, up, towards the viewer)."""


TONEMAPS = ("clip", "hue")
"""The ways light brighter than 1 is brought into the image (:class:`FrameStyle`)."""


@dataclass(frozen=True, kw_only=True)
class FrameStyle:
    """How particles are drawn.

    Attributes
    ----------
    mode : {"shaded", "additive", "alpha"}
        Lit spheres with a depth buffer; Reeves' additive point lights with per-channel
        clamping; or back-to-front alpha compositing (smoke).
    background : tuple of float
        RGB in [0, 1].
    radius_scale : float
        Multiplies every particle's radius.
    exposure : float
        Brightness factor applied before clamping (additive and alpha).
    tonemap : {"clip", "hue"}
        How light brighter than 1 is shown: each channel clipped (overlapping colours burn
        through orange to white, Reeves' look), or the pixel scaled by its brightest
        channel, so a dense burst of blue sparks stays blue.
    """

    mode: str = "shaded"
    background: tuple[float, float, float] = (0.05, 0.06, 0.08)
    radius_scale: float = 1.0
    exposure: float = 1.0
    intensity: float = 0.6
    opacity: float = 0.35
    tonemap: str = "clip"
    _modes: tuple[str, ...] = field(default=("shaded", "additive", "alpha"), repr=False)

    def __post_init__(self) -> None:
        if self.mode not in self._modes:
            raise ValueError(f"render mode must be one of {self._modes}, got {self.mode!r}")
        if self.tonemap not in TONEMAPS:
            raise ValueError(f"tonemap must be one of {TONEMAPS}, got {self.tonemap!r}")


def colors_from_field(values: NDArray[np.float64], colormap: str = "viridis",
                      limits: tuple[float, float] | None = None) -> NDArray[np.float64]:
    """Map a scalar field (n,) through a matplotlib colormap to RGB (n, 3)."""
    from matplotlib import colormaps

    if limits is None:
        limits = (float(np.min(values)), float(np.max(values))) if values.size else (0.0, 1.0)
    lo, hi = limits
    scaled = np.clip((values - lo) / (hi - lo if hi > lo else 1.0), 0.0, 1.0)
    return np.asarray(colormaps[colormap](scaled)[:, :3], dtype=np.float64)


def render_frame(
    position: NDArray[np.float64],
    colors: NDArray[np.float64],
    radius: NDArray[np.float64],
    camera: Camera,
    style: FrameStyle,
    alpha: NDArray[np.float64] | None = None,
    props: Props | None = None,
    specular: NDArray[np.float64] | None = None,
    meshes: Sequence[MeshLayer] = (),
    water: WaterLook | None = None,
) -> NDArray[np.uint8]:
    """Draw one frame.

    Parameters
    ----------
    position : ndarray, shape (n, 2) or (n, 3)
        World positions, m (2-D scenes lie in z = 0).
    colors : ndarray, shape (n, 3)
        Linear RGB in [0, 1].
    radius : ndarray, shape (n,)
        Sprite radii in world units, m.
    camera : Camera
    style : FrameStyle
    alpha : ndarray, shape (n,), optional
        Per-particle opacity (alpha mode) or intensity (additive mode) factor.
    props : Props, optional
        Scene furniture: collider spheres (drawn as shaded spheres) and box edges.
    specular : ndarray, shape (n,), optional
        Highlight strength per particle in shaded mode (:data:`SPECULAR` by default; a wet porous
        sample is glossier than a dry one).
    meshes : sequence of MeshLayer
        Triangle meshes drawn after the spheres in the same depth buffer (shaded mode):
        opaque sheets and solids, then water (:class:`WaterLook`, ``water``) over them.
    water : WaterLook, optional

    Returns
    -------
    ndarray of uint8, shape (height, width, 3)
    """
    n = position.shape[0]
    gloss = (np.full(n, SPECULAR) if specular is None
             else np.asarray(specular, dtype=np.float64))
    points = np.zeros((n, 3))
    points[:, : position.shape[1]] = position
    if props is not None and props.spheres.shape[0] and style.mode == "shaded":
        # Solid sphere colliders are drawn as large grey spheres in the same depth buffer.
        points = np.concatenate([points, props.spheres[:, :3]])
        colors = np.concatenate([colors, np.full((props.spheres.shape[0], 3), 0.55)])
        radius = np.concatenate([radius / style.radius_scale, props.spheres[:, 3]
                                 / style.radius_scale])
        gloss = np.concatenate([gloss, np.full(props.spheres.shape[0], SPECULAR)])
        n = points.shape[0]
    width, height = camera.width, camera.height
    screen = np.empty((n, 4))
    radii = np.ascontiguousarray(radius * style.radius_scale, dtype=np.float64)
    _kernels.project(points, radii, camera.basis(), np.asarray(camera.position, float),
                     camera.focal, width, height, camera.projection == "orthographic", screen)
    image = np.empty((height, width, 3))
    image[:] = style.background
    depth = np.full((height, width), np.inf)
    rgb = np.ascontiguousarray(colors, dtype=np.float64)
    weight = np.ones(n) if alpha is None else np.asarray(alpha, dtype=np.float64)
    identity = np.arange(n)
    if style.mode == "shaded":
        offsets, items = _kernels.bin_tiles(screen, identity, width, height, 1.0)
        _kernels.splat_shaded(screen, rgb, radii, np.ascontiguousarray(gloss), offsets, items,
                              width, height, LIGHT, depth, image)
        if meshes:
            image = draw_layers(image, depth, meshes, camera, LIGHT, water or WaterLook())
    elif style.mode == "additive":
        offsets, items = _kernels.bin_tiles(screen, identity, width, height, 1.5)
        _kernels.splat_additive(screen, rgb * style.exposure, weight * style.intensity,
                                offsets, items, width, height, image)
    else:
        offsets, items = _kernels.bin_tiles(screen, identity, width, height, 1.5)
        _kernels.splat_alpha(screen, rgb * style.exposure,
                             np.clip(weight * style.opacity, 0.0, 1.0),
                             offsets, items, width, height, image)
    if props is not None and props.segments.shape[0]:
        _kernels.draw_segments(props.segments, camera.basis(), np.asarray(camera.position, float),
                               camera.focal, width, height, camera.projection == "orthographic",
                               np.array([0.55, 0.6, 0.68]), 0.8, image)
    if style.tonemap == "hue":
        _kernels.keep_hue(image)
    out = np.empty((height, width, 3), dtype=np.uint8)
    _kernels.to_uint8(image, out)
    return out
