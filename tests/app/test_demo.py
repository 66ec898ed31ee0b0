"""`motes demo`, the README's main job, writes a playable H.264 movie."""

from typer.testing import CliRunner

from motes.app.cli import app
from motes.app.cli.runs import DEMO_SCENE
from motes.scene import builtin_scenes


def test_demo_scene_is_a_builtin():
    assert DEMO_SCENE in builtin_scenes()


def test_demo_writes_movie_mp4(tmp_path):
    result = CliRunner().invoke(app, ["demo", "-o", str(tmp_path), "--frames", "3", "--quiet"])
    assert result.exit_code == 0, result.output
    import imageio_ffmpeg

    reader = imageio_ffmpeg.read_frames(str(tmp_path / "movie.mp4"))
    meta = next(reader)
    assert meta["codec"] == "h264"
    assert sum(1 for _ in reader) == 4  # frame 0 and three simulated frames
    for name in ("run.h5", "diagnostics.csv", "checkpoint.h5"):
        assert (tmp_path / name).exists()
