"""The USD export read by Blender itself (bpy 5.0): the frame range, one object per model and
per surface, the particle count and their ``id`` and colour attributes as run.h5 holds them,
and a fluid surface that is the frame's (a mesh sequence, not frame 0 held).

Runs where ``bpy`` is installed (``pip install --no-deps bpy==5.0.1 zstandard``: its wheel
pins numpy<2); skipped, saying so, elsewhere — CI does not install the 374 MB wheel.
"""

import numpy as np
import pytest

from motes.app.cli.common import stage_props
from motes.app.runner import run_scene
from motes.io.export import export_run
from motes.io.export_usd import usd_available
from motes.io.runfile import read_frame
from motes.scene import load_scene

blend = pytest.importorskip("motes.app.blend")
if not (blend.blender_available() and usd_available()):
    pytest.skip("bpy or usd-core is not installed (pip install --no-deps bpy==5.0.1 "
                "zstandard; pip install 'motes[usd]')", allow_module_level=True)


@pytest.fixture(scope="module")
def imported(tmp_path_factory):
    out = tmp_path_factory.mktemp("soak")
    run_scene(load_scene("soak", ("simulation.frames=2", "simulation.fps=100")), out)
    export_run(out, ("usd",), props=stage_props(out))
    bpy = blend._bpy()
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.wm.usd_import(filepath=str(out / "export" / "motes.usdc"))
    return out, bpy


def test_blender_imports_every_model_and_surface_over_the_runs_frames(imported):
    _, bpy = imported
    scene = bpy.context.scene
    assert (scene.frame_start, scene.frame_end) == (0, 2)
    names = {obj.name for obj in scene.objects}
    assert {"particles", "porous", "water", "porous_0", "camera"} <= names, names
    assert bpy.data.objects["water"].active_material.name == "water"  # the preview surface
    # Blender 5.0 ignores the stage's framesPerSecond: docs/runfile.md says to set it by
    # hand (motes blend does); this notices the day it no longer needs saying.
    assert scene.render.fps == 24


def test_particle_ids_and_colours_arrive_as_blender_attributes(imported):
    out, bpy = imported
    scene = bpy.context.scene
    scene.frame_set(1)
    frame = read_frame(out, 1)
    particles = bpy.data.objects["particles"].evaluated_get(bpy.context.evaluated_depsgraph_get())
    data = particles.data
    count = len(frame.arrays["position"])
    assert len(data.attributes["position"].data) == count
    ids = np.empty(count, dtype=np.int32)
    data.attributes["id"].data.foreach_get("value", ids)
    assert sorted(ids) == sorted(frame.arrays["id"])
    colors = np.empty(4 * count, dtype=np.float32)
    data.attributes["displayColor"].data.foreach_get("color", colors)
    np.testing.assert_allclose(np.sort(colors.reshape(-1, 4)[:, :3], axis=0),
                               np.sort(frame.arrays["color"], axis=0), atol=1e-6)


def test_the_water_surface_follows_the_frame(imported):
    from pxr import Usd, UsdGeom

    out, bpy = imported
    stage = Usd.Stage.Open(str(out / "export" / "motes.usdc"))
    points = UsdGeom.Mesh(stage.GetPrimAtPath("/motes/surfaces/water")).GetPointsAttr()
    scene = bpy.context.scene
    heights = []
    for index in (0, 2):
        scene.frame_set(index)
        water = bpy.data.objects["water"].evaluated_get(bpy.context.evaluated_depsgraph_get())
        shown = np.empty(3 * len(water.data.vertices), dtype=np.float32)
        water.data.vertices.foreach_get("co", shown)
        expected = np.array(points.Get(index), dtype=np.float32)
        np.testing.assert_allclose(np.sort(shown.reshape(-1, 3), axis=0),
                                   np.sort(expected, axis=0), atol=1e-6)
        heights.append(float(shown.reshape(-1, 3)[:, 2].mean()))
    assert heights[1] < heights[0]  # the splash falls: frame 2 is not frame 0 held
