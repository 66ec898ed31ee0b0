"""Bad input: one line, no traceback, a non-zero exit code, and nothing half-written."""

import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

GOOD = textwrap.dedent("""\
    name = "tiny"
    dim = 2
    [simulation]
    dt = 0.01
    frames = 3
    [[particles]]
    kind = "box"
    count = 20
    lower = [0.0, 0.0]
    upper = [1.0, 1.0]
    [[forces]]
    type = "gravity"
    acceleration = [0.0, -9.81]
    [[colliders]]
    type = "box"
    lower = [0.0, 0.0]
    upper = [1.0, 1.0]
    """)


def _motes(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "motes", *args], capture_output=True,
                          text=True, cwd=cwd, timeout=300)


def _scene(tmp_path, text):
    path = tmp_path / "scene.toml"
    path.write_text(text)
    return str(path)


CASES = {
    "malformed TOML": (GOOD + "[[particles\n", "malformed TOML"),
    "unknown key": (GOOD.replace("count = 20", "count = 20\ncolour = 1"), "unknown key"),
    "unknown top-level key": ("speed = 3\n" + GOOD, "speed: unknown key"),
    "wrong type": (GOOD.replace("count = 20", 'count = "many"'), "particles[0].count"),
    "NaN": (GOOD.replace("dt = 0.01", "dt = nan"), "simulation.dt"),
    "infinite": (GOOD.replace("[0.0, -9.81]", "[0.0, -inf]"), "forces[0].acceleration"),
    "negative count": (GOOD.replace("count = 20", "count = -5"), "particles[0].count"),
    "zero count": (GOOD.replace("count = 20", "count = 0"), "particles[0].count"),
    "count over budget": (GOOD.replace("count = 20", "count = 9000000000"), "budget"),
    "negative mass": (GOOD.replace("count = 20", "count = 20\nmass = -1.0"), "mass"),
    "dt zero": (GOOD.replace("dt = 0.01", "dt = 0.0"), "simulation.dt"),
    "restitution above one": (GOOD + "restitution = 1.5\n", "colliders[0].restitution"),
    "unknown method": (GOOD.replace("dt = 0.01", 'dt = 0.01\nmethod = "rk9"'), "rk9"),
    "fixed step without dt": (GOOD.replace("dt = 0.01", ""), "needs dt"),
    "wrong dimension": (GOOD.replace("lower = [0.0, 0.0]\nupper = [1.0, 1.0]\n[[forces]]",
                                     "lower = [0.0, 0.0, 0.0]\nupper = [1.0, 1.0]\n[[forces]]"),
                        "3 components" if False else "must have 2 components"),
    "unknown force type": (GOOD.replace('type = "gravity"', 'type = "magnetism"'), "magnetism"),
    "spring index out of range": (GOOD + '[[forces]]\ntype = "springs"\npairs = [[0, 99]]\n'
                                  'stiffness = 1.0\n', "out of range"),
    "box upside down": (GOOD.replace("upper = [1.0, 1.0]\n[[forces]]",
                                     "upper = [-1.0, 1.0]\n[[forces]]"), "lower must be below"),
    "odd width": (GOOD + "[render]\nwidth = 641\n", "render.width"),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_scene_gives_one_line_exit_2_and_writes_nothing(case, tmp_path):
    text, expected = CASES[case]
    scene = _scene(tmp_path, text)
    out = tmp_path / "out"
    result = _motes("run", scene, "-o", str(out), "--quiet")
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("motes: error: ")
    assert expected in lines[0]
    assert "Traceback" not in result.stderr
    assert not out.exists()


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["run", "no-such-scene"], "no such scene"),
        (["run", "missing.toml"], "no such scene file"),
        (["run", "jelly", "--frames", "0"], "--frames"),
        (["run", "jelly", "--set", "simulation.dt"], "key.path=value"),
        (["run", "jelly", "--set", "colliders.7.restitution=0.5"], "does not exist"),
        (["run", "jelly", "--seed", "-3"], "--seed"),
        (["run", "jelly", "--export", "obj"], "unknown format"),
        (["run", "jelly", "--threads", "99"], "--threads"),
        (["render", "nowhere"], "no run.h5"),
        (["resume", "nowhere"], "no checkpoint.h5"),
        (["validate", "jelly", "--set", "simulation.fps=-1"], "simulation.fps"),
    ],
)
def test_bad_arguments_give_one_line_and_non_zero_exit(args, expected, tmp_path):
    result = _motes(*args, cwd=tmp_path)
    assert result.returncode != 0
    assert "Traceback" not in result.stderr
    assert expected in result.stderr.strip().splitlines()[-1]
    assert not (tmp_path / "motes-out").exists()


def test_unwritable_output_folder(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    result = _motes("run", _scene(tmp_path, GOOD), "-o", str(blocker / "out"), "--quiet")
    assert result.returncode == 2
    assert len(result.stderr.strip().splitlines()) == 1
    assert "cannot write" in result.stderr


def test_scene_that_blows_up_mid_run_keeps_finished_frames_only(tmp_path):
    text = GOOD.replace('type = "gravity"\nacceleration = [0.0, -9.81]',
                        'type = "springs"\npairs = [[0, 1]]\nrest_length = 0.0\nstiffness = 1e9') \
        .replace("frames = 3", "frames = 60").split("[[colliders]]")[0]
    out = tmp_path / "out"
    result = _motes("run", _scene(tmp_path, text), "-o", str(out), "--quiet")
    assert result.returncode == 1
    assert "blew up" in result.stderr and len(result.stderr.strip().splitlines()) == 1
    assert not list(out.glob("**/*.partial*")) and not list(out.glob("**/.*partial*"))
    assert not (out / "movie.mp4").exists()
    import h5py

    with h5py.File(out / "run.h5") as run:
        frames = sorted(run["frames"])
        assert frames and all(run["frames"][name]["position"].shape == (20, 2) for name in frames)


def test_validate_and_show_and_scenes_and_schema(tmp_path):
    assert _motes("validate", _scene(tmp_path, GOOD)).stdout.startswith("ok:")
    shown = _motes("show", "jelly").stdout
    assert 'name = "jelly"' in shown and "[simulation]" in shown
    listing = _motes("scenes").stdout
    assert "jelly" in listing and "bounce" in listing
    assert '"properties"' in _motes("schema").stdout


def test_help_is_quick_to_import():
    code = ("import time, sys; t = time.perf_counter(); import motes.app.cli; "
            "print(time.perf_counter() - t); print('numba' in sys.modules)")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    _seconds, numba_loaded = result.stdout.split()
    assert numba_loaded == "False"


def test_module_entry_point_exists():
    assert (Path(__file__).parents[2] / "src" / "motes" / "__main__.py").exists()


@pytest.mark.parametrize("args, expected", [
    (["run", "jelly", "--format", "png"], "No such option: --format"),
    (["no-such-command"], "No such command"),
    (["resume"], "Missing argument"),
    (["run", "jelly", "--frames", "many"], "--frames"),
])
def test_command_line_mistakes_are_one_line_not_a_box(args, expected, tmp_path):
    result = _motes(*args, cwd=tmp_path)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("motes: error: ") and expected in lines[0]
    assert "--help" in lines[0]


def test_messages_keep_their_quotes_and_name_what_failed(tmp_path):
    # A KeyError's message printed without the quotes str() adds, and none stripped from
    # inside a message ('nope' stays 'nope').
    result = _motes("run", "jelly", "--set", 'render.color_by="nope"', "-o",
                    str(tmp_path / "out"), "--frames", "1", "--render", "none", cwd=tmp_path)
    line = result.stderr.strip().splitlines()[-1]
    assert "'nope'" in line and not line.endswith("'")
