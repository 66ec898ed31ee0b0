"""Exports read back by independent readers match run.h5: counts, ids, positions, times,
names and colours (plyfile, an XML parser, meshio, pyvista, usd-core and its validators)."""

import base64
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from motes.app.runner import run_scene
from motes.io.export import export_run
from motes.io.export_ply import srgb_bytes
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
        np.testing.assert_array_equal(vertex["red"], srgb_bytes(frame.arrays["color"])[:, 0])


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


@pytest.mark.skipif(not usd_available(), reason="usd-core not installed")
def test_usd_camera_shows_what_the_movie_shows(run_folder):
    """The stage's camera, as usd-core's own frustum maps it, holds the run's bounds in
    view and fills it: orthographic onto a 2-D run's plane, perspective in 3-D."""
    from pxr import Gf, Usd, UsdGeom

    from motes.app.cli.common import stage_props

    export_run(run_folder, ("usd",), props=stage_props(run_folder))
    stage = Usd.Stage.Open(str(run_folder / "export" / "motes.usdc"))
    camera = UsdGeom.Camera(stage.GetPrimAtPath("/motes/camera"))
    dim = int(run_info(run_folder)["dim"])
    assert camera.GetProjectionAttr().Get() == ("orthographic" if dim == 2 else "perspective")
    frustum = camera.GetCamera(Usd.TimeCode.Default()).frustum
    to_screen = frustum.ComputeViewMatrix() * frustum.ComputeProjectionMatrix()
    lower, upper = np.asarray(run_info(run_folder)["bounds"], dtype=np.float64)
    corners = np.stack(np.meshgrid(*zip(lower, upper, strict=True)), -1).reshape(-1, 3)
    screen = np.array([to_screen.Transform(Gf.Vec3d(*map(float, c))) for c in corners])
    assert np.all(np.abs(screen[:, :2]) <= 1.0)
    assert np.abs(screen[:, :2]).max() > 0.8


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


def test_srgb_encoding_matches_the_standard():
    # IEC 61966-2-1 reference points: 0 → 0, 0.0031308 → 0.04045 (the knee), 0.5 → 0.7354,
    # 1 → 1 (as 8-bit: 0, 10, 188, 255).
    np.testing.assert_array_equal(srgb_bytes(np.array([0.0, 0.0031308, 0.5, 1.0])),
                                  [0, 10, 188, 255])


@pytest.fixture(scope="module")
def fire_folder(tmp_path_factory):
    """An emitter run: frame 0 is empty, and its particles carry ``alpha`` and ``tint``."""
    out = tmp_path_factory.mktemp("fire")
    run_scene(load_scene("fire", ("simulation.frames=3",)), out)
    return out


def test_ply_names_no_colour_channel_it_is_not_and_keeps_vector_fields(fire_folder):
    from plyfile import PlyData

    export_run(fire_folder, ("ply",))
    frame = _frames(fire_folder)[2]
    vertex = PlyData.read(str(fire_folder / "export" / "ply" / "frame_000002.ply"))["vertex"]
    names = [p.name for p in vertex.properties]
    assert "alpha" not in names and "opacity" in names
    np.testing.assert_array_equal(vertex["opacity"], frame.arrays["alpha"])
    for k, axis in enumerate("xyz"):
        np.testing.assert_array_equal(vertex[f"tint_{axis}"], frame.arrays["tint"][:, k])


def test_vtu_read_by_meshio_and_pyvista_with_times_and_empty_frames(fire_folder):
    meshio = pytest.importorskip("meshio")
    pyvista = pytest.importorskip("pyvista")
    export_run(fire_folder, ("vtu",))
    frames = _frames(fire_folder)
    assert frames[0].arrays["position"].shape[0] == 0  # before the emitter's first batch
    for frame in frames:
        path = fire_folder / "export" / "vtu" / f"frame_{frame.index:06d}.vtu"
        mesh, grid = meshio.read(path), pyvista.read(path)
        n = frame.arrays["position"].shape[0]
        assert len(mesh.points) == grid.n_points == n
        assert float(grid.field_data["TimeValue"][0]) == frame.time
        if n:
            np.testing.assert_array_equal(np.ravel(mesh.point_data["id"]), frame.arrays["id"])
            np.testing.assert_array_equal(np.asarray(grid.point_data["tint"]),
                                          frame.arrays["tint"])


@pytest.fixture(scope="module")
def porous_folder(tmp_path_factory):
    """A fluid and a static porous body: two models in one stage."""
    out = tmp_path_factory.mktemp("soak")
    run_scene(load_scene("soak", ("simulation.frames=2", "fluid.spacing=0.02")), out)
    return out


@pytest.mark.slow  # 16 s (its fluid run); the USD camera and colour tests stay in CI
@pytest.mark.skipif(not usd_available(), reason="usd-core not installed")
def test_usd_is_one_valid_stage_with_a_prim_per_model(porous_folder):
    from pxr import Usd, UsdGeom, UsdValidation

    from motes.app.cli.common import stage_props

    export_run(porous_folder, ("usd",), props=stage_props(porous_folder))
    stage = Usd.Stage.Open(str(porous_folder / "export" / "motes.usdc"))
    paths = {str(p.GetPath()): p.GetTypeName() for p in stage.Traverse()}
    assert paths == {"/motes": "Xform", "/motes/particles": "Points", "/motes/porous": "Points",
                     "/motes/camera": "Camera", "/motes/tank": "BasisCurves",
                     "/motes/surfaces": "Scope", "/motes/surfaces/water": "Mesh",
                     "/motes/surfaces/porous_0": "Mesh", "/motes/surfaces/tank_walls": "Mesh",
                     "/motes/materials": "Scope",
                     "/motes/materials/water": "Material",
                     "/motes/materials/water/surface": "Shader"}
    registry = UsdValidation.ValidationRegistry()
    errors = UsdValidation.ValidationContext(registry.GetOrLoadAllValidators()).Validate(stage)
    assert [e.GetMessage() for e in errors] == []
    walls = UsdGeom.Mesh(stage.GetPrimAtPath("/motes/surfaces/tank_walls"))
    assert len(walls.GetFaceVertexCountsAttr().Get(0)) == 12  # soak's tank has a lid: 6 faces
    assert walls.GetPointsAttr().GetNumTimeSamples() == 1  # static: written once
    porous = UsdGeom.Points(stage.GetPrimAtPath("/motes/porous"))
    assert porous.GetPointsAttr().GetNumTimeSamples() == 1  # static: written once
    fluid = UsdGeom.Points(stage.GetPrimAtPath("/motes/particles"))
    for frame in _frames(porous_folder):
        time = Usd.TimeCode(frame.index)
        lower, upper = np.array(fluid.GetExtentAttr().Get(time))
        points = np.array(fluid.GetPointsAttr().Get(time))
        assert np.all(points >= lower) and np.all(points <= upper)
        np.testing.assert_allclose(np.array(porous.GetPointsAttr().Get(time)),
                                   frame.models["porous"]["position"], rtol=1e-6)
    assert stage.GetFramesPerSecond() == run_info(porous_folder)["fps"]


@pytest.mark.skipif(not usd_available(), reason="usd-core not installed")
def test_usd_refuses_ids_that_would_wrap(tmp_path):
    from motes.io.export_usd import write_usd
    from motes.io.runfile import FrameData

    frame = FrameData(index=0, time=0.0, arrays={
        "position": np.zeros((1, 3)), "velocity": np.zeros((1, 3)),
        "id": np.array([2**31], dtype=np.int64)})
    with pytest.raises(ValueError, match="2\\^31"):
        write_usd(tmp_path / "wrap.usdc", [frame], fps=24.0, dim=3)


@pytest.mark.skipif(not usd_available(), reason="usd-core not installed")
def test_a_failed_export_leaves_no_empty_folder(tmp_path, monkeypatch):
    import motes.io.export as export

    out = tmp_path / "run"
    run_scene(load_scene("bounce", ("simulation.frames=1",)), out)

    def broken(*_args, **_kwargs):
        raise ValueError("ids beyond 2^31")

    monkeypatch.setattr(export, "write_usd", broken)
    with pytest.raises(ValueError, match="ids beyond 2"):
        export_run(out, ("usd",))
    assert not (out / "export").exists()


@pytest.mark.skipif(not usd_available(), reason="usd-core not installed")
def test_usd_shows_the_scene_spheres(tmp_path):
    from pxr import Usd, UsdGeom

    from motes.app.cli.common import stage_props

    out = tmp_path / "cloth"
    run_scene(load_scene("cloth", ("simulation.frames=1",)), out)
    export_run(out, ("usd",), props=stage_props(out))
    stage = Usd.Stage.Open(str(out / "export" / "motes.usdc"))
    spheres = np.asarray(run_info(out)["spheres"]).reshape(-1, 4)
    assert len(spheres) == 1
    sphere = UsdGeom.Sphere(stage.GetPrimAtPath("/motes/spheres/sphere_0"))
    assert sphere.GetRadiusAttr().Get() == pytest.approx(spheres[0, 3])
    world = sphere.ComputeLocalToWorldTransform(Usd.TimeCode.Default()).ExtractTranslation()
    np.testing.assert_allclose(list(world), spheres[0, :3])
