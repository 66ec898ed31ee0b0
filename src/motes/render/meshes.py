"""Triangle meshes in the renderer: opaque two-sided sheets and solids, and water.

A :class:`MeshLayer` is plain data — vertices, outward triangles, per-vertex colour and
gloss — with a material: ``opaque`` layers are drawn into the image and the depth buffer
the sphere splats wrote (one depth test for both), ``water`` layers are shaded over what
the opaque pass left (:class:`WaterLook`: Fresnel reflection of a sky gradient, refraction
and absorption by the thickness of water crossed, highlights). The kernels are in
:mod:`motes.render._raster_kernels`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from motes.render import _kernels
from motes.render import _raster_kernels as _raster
from motes.render.camera import Camera

__all__ = ["MATERIALS", "MeshLayer", "WaterLook", "draw_layers", "vertex_normals"]

MATERIALS = ("opaque", "water")


@dataclass(frozen=True)
class MeshLayer:
    """One mesh to draw.

    Attributes
    ----------
    vertices : ndarray, shape (m, 3)
        World positions, m.
    triangles : ndarray of int64, shape (k, 3)
        Counter-clockwise seen from outside (water needs this; opaque layers are two-sided).
    colors : ndarray, shape (m, 3), optional
        Linear RGB per vertex (opaque); grey when omitted.
    gloss : ndarray, shape (m,), optional
        Highlight strength per vertex (opaque); 0.35 when omitted.
    material : {"opaque", "water"}
    name : str
        What it is (``water``, ``tank``, a body's name), for exports.
    """

    vertices: NDArray[np.float64]
    triangles: NDArray[np.int64]
    colors: NDArray[np.float64] | None = None
    gloss: NDArray[np.float64] | None = None
    material: str = "opaque"
    name: str = ""

    def __post_init__(self) -> None:
        if self.material not in MATERIALS:
            raise ValueError(f"mesh material must be one of {MATERIALS}, got {self.material!r}")


@dataclass(frozen=True, kw_only=True)
class WaterLook:
    """How water is shaded.

    Parameters
    ----------
    extinction : tuple of float
        Beer–Lambert coefficient σ per RGB channel, 1/m: light crossing d metres of water
        keeps ``exp(−σ d)``. Real water's is about (0.45, 0.07, 0.02) /m, too clear to see
        in a tank a metre across; :meth:`for_size` scales a bluish-green to the scene.
    tint : tuple of float
        RGB the water scatters back where it is deep (what it tends to as σ d grows).
    fresnel0 : float
        Reflectance at normal incidence, (n − 1)²/(n + 1)² = 0.02 for water (n = 1.33).
    sky : tuple of two RGB tuples
        The reflected environment at the horizon and at the zenith.
    refraction : float
        How far (pixels) what lies behind is displaced along the surface normal.
    specular : float
        Strength of the light's highlight.
    """

    extinction: tuple[float, float, float] = (3.0, 1.2, 0.8)
    tint: tuple[float, float, float] = (0.03, 0.16, 0.22)
    fresnel0: float = 0.02
    sky: tuple[tuple[float, float, float], tuple[float, float, float]] = (
        (0.55, 0.62, 0.70), (0.16, 0.28, 0.50))
    refraction: float = 14.0
    specular: float = 1.4

    @classmethod
    def for_size(cls, size: float, pixels: float = 1.0) -> WaterLook:
        """A look for a scene ``size`` metres across: light loses ~e⁻¹ of its red in
        ~3 % of the size, of its blue in ~14 %; refraction displaced by 14 pixels of an
        image drawn ``pixels`` times larger than it is shown."""
        scale = 1.0 / max(size, 1e-6)
        return cls(extinction=(30.0 * scale, 12.0 * scale, 7.0 * scale),
                   refraction=14.0 * pixels)


def vertex_normals(vertices: NDArray[np.float64], triangles: NDArray[np.int64]
                   ) -> NDArray[np.float64]:
    """Area-weighted unit vertex normals (m, 3) of an outward mesh."""
    vertices = np.ascontiguousarray(vertices, dtype=np.float64)
    out = np.empty_like(vertices)
    _raster.vertex_normals(vertices, np.ascontiguousarray(triangles, dtype=np.int64), out)
    return out


def _prepared(layer: MeshLayer, camera: Camera, basis: NDArray[np.float64]
              ) -> tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.float64]]:
    """Screen coordinates (m, 4), triangles and camera-axis vertex normals of a layer."""
    vertices = np.ascontiguousarray(layer.vertices, dtype=np.float64)
    triangles = np.ascontiguousarray(layer.triangles, dtype=np.int64)
    screen = np.empty((len(vertices), 4))
    _kernels.project(vertices, np.zeros(len(vertices)), basis,
                     np.asarray(camera.position, float), camera.focal, camera.width,
                     camera.height, camera.projection == "orthographic", screen)
    world = vertex_normals(vertices, triangles)
    normals = np.empty_like(world)
    _raster.to_camera(world, basis, normals)
    return screen, triangles, normals


def _merged(layers: Sequence[MeshLayer]) -> MeshLayer:
    """Several layers of one material as one mesh (indices offset)."""
    if len(layers) == 1:
        return layers[0]
    starts = np.cumsum([0] + [len(layer.vertices) for layer in layers])
    return MeshLayer(np.concatenate([layer.vertices for layer in layers]),
                     np.concatenate([layer.triangles + start
                                     for layer, start in zip(layers, starts[:-1], strict=True)]),
                     material=layers[0].material)


def draw_layers(image: NDArray[np.float64], depth: NDArray[np.float64],
                layers: Sequence[MeshLayer], camera: Camera, light: NDArray[np.float64],
                water: WaterLook) -> NDArray[np.float64]:
    """Draw the opaque layers into ``image`` (h, w, 3) and ``depth`` (h, w), then the water
    over them; returns the image (a new one where there was water)."""
    basis = camera.basis()
    width, height = camera.width, camera.height
    orthographic = camera.projection == "orthographic"
    for layer in layers:
        if layer.material != "opaque" or len(layer.triangles) == 0:
            continue
        screen, triangles, normals = _prepared(layer, camera, basis)
        m = len(layer.vertices)
        colors = (np.full((m, 3), 0.6) if layer.colors is None
                  else np.ascontiguousarray(layer.colors, dtype=np.float64))
        gloss = (np.full(m, 0.35) if layer.gloss is None
                 else np.ascontiguousarray(layer.gloss, dtype=np.float64))
        offsets, items = _raster.bin_triangles(screen, triangles, width, height)
        _raster.raster_opaque(screen, triangles, normals, colors, gloss, offsets, items,
                              width, height, camera.focal, orthographic, light, depth, image)
    wet = [layer for layer in layers if layer.material == "water" and len(layer.triangles)]
    if not wet:
        return image
    screen, triangles, normals = _prepared(_merged(wet), camera, basis)
    offsets, items = _raster.bin_triangles(screen, triangles, width, height)
    front = np.full((height, width), np.inf)
    normal = np.zeros((height, width, 3))
    thickness = np.zeros((height, width))
    _raster.raster_water(screen, triangles, normals, offsets, items, width, height,
                         orthographic, depth, front, normal, thickness)
    sky_up = np.empty((1, 3))
    _raster.to_camera(np.asarray(camera.up, dtype=np.float64).reshape(1, 3)
                      / np.linalg.norm(camera.up), basis, sky_up)
    shaded = np.empty_like(image)
    _raster.composite_water(image, front, normal, thickness, width, height, camera.focal,
                            orthographic, light, sky_up[0], np.array(water.sky),
                            np.array(water.extinction), np.array(water.tint),
                            water.fresnel0, water.refraction, water.specular, shaded)
    np.minimum(depth, front, out=depth)
    return shaded
