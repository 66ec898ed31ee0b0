"""Exports read back by independent readers match run.h5: counts, ids and positions."""

import base64
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from motes.app.runner import run_scene
from motes.io.export import export_run
from motes.io.export_usd import usd_available
from motes.io.runfile import read_frame, run_info
from motes.scene import load_scene


@pytest.fixture(scope="module", params=["jelly", "bounce"])
def run_folder(request, tmp_path_factory):
    out = tmp_path_factory.mktemp(request.param)
    overrides = ("simulation.frames=3",)
    if request.param == "bounce":
        overrides += ("particles[0].count=500", "particles[1].count=7")
    run_scene(load_scene(request.param, overrides), out)
    return out


def _frames(out):
    return [read_frame(out, i) for i in range(int(run_info(out)["frame_count"]))]


def test_ply_read_by_plyfile(run_folder):
    from plyfile import PlyData

    export_run(run_folder, ("ply",))
    for frame in _frames(run_folder):
        ply = PlyData.read(str(run_folder / "export" / "ply" / f"frame_{frame.index:06d}.ply"))
        vertex = ply["vertex"]
        n, dim = frame.arrays["position"].shape
        assert vertex.count == n
        np.testing.assert_array_equal(vertex["id"], frame.arrays["id"])
        for k, axis in enumerate("xyz"[:dim]):
            np.testing.assert_array_equal(vertex[axis], frame.arrays["position"][:, k])
            np.testing.assert_array_equal(vertex["v" + axis], frame.arrays["velocity"][:, k])
        np.testing.assert_array_equal(vertex["red"],
                                      np.round(frame.arrays["color"][:, 0] * 255).astype(int))


def _decode(array):
    raw = base64.b64decode(array.text.strip())
    size = int(np.frombuffer(raw[:8], "<u8")[0])
    dtype = {"Float64": "<f8", "Int64": "<i8", "UInt8": "u1"}[array.get("type")]
    values = np.frombuffer(raw[8 : 8 + size], dtype)
    components = int(array.get("NumberOfComponents", "1"))
    return values.reshape(-1, components) if components > 1 else values


def test_vtu_and_pvd_read_by_an_xml_parser(run_folder):
    export_run(run_folder, ("vtu",))
    folder = run_folder / "export" / "vtu"
    collection = ET.parse(folder / "motes.pvd").getroot().find("Collection")
    entries = collection.findall("DataSet")
    frames = _frames(run_folder)
    assert len(entries) == len(frames)
    for entry, frame in zip(entries, frames, strict=True):
        assert float(entry.get("timestep")) == frame.time
        piece = ET.parse(folder / entry.get("file")).getroot().find("UnstructuredGrid/Piece")
        n, dim = frame.arrays["position"].shape
        assert int(piece.get("NumberOfPoints")) == n
        points = _decode(piece.find("Points/DataArray"))
        np.testing.assert_array_equal(points[:, :dim], frame.arrays["position"])
        arrays = {a.get("Name"): a for a in piece.find("PointData")}
        np.testing.assert_array_equal(_decode(arrays["id"]), frame.arrays["id"])
        types = {a.get("Name"): a for a in piece.find("Cells")}
        assert set(_decode(types["types"]).tolist()) == {1}


@pytest.mark.skipif(not usd_available(), reason="usd-core not installed")
def test_usd_read_by_pxr(run_folder):
    from pxr import Usd, UsdGeom

    export_run(run_folder, ("usd",))
    stage = Usd.Stage.Open(str(run_folder / "export" / "motes.usdc"))
    points = UsdGeom.Points(stage.GetPrimAtPath("/motes/particles"))
    primvar = UsdGeom.PrimvarsAPI(points).GetPrimvar("id")
    frames = _frames(run_folder)
    assert stage.GetEndTimeCode() == frames[-1].index
    for frame in frames:
        time = Usd.TimeCode(frame.index)
        n, dim = frame.arrays["position"].shape
        xyz = np.array(points.GetPointsAttr().Get(time))
        assert xyz.shape == (n, 3)
        np.testing.assert_allclose(xyz[:, :dim], frame.arrays["position"], rtol=1e-6, atol=1e-6)
        np.testing.assert_array_equal(np.array(points.GetIdsAttr().Get(time)), frame.arrays["id"])
        np.testing.assert_array_equal(np.array(primvar.Get(time)), frame.arrays["id"])
        assert len(points.GetWidthsAttr().Get(time)) == n


def test_unknown_format_is_refused(run_folder):
    with pytest.raises(ValueError, match="unknown export format"):
        export_run(run_folder, ("obj",))


@pytest.mark.skipif(not usd_available(), reason="usd-core not installed")
def test_usd_handles_a_particle_count_that_changes_between_frames(tmp_path):
    from pxr import Usd, UsdGeom

    from motes.io.export_usd import write_usd
    from motes.io.runfile import FrameData

    rng = np.random.default_rng(1)
    frames = []
    for index, n in enumerate([5, 9, 2]):
        ids = np.sort(rng.choice(100, n, replace=False)).astype(np.int64)
        frames.append(FrameData(index=index, time=index / 24, arrays={
            "position": rng.normal(size=(n, 3)), "velocity": rng.normal(size=(n, 3)),
            "id": ids, "radius": np.full(n, 0.1), "color": rng.uniform(size=(n, 3))}))
    path = tmp_path / "varying.usdc"
    write_usd(path, frames, fps=24.0, dim=3)
    stage = Usd.Stage.Open(str(path))  # keep the stage alive while its prims are used
    points = UsdGeom.Points(stage.GetPrimAtPath("/motes/particles"))
    for frame in frames:
        time = Usd.TimeCode(frame.index)
        assert len(points.GetPointsAttr().Get(time)) == frame.arrays["id"].shape[0]
        np.testing.assert_array_equal(np.array(points.GetIdsAttr().Get(time)), frame.arrays["id"])
