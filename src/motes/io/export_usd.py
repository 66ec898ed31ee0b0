"""USD export: one ``UsdGeomPoints`` prim with time samples (optional extra ``motes[usd]``)."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

import numpy as np

from motes.io.runfile import FrameData

__all__ = ["usd_available", "write_usd"]


def usd_available() -> bool:
    """Whether usd-core (``pxr``) can be imported."""
    try:
        import pxr  # noqa: F401
    except ImportError:
        return False
    return True


def write_usd(path: Path, frames: Iterable[FrameData], fps: float, dim: int) -> None:
    """Write every frame as time samples of ``/motes/particles`` (a UsdGeomPoints).

    Sampled per frame: ``points``, ``velocities``, ``widths`` (2 × radius), ``ids`` and the
    primvars ``id`` (int, for Blender's attribute import), ``displayColor`` and every
    scalar field. The particle count may change from frame to frame. Stage units are
    metres; the up axis is z for 3-D scenes and y for 2-D ones.
    """
    from pxr import Sdf, Usd, UsdGeom, Vt

    stage = Usd.Stage.CreateNew(str(path))
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z if dim == 3 else UsdGeom.Tokens.y)
    UsdGeom.SetStageMetersPerUnit(stage, 1.0)
    stage.SetTimeCodesPerSecond(fps)
    stage.SetFramesPerSecond(fps)
    root = UsdGeom.Xform.Define(stage, "/motes")
    stage.SetDefaultPrim(root.GetPrim())
    points = UsdGeom.Points.Define(stage, "/motes/particles")
    primvars = UsdGeom.PrimvarsAPI(points)
    id_primvar = primvars.CreatePrimvar("id", Sdf.ValueTypeNames.IntArray, UsdGeom.Tokens.vertex)
    color = primvars.CreatePrimvar("displayColor", Sdf.ValueTypeNames.Color3fArray,
                                   UsdGeom.Tokens.vertex)
    scalars: dict[str, UsdGeom.Primvar] = {}
    last = 0
    for frame in frames:
        time = Usd.TimeCode(frame.index)
        last = frame.index
        arrays = frame.arrays
        n = arrays["position"].shape[0]
        xyz = np.zeros((n, 3))
        xyz[:, :dim] = arrays["position"]
        vel = np.zeros((n, 3))
        vel[:, :dim] = arrays["velocity"]
        points.GetPointsAttr().Set(Vt.Vec3fArray.FromNumpy(xyz.astype(np.float32)), time)
        points.GetVelocitiesAttr().Set(Vt.Vec3fArray.FromNumpy(vel.astype(np.float32)), time)
        radius = arrays.get("radius", np.full(n, 0.01))
        points.GetWidthsAttr().Set(Vt.FloatArray.FromNumpy((2 * radius).astype(np.float32)),
                                   time)
        points.GetIdsAttr().Set(Vt.Int64Array.FromNumpy(arrays["id"].astype(np.int64)), time)
        id_primvar.Set(Vt.IntArray.FromNumpy(arrays["id"].astype(np.int32)), time)
        if "color" in arrays:
            color.Set(Vt.Vec3fArray.FromNumpy(arrays["color"].astype(np.float32)), time)
        for name, values in arrays.items():
            if values.ndim != 1 or name in ("id", "radius"):
                continue
            if name not in scalars:
                scalars[name] = primvars.CreatePrimvar(name, Sdf.ValueTypeNames.FloatArray,
                                                       UsdGeom.Tokens.vertex)
            scalars[name].Set(Vt.FloatArray.FromNumpy(values.astype(np.float32)), time)
    stage.SetStartTimeCode(0)
    stage.SetEndTimeCode(last)
    stage.GetRootLayer().Save()
