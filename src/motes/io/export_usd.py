"""USD export: one stage, a ``UsdGeomPoints`` prim per model with time samples, the scene's
camera and its tank (optional extra ``motes[usd]``)."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motes.io.runfile import FrameData

__all__ = ["StageProps", "usd_available", "write_usd"]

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
class StageProps:
    """What a stage shows besides the particles.

    Attributes
    ----------
    camera : tuple of (position, target, up, fov) or None
        The scene's camera (m, m, unit vector, vertical degrees), as ``/motes/camera``.
    segments : ndarray, shape (s, 2, 3)
        Line segments (the tank's edges), as the linear curves ``/motes/tank``.
    spheres : ndarray, shape (k, 4)
        Static sphere colliders and obstacles (centre, radius), m, as
        ``/motes/spheres/sphere_<k>``.
    """

    camera: tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64],
                  float] | None = None
    segments: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 2, 3)))
    spheres: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 4)))


class _PointsPrim:
    """One model's ``UsdGeomPoints``: each attribute written at a frame only when it
    differs from the value it holds (USD holds a value until its next sample), so a static
    porous body's points are written once."""

    def __init__(self, stage: Any, path: str, dim: int) -> None:
        from pxr import Sdf, UsdGeom

        self.points, self.dim = UsdGeom.Points.Define(stage, path), dim
        self.primvars = UsdGeom.PrimvarsAPI(self.points)
        self.attributes = {
            "points": self.points.GetPointsAttr(),
            "velocities": self.points.GetVelocitiesAttr(),
            "widths": self.points.GetWidthsAttr(),
            "ids": self.points.GetIdsAttr(),
            "extent": self.points.GetExtentAttr(),
            "primvars:id": self.primvars.CreatePrimvar("id", Sdf.ValueTypeNames.IntArray,
                                                       UsdGeom.Tokens.vertex),
            "primvars:displayColor": self.primvars.CreatePrimvar(
                "displayColor", Sdf.ValueTypeNames.Color3fArray, UsdGeom.Tokens.vertex),
        }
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
        aperture = 24.0  # mm, vertical; the focal length gives the scene's field of view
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
              fps: float, dim: int, props: StageProps | None = None) -> None:
    """Write every model's frames as time samples of ``/motes/<name>`` (UsdGeomPoints) in
    one stage; a bare iterable of frames is ``/motes/particles``.

    Sampled per frame, where changed: ``points``, ``velocities``, ``widths`` (2 × radius),
    ``ids``, ``extent`` and the primvars ``id`` (int, for Blender's attribute import),
    ``displayColor`` and every scalar field. The particle count may change from frame to
    frame. Stage units are metres; the up axis is z for 3-D scenes and y for 2-D ones;
    time codes are frames at ``fps`` (an importer that sets its scene's frame rate from
    the stage's ``framesPerSecond`` picks it up).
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
    _props(stage, props or StageProps())
    stage.SetStartTimeCode(0)
    stage.SetEndTimeCode(last)
    stage.GetRootLayer().Save()
