"""``motes blend``: the .blend opens with bpy, with the run's frame rate and range, one
object per surface per frame visible only at its frame, and a Cycles frame renders."""

import numpy as np
import pytest
from typer.testing import CliRunner

from motes.app.cli import app
from motes.app.runner import run_scene
from motes.render.movie import MovieSettings
from motes.scene import load_scene

blend = pytest.importorskip("motes.app.blend")
if not blend.blender_available():
    pytest.skip("bpy is not installed (pip install --no-deps bpy==5.0.1 zstandard; its wheel "
                "pins numpy<2, so it is not a pip extra)", allow_module_level=True)


@pytest.fixture(scope="module")
def soak(tmp_path_factory):
    out = tmp_path_factory.mktemp("soak")
    run_scene(load_scene("soak", ("simulation.frames=2", "simulation.fps=100")), out)
    return out


def test_the_blend_has_the_runs_rate_range_and_one_mesh_per_frame(soak, tmp_path):
    target = tmp_path / "shot.blend"
    summary = blend.write_blend(soak, target, MovieSettings(width=64, height=48))
    assert summary.sequences == {"water": 3, "porous_0": 3}
    bpy = blend._bpy()
    bpy.ops.wm.open_mainfile(filepath=str(target))
    scene = bpy.context.scene
    assert scene.render.fps / scene.render.fps_base == pytest.approx(100.0)
    assert (scene.frame_start, scene.frame_end) == (0, 2)
    names = {obj.name for obj in scene.objects}
    assert {"camera", "sun", "tank"} <= names
    assert {f"water_{k:06d}" for k in range(3)} <= names
    for k in range(3):
        scene.frame_set(k)
        shown = {o.name for o in scene.objects if o.name.startswith("water")
                 and not o.hide_render}
        assert shown == {f"water_{k:06d}"}
    water = bpy.data.objects["water_000001"].data
    assert {len(p.vertices) for p in water.polygons} == {3}
    assert water.materials[0].node_tree.nodes["Principled BSDF"].inputs["IOR"] \
        .default_value == pytest.approx(1.33)


def test_a_cycles_movie_renders(soak, tmp_path):
    target = tmp_path / "shot.blend"
    blend.write_blend(soak, target, MovieSettings(width=64, height=48), frames=range(1, 3))
    movie = blend.render_blend(target, tmp_path, fps=100.0, samples=1)
    import imageio_ffmpeg

    reader = imageio_ffmpeg.read_frames(str(movie))
    meta = next(reader)
    frames = [np.frombuffer(f, dtype=np.uint8) for f in reader]
    assert meta["size"] == (64, 48) and len(frames) == 2
    assert frames[0].std() > 5  # a picture, not a blank frame


def test_two_dimensional_runs_have_no_blender_scene(tmp_path):
    run_scene(load_scene("dam-break-2d", ("simulation.frames=1",)), tmp_path)
    result = CliRunner().invoke(app, ["blend", str(tmp_path), "-q"])
    assert result.exit_code == 2 and "2-D" in result.output
    assert not (tmp_path / "shot.blend").exists()
