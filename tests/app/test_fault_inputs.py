"""Inputs the schema used to accept and that then crashed, hung or were reported only after
the whole simulation (issue 22): each now ends at once with one line naming what is wrong,
exit code 2, no traceback and no output folder."""

from __future__ import annotations

import subprocess
import sys
import time
from importlib import resources
from pathlib import Path

import pytest

SOAK = Path(str(resources.files("motes.scene") / "builtin" / "soak.toml")).read_text()
TORUS = Path(str(resources.files("motes.scene") / "builtin" / "meshes" / "torus.obj")).read_text()


def _meshes(folder: Path) -> dict[str, str]:
    """Scenes whose porous mesh is broken, by case."""
    broken = {"truncated": TORUS[: len(TORUS) // 2],
              "not a mesh": "ply\nformat ascii 1.0\nelement vertex 3\n",
              "vertex far out": TORUS.replace("v 0.145000 0.000000 0.000000", "v 1e6 0 0", 1)}
    scenes = {}
    for case, text in broken.items():
        suffix = ".ply" if text.startswith("ply") else ".obj"
        mesh = folder / f"{case.replace(' ', '_')}{suffix}"
        mesh.write_text(text)
        scene = folder / f"{case.replace(' ', '_')}.toml"
        scene.write_text(SOAK.replace('"meshes/torus.obj"', f'"{mesh}"'))
        scenes[case] = str(scene)
    return scenes


OVERRIDES = {
    "unknown colormap": ("jelly", 'render.colormap="nope"', "render.colormap"),
    "unknown color_by": ("jelly", 'render.color_by="nope"', "render.color_by"),
    "dt of 1e-10": ("jelly", "simulation.dt=1e-10", "steps a frame"),
    "denormal dt": ("jelly", "simulation.dt=5e-324", "steps a frame"),
    "fluid max_step": ("dam-break-2d", "simulation.max_step=1e-12", "simulation.max_step"),
    "fluid spacing 1e-6": ("dam-break-2d", "fluid.spacing=1e-6", "fluid.spacing"),
    "emitter rate 1e15": ("fire", "emitters.0.rate=1e15", "emitters[0]"),
    "NaN in a life ramp": ("fire", "life.size=[[nan, 0.6], [1.0, 1.8]]", "life.size"),
    "Vicsek speed 1e308": ("vicsek", "speed=1e308", "half the box"),
}


def _run(args, cwd):
    start = time.monotonic()
    result = subprocess.run([sys.executable, "-m", "motes", *args], capture_output=True,
                            text=True, cwd=cwd, timeout=120)
    return result, time.monotonic() - start


def _refused(result, seconds, expected, out):
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in result.stderr, result.stderr
    assert expected in lines[0], lines[0]
    assert seconds < 60  # no hang: refused before any work
    assert not out.exists()


@pytest.mark.parametrize("case", sorted(OVERRIDES))
def test_bad_values_are_refused_before_the_run(case, tmp_path):
    scene, assignment, expected = OVERRIDES[case]
    out = tmp_path / "out"
    result, seconds = _run(["run", scene, "--set", assignment, "-o", str(out), "--frames", "2",
                            "--render", "none"], tmp_path)
    _refused(result, seconds, expected, out)


@pytest.mark.parametrize("case", ["truncated", "not a mesh", "vertex far out"])
def test_broken_meshes_are_refused(case, tmp_path):
    scene = _meshes(tmp_path)[case]
    out = tmp_path / "out"
    result, seconds = _run(["run", scene, "-o", str(out), "--frames", "1", "--render", "none"],
                           tmp_path)
    _refused(result, seconds, "mesh", out)
    if case != "vertex far out":  # validate reads the file too (filling it is the build's)
        check, _ = _run(["validate", scene], tmp_path)
        assert check.returncode == 2 and "porous[0].mesh" in check.stderr


def test_overlapping_fluid_blocks_are_refused(tmp_path):
    from motes.scene import load_scene

    text = load_scene("dam-break-2d").resolved_toml()
    scene = tmp_path / "two.toml"
    scene.write_text(text + "\n[[blocks]]\nlower = [0.1, 0.1]\nupper = [0.3, 0.3]\n")
    out = tmp_path / "out"
    result, seconds = _run(["run", str(scene), "-o", str(out), "--frames", "1",
                            "--render", "none"], tmp_path)
    _refused(result, seconds, "overlaps blocks[0]", out)


@pytest.mark.slow  # 20 s in CI
@pytest.mark.parametrize("scene, assignments, blown", [
    ("lj-melt", ("dt=0.5", "lattice.cells=4"), "etotal went from"),
])
def test_a_run_that_blows_up_stops_before_writing_the_bad_frame(scene, assignments, blown,
                                                                 tmp_path):
    from motes.io.runfile import read_frame, run_info

    out = tmp_path / "out"
    args = ["run", scene, "-o", str(out), "--render", "none", "--quiet"]
    for assignment in assignments:
        args += ["--set", assignment]
    result, _ = _run(args, tmp_path)
    assert result.returncode == 1, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "blew up" in lines[0] and blown in lines[0], result.stderr
    for index in range(int(run_info(out)["frame_count"])):  # every frame written is sane
        import numpy as np

        assert np.isfinite(read_frame(out, index).arrays["position"]).all()
