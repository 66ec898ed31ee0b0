"""A run's scenery: which parts become surfaces, and that each surface is where the
simulated samples or nodes say it is (poses, ids, rows), for the built-in scenes."""

import numpy as np
import pytest

from motes.app.runner import run_scene
from motes.geometry.mesh import TriangleMesh, inside
from motes.io.runfile import read_frame
from motes.render.camera import frame_bounds
from motes.render.movie import MovieSettings, render_still
from motes.scene import load_scene
from motes.scene.scenery import run_scenery, scenery_factory

EYE = np.array([-3.0, -4.0, 2.5])
QUICK = ("simulation.frames=1", "simulation.fps=200")


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Short runs of the built-in scenes with surfaces, made once for the module."""
    made = {}

    def run(name, overrides=QUICK):
        if name not in made:
            out = tmp_path_factory.mktemp(name)
            run_scene(load_scene(name, overrides), out)
            made[name] = out
        return made[name]

    return run


def test_a_particle_cloth_is_one_sheet_over_its_nodes_by_id(runs):
    out = runs("cloth", ("simulation.frames=1",))
    scenery = run_scenery(out, EYE)
    frame = read_frame(out, 1)
    (layer,) = scenery.layers(frame)
    assert layer.triangles.shape == (2 * 39 * 39, 3)  # the 40 × 40 grid's cells, halved
    by_id = frame.arrays["position"][np.argsort(frame.arrays["id"])]
    assert np.array_equal(layer.vertices, by_id)
    assert not scenery.spheres(frame).any()  # every particle is a node of the sheet


def test_rigid_bodies_are_drawn_where_their_samples_are(runs):
    # The samples the fluid sees are placed by the simulation (x + R s); the drawn mesh by
    # the stored pose through the quaternion. Each body's samples must lie inside its own
    # drawn mesh (a polygonal sphere or drum sags inside the true one by under 1 % of its
    # radius; the samples sit half a spacing in from the surface).
    out = runs("floating-objects")
    scenery = run_scenery(out, EYE)
    frame = read_frame(out, 1)
    solids = {solid.posed: layer for solid, layer in
              zip(scenery.solids, scenery.layers(frame)[1:], strict=False)}
    assert set(solids) == {"crate", "ball", "drum", "granite"}
    for name, layer in solids.items():
        mesh = TriangleMesh(vertices=layer.vertices, triangles=layer.triangles)
        samples = frame.models[name]["position"]
        assert inside(mesh, samples).mean() > 0.99, name
    assert scenery.hidden >= {"crate", "ball", "drum", "granite"}
    assert not scenery.spheres(frame).any()  # the fluid is its surface


def test_a_porous_towel_is_a_sheet_over_the_cloth_model_and_water_is_drawn_last(runs):
    out = runs("towel")
    scenery = run_scenery(out, EYE)
    frame = read_frame(out, 1)
    sheets = [layer for layer in scenery.layers(frame) if len(layer.vertices) == 345]
    (sheet,) = sheets
    assert np.array_equal(sheet.vertices, frame.models["cloth"]["position"])
    assert np.array_equal(sheet.colors, frame.models["cloth"]["color"])
    dry = frame.models["cloth_water"]["saturation"] == 0.0
    assert dry.any() and np.ptp(sheet.gloss[dry]) == 0  # gloss grows only with water
    assert scenery.hidden >= {"cloth"}
    assert scenery.layers(frame)[-1].material == "water"


def test_shaded_runs_draw_surfaces_and_spheres_mode_keeps_the_spheres(runs):
    out = runs("soak")
    settings = MovieSettings(width=160, height=90)
    shaded = render_still(out, settings, scenery=scenery_factory(out))
    spheres = render_still(out, MovieSettings(width=160, height=90, mode="spheres"),
                           scenery=scenery_factory(out))
    plain = render_still(out, settings)
    assert np.array_equal(spheres, plain)
    assert not np.array_equal(shaded, plain)


def test_two_dimensional_runs_have_no_scenery(runs):
    out = runs("dam-break-2d")
    assert run_scenery(out, EYE) is None
    camera = frame_bounds(np.array([[0.0, 0, 0], [1, 1, 0]]), 2, 64, 64)
    assert scenery_factory(out)(camera) is None


def test_render_writes_a_supersampled_still_and_refuses_a_frame_it_lacks(runs):
    from typer.testing import CliRunner

    from motes.app.cli import app

    out = runs("soak")
    runner = CliRunner()
    result = runner.invoke(app, ["render", str(out), "--frame", "-1", "--supersample", "2",
                                 "--width", "64", "--height", "48"])
    assert result.exit_code == 0, result.output
    import imageio.v3 as iio

    assert iio.imread(out / "still_000001.png").shape == (48, 64, 3)
    assert not list(out.glob("*.partial"))
    for args, expected in ((["--frame", "7"], "frames 0 to 1"),
                           (["--supersample", "9"], "--supersample")):
        bad = runner.invoke(app, ["render", str(out), *args])
        assert bad.exit_code == 2 and expected in bad.output, bad.output
        assert len(bad.output.strip().splitlines()) == 1


def test_usd_export_holds_every_surface_as_a_time_sampled_mesh(runs):
    pytest.importorskip("pxr")
    from pxr import Usd, UsdGeom, UsdShade
    from typer.testing import CliRunner

    from motes.app.cli import app
    from motes.surface.mesh import SurfaceMesh

    out = runs("soak")
    result = CliRunner().invoke(app, ["export", str(out), "--format", "usd"])
    assert result.exit_code == 0, result.output
    stage = Usd.Stage.Open(str(out / "export" / "motes.usdc"))
    water = UsdGeom.Mesh(stage.GetPrimAtPath("/motes/surfaces/water"))
    ring = UsdGeom.Mesh(stage.GetPrimAtPath("/motes/surfaces/porous_0"))
    assert water and ring
    for frame in (0, 1):
        points = np.array(water.GetPointsAttr().Get(frame))
        indices = np.array(water.GetFaceVertexIndicesAttr().Get(frame)).reshape(-1, 3)
        assert set(water.GetFaceVertexCountsAttr().Get(frame)) == {3}
        report = SurfaceMesh(points.astype(float), indices).edge_report()
        assert report["boundary"] == 0 and report["non_manifold"] == 0, frame
    scenery = run_scenery(out, EYE)
    (torus,) = [layer for layer in scenery.layers(read_frame(out, 1))
                if layer.name == "porous_0"]
    assert np.allclose(np.array(ring.GetPointsAttr().Get(1)), torus.vertices, atol=1e-6)
    material, _ = UsdShade.MaterialBindingAPI(water.GetPrim()).ComputeBoundMaterial()
    shader = UsdShade.Shader(stage.GetPrimAtPath(material.GetPath().AppendChild("surface")))
    assert shader.GetInput("ior").Get() == pytest.approx(1.33)


def test_a_moving_sphere_is_a_mesh_that_goes_where_its_samples_go(tmp_path):
    """A keyframed ``[[spheres]]`` obstacle (3-D) is drawn and exported as a mesh on its
    keyframes; the simulation moves its boundary samples by the same keys, so the mesh must
    move as the samples' centre does, frame by frame."""
    pytest.importorskip("pxr")
    from pxr import Usd, UsdGeom

    from motes.app.cli.common import stage_props
    from motes.io.export import export_run

    out = tmp_path / "stir"
    sphere = ("spheres=[{center = [0.8, 0.0, 0.5], radius = 0.2, "
              "motion = [[0.0, [0.0, 0.0, 0.0]], [0.1, [0.3, 0.0, 0.1]]]}]")
    run_scene(load_scene("dam-break-3d", ("fluid.spacing=0.1", "simulation.frames=3",
                                          "simulation.fps=30", sphere)), out)
    export_run(out, ("usd",), props=stage_props(out))
    stage = Usd.Stage.Open(str(out / "export" / "motes.usdc"))
    mesh = UsdGeom.Mesh(stage.GetPrimAtPath("/motes/surfaces/sphere_0"))
    assert mesh
    drawn = [np.array(mesh.GetPointsAttr().Get(i), dtype=float).mean(axis=0) for i in range(4)]
    simulated = [read_frame(out, i).models["sphere_0"]["position"].mean(axis=0)
                 for i in range(4)]
    np.testing.assert_allclose(np.subtract(drawn, drawn[0]),
                               np.subtract(simulated, simulated[0]), atol=1e-6)
    assert np.linalg.norm(drawn[-1] - drawn[0]) > 0.3  # it did move
