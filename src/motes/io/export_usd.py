"""USD export: one stage, a ``UsdGeomPoints`` prim per model with time samples, a
``UsdGeomMesh`` per surface (the fluid's, cloth, bodies) with time-sampled points and
topology, the scene's camera and its tank (optional extra ``motes[usd]``)."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motes.io.runfile import FrameData

__all__ = ["StageProps", "Surface", "usd_available", "write_usd"]

ID_LIMIT = 2**31
"""``primvars:id`` is a 32-bit int (what Blender imports as an attribute): ids at or above
this are refused rather than wrapped."""


def usd_available() -> bool:
    """Whether usd-core (``pxr``) can be imported."""
    try:
        import pxr  # noqa: F401
    except ImportError:
        return False
    return True


@dataclass(frozen=True)
class Surface:
    """One frame of a surface: vertices (m, 3), m; outward triangles (k, 3); per-vertex
    colours (m, 3) or None; ``water`` gives it a water material."""

    name: str
    vertices: NDArray[np.float64]
    triangles: NDArray[np.int64]
    colors: NDArray[np.float64] | None = None
    water: bool = False


@dataclass(frozen=True)
class StageProps:
    """What a stage shows besides the particles.

    Attributes
    ----------
    camera : tuple of (position, target, up, fov) or None
        The scene's camera (m, m, unit vector, vertical degrees), as ``/motes/camera``.
    orthographic : tuple of (width, height) or None
        The camera is orthographic, showing this much of the world, m (a 2-D run's view
        of its plane); ``fov`` is then unused.
    segments : ndarray, shape (s, 2, 3)
        Line segments (the tank's edges), as the linear curves ``/motes/tank``.
    spheres : ndarray, shape (k, 4)
        Static sphere colliders and obstacles (centre, radius), m, as
        ``/motes/spheres/sphere_<k>``.
    surfaces : callable, optional
        A frame's surfaces (:class:`Surface`), each as ``/motes/surfaces/<name>``.
    """

    camera: tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64],
                  float] | None = None
    orthographic: tuple[float, float] | None = None
    segments: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 2, 3)))
    spheres: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 4)))
    surfaces: Callable[[FrameData], Sequence[Surface]] | None = None


class _Sampled:
    """Attributes written at a frame only when they differ from the value they hold (USD
    holds a value until its next sample), so what does not move is written once."""

    def __init__(self, primvars: Any, attributes: dict[str, Any]) -> None:
        self.primvars, self.attributes = primvars, attributes
        self.held: dict[str, NDArray[Any]] = {}

    def _set(self, name: str, values: NDArray[Any], time: Any) -> None:
        from pxr import Sdf, UsdGeom, Vt

        if name in self.held and self.held[name].shape == values.shape and np.array_equal(
                self.held[name], values):
            return
        self.held[name] = values
        if name not in self.attributes:  # a scalar field, as a float primvar
            self.attributes[name] = self.primvars.CreatePrimvar(
                name.removeprefix("primvars:"), Sdf.ValueTypeNames.FloatArray,
                UsdGeom.Tokens.vertex)
        kind = {np.dtype(np.float32): Vt.FloatArray, np.dtype(np.int32): Vt.IntArray,
                np.dtype(np.int64): Vt.Int64Array}
        array = (Vt.Vec3fArray.FromNumpy(values) if values.ndim == 2
                 else kind[values.dtype].FromNumpy(values))
        self.attributes[name].Set(array, time)


class _MeshPrim(_Sampled):
    """One surface's ``UsdGeomMesh``: points, triangle topology (it may change from frame to
    frame, as a fluid's does), extent and per-vertex ``displayColor``."""

    def __init__(self, stage: Any, path: str, water: bool) -> None:
        from pxr import Sdf, UsdGeom

        mesh = UsdGeom.Mesh.Define(stage, path)
        mesh.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)  # triangles, not a cage
        mesh.CreateDoubleSidedAttr(not water)
        primvars = UsdGeom.PrimvarsAPI(mesh)
        super().__init__(primvars, {
            "points": mesh.GetPointsAttr(), "extent": mesh.GetExtentAttr(),
            "counts": mesh.GetFaceVertexCountsAttr(),
            "indices": mesh.GetFaceVertexIndicesAttr(),
            "primvars:displayColor": primvars.CreatePrimvar(
                "displayColor", Sdf.ValueTypeNames.Color3fArray, UsdGeom.Tokens.vertex)})
        if water:
            _bind_water(stage, mesh)

    def write(self, surface: Surface, time: Any) -> None:
        xyz = np.asarray(surface.vertices, dtype=np.float32)
        extent = (np.array([xyz.min(axis=0), xyz.max(axis=0)], np.float32) if len(xyz)
                  else np.zeros((2, 3), np.float32))
        self._set("points", xyz, time)
        self._set("extent", extent, time)
        self._set("counts", np.full(len(surface.triangles), 3, dtype=np.int32), time)
        self._set("indices", np.asarray(surface.triangles, dtype=np.int32).ravel(), time)
        if surface.colors is not None:
            self._set("primvars:displayColor", surface.colors.astype(np.float32), time)


def _bind_water(stage: Any, mesh: Any) -> None:
    """A ``UsdPreviewSurface`` of water (index of refraction 1.33, smooth, see-through),
    which Blender's importer turns into a Principled BSDF."""
    from pxr import Gf, Sdf, UsdGeom, UsdShade

    UsdGeom.Scope.Define(stage, "/motes/materials")
    material = UsdShade.Material.Define(stage, "/motes/materials/water")
    shader = UsdShade.Shader.Define(stage, "/motes/materials/water/surface")
    shader.CreateIdAttr("UsdPreviewSurface")
    for name, kind, value in (("diffuseColor", Sdf.ValueTypeNames.Color3f,
                               Gf.Vec3f(0.55, 0.75, 0.85)),
                              ("roughness", Sdf.ValueTypeNames.Float, 0.03),
                              ("ior", Sdf.ValueTypeNames.Float, 1.33),
                              ("opacity", Sdf.ValueTypeNames.Float, 0.25)):
        shader.CreateInput(name, kind).Set(value)
    material.CreateSurfaceOutput().ConnectToSource(shader.ConnectableAPI(), "surface")
    UsdShade.MaterialBindingAPI.Apply(mesh.GetPrim()).Bind(material)


class _PointsPrim(_Sampled):
    """One model's ``UsdGeomPoints``; a static porous body's points are written once."""

    def __init__(self, stage: Any, path: str, dim: int) -> None:
        from pxr import Sdf, UsdGeom

        self.points, self.dim = UsdGeom.Points.Define(stage, path), dim
        primvars = UsdGeom.PrimvarsAPI(self.points)
        super().__init__(primvars, {
            "points": self.points.GetPointsAttr(),
            "velocities": self.points.GetVelocitiesAttr(),
            "widths": self.points.GetWidthsAttr(),
            "ids": self.points.GetIdsAttr(),
            "extent": self.points.GetExtentAttr(),
            "primvars:id": primvars.CreatePrimvar("id", Sdf.ValueTypeNames.IntArray,
                                                  UsdGeom.Tokens.vertex),
            "primvars:displayColor": primvars.CreatePrimvar(
                "displayColor", Sdf.ValueTypeNames.Color3fArray, UsdGeom.Tokens.vertex),
        })

    def write(self, frame: FrameData, time: Any) -> None:
        arrays = frame.arrays
        n = arrays["position"].shape[0]
        ids = arrays["id"].astype(np.int64)
        if n and (int(ids.max()) >= ID_LIMIT or int(ids.min()) < 0):
            raise ValueError(f"frame {frame.index}: particle ids beyond 0 … 2^31−1 do not fit "
                             "USD's 32-bit primvars:id")
        xyz, velocity = np.zeros((n, 3), np.float32), np.zeros((n, 3), np.float32)
        xyz[:, :self.dim] = arrays["position"]
        velocity[:, :self.dim] = arrays["velocity"]
        radius = np.asarray(arrays.get("radius", np.full(n, 0.01)), dtype=np.float32)
        reach = float(radius.max()) if n else 0.0
        extent = (np.array([xyz.min(axis=0) - reach, xyz.max(axis=0) + reach], np.float32)
                  if n else np.zeros((2, 3), np.float32))
        self._set("points", xyz, time)
        self._set("velocities", velocity, time)
        self._set("widths", 2 * radius, time)
        self._set("ids", ids, time)
        self._set("extent", extent, time)
        self._set("primvars:id", ids.astype(np.int32), time)
        if "color" in arrays:
            self._set("primvars:displayColor", arrays["color"].astype(np.float32), time)
        for name, values in arrays.items():
            if values.ndim == 1 and name not in ("id", "radius"):
                self._set(f"primvars:{name}", values.astype(np.float32), time)


def _props(stage: Any, props: StageProps) -> None:
    from pxr import Gf, UsdGeom, Vt

    if props.camera is not None:
        position, target, up, fov = props.camera
        camera = UsdGeom.Camera.Define(stage, "/motes/camera")
        if props.orthographic is not None:
            # The filmback of an orthographic camera is the view itself, in tenths of a
            # scene unit (UsdGeomCamera's units; a metre here).
            width, height = props.orthographic
            camera.CreateProjectionAttr(UsdGeom.Tokens.orthographic)
            camera.CreateHorizontalApertureAttr(10.0 * width)
            camera.CreateVerticalApertureAttr(10.0 * height)
            distance = float(np.linalg.norm(np.asarray(target) - np.asarray(position)))
            camera.CreateClippingRangeAttr(Gf.Vec2f(0.01 * distance, 100.0 * distance))
        else:
            aperture = 24.0  # mm, vertical; the focal length gives the field of view
            camera.CreateVerticalApertureAttr(aperture)
            camera.CreateHorizontalApertureAttr(aperture * 16.0 / 9.0)
            camera.CreateFocalLengthAttr(0.5 * aperture / np.tan(np.radians(fov) / 2.0))
        look = Gf.Matrix4d().SetLookAt(Gf.Vec3d(*map(float, position)),
                                       Gf.Vec3d(*map(float, target)),
                                       Gf.Vec3d(*map(float, up))).GetInverse()
        UsdGeom.Xformable(camera).AddTransformOp().Set(look)
    if len(props.spheres):
        UsdGeom.Scope.Define(stage, "/motes/spheres")
        for k, (x, y, z, radius) in enumerate(np.asarray(props.spheres, dtype=np.float64)):
            sphere = UsdGeom.Sphere.Define(stage, f"/motes/spheres/sphere_{k}")
            sphere.CreateRadiusAttr(float(radius))
            sphere.CreateExtentAttr([(-radius, -radius, -radius), (radius, radius, radius)])
            UsdGeom.Xformable(sphere).AddTranslateOp().Set(Gf.Vec3d(x, y, z))
    if len(props.segments):
        tank = UsdGeom.BasisCurves.Define(stage, "/motes/tank")
        tank.CreateTypeAttr(UsdGeom.Tokens.linear)
        tank.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(
            props.segments.reshape(-1, 3).astype(np.float32)))
        tank.CreateCurveVertexCountsAttr(Vt.IntArray([2] * len(props.segments)))
        tank.CreateWidthsAttr(Vt.FloatArray([0.002]))


def write_usd(path: Path, frames: Iterable[FrameData] | Mapping[str, Iterable[FrameData]],
              fps: float, dim: int, props: StageProps | None = None,
              surface_frames: Iterable[FrameData] = ()) -> None:
    """Write every model's frames as time samples of ``/motes/<name>`` (UsdGeomPoints) in
    one stage; a bare iterable of frames is ``/motes/particles``.

    Sampled per frame, where changed: ``points``, ``velocities``, ``widths`` (2 × radius),
    ``ids``, ``extent`` and the primvars ``id`` (int, for Blender's attribute import),
    ``displayColor`` and every scalar field. The particle count may change from frame to
    frame. Stage units are metres; the up axis is z for 3-D scenes and y for 2-D ones;
    time codes are frames at ``fps`` (an importer that sets its scene's frame rate from
    the stage's ``framesPerSecond`` picks it up). With ``props.surfaces``, each of
    ``surface_frames`` adds its surfaces as ``/motes/surfaces/<name>`` meshes.
    """
    from pxr import Usd, UsdGeom

    streams = frames if isinstance(frames, Mapping) else {"particles": frames}
    stage = Usd.Stage.CreateNew(str(path))
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z if dim == 3 else UsdGeom.Tokens.y)
    UsdGeom.SetStageMetersPerUnit(stage, 1.0)
    stage.SetTimeCodesPerSecond(fps)
    stage.SetFramesPerSecond(fps)
    root = UsdGeom.Xform.Define(stage, "/motes")
    stage.SetDefaultPrim(root.GetPrim())
    last = 0
    for name, stream in streams.items():
        prim = _PointsPrim(stage, f"/motes/{name}", dim)
        for frame in stream:
            prim.write(frame, Usd.TimeCode(frame.index))
            last = max(last, frame.index)
    props = props or StageProps()
    if props.surfaces is not None:
        UsdGeom.Scope.Define(stage, "/motes/surfaces")
        meshes: dict[str, _MeshPrim] = {}
        for frame in surface_frames:
            shown = {surface.name: surface for surface in props.surfaces(frame)}
            for name, surface in shown.items():
                if name not in meshes:
                    meshes[name] = _MeshPrim(stage, f"/motes/surfaces/{name}", surface.water)
            for name, mesh in meshes.items():
                # A surface gone from this frame (all the fluid drained) is empty, not
                # frozen at its last sample.
                mesh.write(shown.get(name, Surface(name, np.zeros((0, 3)),
                                                   np.zeros((0, 3), dtype=np.int64))),
                           Usd.TimeCode(frame.index))
            last = max(last, frame.index)
    _props(stage, props)
    stage.SetStartTimeCode(0)
    stage.SetEndTimeCode(last)
    stage.GetRootLayer().Save()
