"""One run per output folder, and faults that lose nothing (issue 22).

* Two ``motes run`` into one folder: the second refuses with one line, the first finishes
  intact.
* A folder holding a run is not silently reused: refused, or replaced with ``--force``
  (the old movie gone with it); a scene named ``..`` is refused.
* A resume killed during its first frame (after the index and before the frame) leaves a
  run.h5 listing only frames that exist, which resumes bit for bit.
* ``motes resume`` on a folder whose frames were deleted refuses, naming the file.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import time

import h5py
import numpy as np
import pytest

from motes.app.runner import resume_run, run_scene
from motes.io.lock import OutputBusyError, output_lock
from motes.io.runfile import RunFileWriter, read_frame, run_info
from motes.scene import load_scene

JELLY = ("simulation.checkpoint_every=4",)
"""A checkpoint every four frames (the fault tests below run ``bounce``, which is cheap,
where a slow first frame is not what they need)."""


def _motes(*args, cwd=None):
    return subprocess.Popen([sys.executable, "-m", "motes", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, cwd=cwd)


def _frames(out):
    return [read_frame(out, k) for k in range(int(run_info(out)["frame_count"]))]


def test_a_held_folder_refuses_a_second_writer(tmp_path):
    with (output_lock(tmp_path), pytest.raises(OutputBusyError, match="another motes process"),
          output_lock(tmp_path)):
        pass
    with output_lock(tmp_path):  # released: free again
        pass


@pytest.mark.slow  # 12 s (two processes); the folder lock's own refusal tests stay in CI
def test_two_runs_into_one_folder_the_second_refuses_the_first_finishes(tmp_path):
    out = tmp_path / "out"
    first = _motes("run", "jelly", "-o", str(out), "--frames", "120", "--render", "none",
                   "--quiet")
    deadline = time.monotonic() + 120
    while not (out / "run.h5").exists():  # the first is writing
        assert first.poll() is None and time.monotonic() < deadline, first.stderr.read()
        time.sleep(0.05)
    second = _motes("run", "bounce", "-o", str(out), "--render", "none", "--quiet")
    _, error = second.communicate(timeout=120)
    assert second.returncode == 2
    lines = error.strip().splitlines()
    assert len(lines) == 1 and "another motes process" in lines[0], error
    first.communicate(timeout=600)
    assert first.returncode == 0
    info = run_info(out)
    assert info["frame_count"] == 121 and 'name = "jelly"' in str(info["scene"])
    assert len(_frames(out)) == 121  # every frame it lists opens


@pytest.mark.slow  # 15 s in CI
def test_a_folder_holding_a_run_is_refused_or_replaced(tmp_path):
    out = tmp_path / "out"
    first = _motes("run", "bounce", "-o", str(out), "--frames", "2", "--render", "gif",
                   "--quiet")
    assert first.wait(timeout=300) == 0
    assert (out / "movie.gif").exists()
    again = _motes("run", "jelly", "-o", str(out), "--frames", "2", "--render", "none",
                   "--quiet")
    _, error = again.communicate(timeout=300)
    assert again.returncode == 2 and "holds a run already" in error and "--force" in error
    assert 'name = "bounce"' in str(run_info(out)["scene"])  # untouched
    forced = _motes("run", "jelly", "-o", str(out), "--frames", "2", "--render", "none",
                    "--quiet", "--force")
    assert forced.wait(timeout=300) == 0
    assert 'name = "jelly"' in str(run_info(out)["scene"])
    assert not (out / "movie.gif").exists()  # the old run's movie went with it


def test_a_scene_named_dot_dot_is_refused(tmp_path):
    scene = tmp_path / "up.toml"
    scene.write_text(load_scene("bounce").resolved_toml().replace('name = "bounce"',
                                                                  'name = ".."'))
    result = _motes("validate", str(scene), cwd=tmp_path)
    _, error = result.communicate(timeout=300)
    assert result.returncode == 2 and "name" in error and "Traceback" not in error


def test_a_resume_killed_in_its_first_frame_leaves_a_run_that_resumes_bit_for_bit(
        tmp_path, monkeypatch):
    loaded = load_scene("jelly", JELLY)
    run_scene(loaded, tmp_path / "whole", frames=10)
    out = tmp_path / "split"
    run_scene(loaded, out, frames=4)  # checkpoint at frame 4
    # Frames 5 and 6 were written (and listed) after it before the run was killed.
    with h5py.File(out / "run.h5", "a") as index:
        for k in (5, 6):
            shutil.copy(tmp_path / "whole" / "frames" / f"{k:06d}.h5", out / "frames")
            index["frames"][f"{k:06d}"] = h5py.ExternalLink(f"frames/{k:06d}.h5", "/frame")
        index.attrs["frame_count"] = 7
    assert len(_frames(out)) == 7

    def killed(*_args, **_kwargs):
        raise KeyboardInterrupt  # the second Ctrl-C (or SIGKILL) in the first frame

    with monkeypatch.context() as patch:
        patch.setattr(RunFileWriter, "write_arrays", killed)
        with pytest.raises(KeyboardInterrupt):
            resume_run(out, frames=10)
    listed = _frames(out)  # opens, and lists only frames that exist
    assert len(listed) == 5
    resume_run(out, frames=10)
    whole, split = _frames(tmp_path / "whole"), _frames(out)
    assert len(split) == 11
    for a, b in zip(whole, split, strict=True):
        assert a.time == b.time
        for name in a.arrays:
            np.testing.assert_array_equal(a.arrays[name], b.arrays[name], err_msg=name)


def test_resume_without_its_frames_refuses_naming_the_file(tmp_path):
    run_scene(load_scene("bounce", JELLY), tmp_path, frames=4)
    (tmp_path / "frames" / "000002.h5").unlink()
    with pytest.raises(FileNotFoundError, match=r"frame 2 .*frames/000002\.h5"):
        resume_run(tmp_path, frames=6)


def test_a_damaged_checkpoint_is_refused(tmp_path):
    run_scene(load_scene("bounce", JELLY), tmp_path, frames=4)
    path = tmp_path / "checkpoint.h5"
    data = bytearray(path.read_bytes())
    data[len(data) // 2] ^= 0x01  # one flipped bit, anywhere past the seal
    path.write_bytes(bytes(data))
    with pytest.raises(ValueError, match="damaged"):
        resume_run(tmp_path, frames=6)


def test_a_damaged_frame_is_an_error_not_other_numbers(tmp_path):
    run_scene(load_scene("bounce", JELLY), tmp_path, frames=2)
    path = tmp_path / "frames" / "000001.h5"
    with h5py.File(path) as file:
        offset = file["frame/position"].id.get_chunk_info(0).byte_offset
    data = bytearray(path.read_bytes())
    data[offset + 3] ^= 0x10
    path.write_bytes(bytes(data))
    with pytest.raises(OSError, match="filter returned failure"):  # Fletcher-32's check
        read_frame(tmp_path, 1)


@pytest.mark.slow  # 24 s in CI (a 3-D porous mesh scene compiles)
def test_resume_refuses_when_an_input_mesh_changed(tmp_path):
    from importlib import resources

    builtin = resources.files("motes.scene") / "builtin"
    mesh = tmp_path / "torus.obj"
    mesh.write_text((builtin / "meshes" / "torus.obj").read_text())
    scene = tmp_path / "soak.toml"
    scene.write_text((builtin / "soak.toml").read_text().replace('"meshes/torus.obj"',
                                                                  f'"{mesh}"'))
    out = tmp_path / "out"
    run_scene(load_scene(scene, ("fluid.spacing=0.02",)), out, frames=2)
    mesh.write_text(mesh.read_text().replace("v 0.145000", "v 0.146000", 1))
    with pytest.raises(ValueError, match=r"torus\.obj: changed since the run started"):
        resume_run(out, frames=3)


def test_sigterm_stops_at_a_frame_boundary_with_a_checkpoint(tmp_path):
    import signal

    out = tmp_path / "out"
    process = _motes("run", "jelly", "-o", str(out), "--frames", "3000", "--render", "none",
                     "--quiet")
    try:
        deadline = time.monotonic() + 120
        while not (out / "frames").exists() or len(list((out / "frames").glob("*.h5"))) < 3:
            assert process.poll() is None and time.monotonic() < deadline
            time.sleep(0.1)
        process.send_signal(signal.SIGTERM)
        _, error = process.communicate(timeout=120)
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode == 130 and "motes resume" in error and "Traceback" not in error
    done = int(run_info(out)["frame_count"]) - 1
    resume_run(out, frames=done + 2)  # the checkpoint is the last frame's
    assert int(run_info(out)["frame_count"]) == done + 3


@pytest.mark.slow  # 16 s (CI time)
def test_ctrl_c_during_render_is_one_line_and_leaves_no_movie(tmp_path):
    import signal

    run_scene(load_scene("jelly"), tmp_path / "run", frames=40)
    movie = tmp_path / "movie.mp4"
    process = _motes("render", str(tmp_path / "run"), "-o", str(movie), "--width", "1920",
                     "--height", "1080")
    deadline = time.monotonic() + 60
    while not list(tmp_path.glob(".movie.partial*")):  # wait until it is drawing frames
        if process.poll() is not None or time.monotonic() > deadline:
            break
        time.sleep(0.05)
    process.send_signal(signal.SIGINT)
    _, error = process.communicate(timeout=60)
    if process.returncode == 0:
        pytest.skip("the movie was finished before the interrupt arrived")
    assert process.returncode == 130
    assert error.strip().splitlines() == [
        "motes: error: interrupted; no movie written (the run is untouched)"]
    assert not movie.exists() and not list(tmp_path.glob(".movie.partial*"))
