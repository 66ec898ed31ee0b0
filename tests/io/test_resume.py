"""Checkpoints: a resumed run is bit-for-bit the uninterrupted one, with 1 and 2 threads;
a run killed with SIGKILL leaves run.h5 readable with every finished frame."""

import os
import signal
import subprocess
import sys
import time

import h5py
import numba
import numpy as np
import pytest

from motes.app.runner import resume_run, run_scene
from motes.io.runfile import read_frame, run_info
from motes.scene import builtin_scenes, load_scene
from tests.conftest import SHORT


def _frames(out):
    count = int(run_info(out)["frame_count"])
    return [read_frame(out, i) for i in range(count)]


@pytest.mark.parametrize("method", ["rk4", "rk45", "verlet", "backward_euler"])
def test_resume_is_bit_for_bit_with_one_and_two_threads(method, tmp_path):
    overrides = (f"simulation.method={method}", "simulation.checkpoint_every=3",
                 "simulation.frames=9")
    loaded = load_scene("jelly", overrides)
    previous = numba.get_num_threads()
    try:
        numba.set_num_threads(2)
        run_scene(loaded, tmp_path / "whole")
        numba.set_num_threads(2)
        run_scene(loaded, tmp_path / "split", frames=4)  # checkpoint written at frame 4
        numba.set_num_threads(1)
        resume_run(tmp_path / "split", frames=9)
    finally:
        numba.set_num_threads(previous)
    whole, split = _frames(tmp_path / "whole"), _frames(tmp_path / "split")
    assert len(whole) == len(split) == 10
    for a, b in zip(whole, split, strict=True):
        assert a.time == b.time
        assert a.arrays.keys() == b.arrays.keys()
        for name in a.arrays:
            np.testing.assert_array_equal(a.arrays[name], b.arrays[name], err_msg=name)


@pytest.mark.parametrize("name", sorted(builtin_scenes()))
def test_every_builtin_scene_resumes_bit_for_bit(name, resumes_bit_for_bit):
    """Run 2 frames, resume to 4 on another thread count: exactly the straight 4 frames.

    Neighbour lists are rebuilt on restore where the straight run built them (a list built
    elsewhere holds the same pairs in another order: droplets, flock and lj-melt differed
    by 1e-16 to 1e-13 before)."""
    resumes_bit_for_bit(name, SHORT[load_scene(name).scene.model])


def test_resume_with_emitters_is_bit_for_bit(resumes_bit_for_bit):
    """Emitter generators and carries are checkpointed, so births continue identically."""
    resumes_bit_for_bit("fountain", ("emitters[0].rate=3000",), split=4, total=8)


def test_lists_kept_between_rebuild_decisions_resume_bit_for_bit(resumes_bit_for_bit):
    """``neighbor_every``: the steps since the last build are checkpointed, so a resumed run
    rebuilds at the step the straight one does (the split falls between two decisions)."""
    resumes_bit_for_bit("lj-melt", ("lattice.cells=6", "steps=40", "thermo_every=5",
                                    "neighbor_every=7", "neighbor_check=false"), split=3,
                        total=8)


def test_ids_appear_in_one_contiguous_run_of_frames(tmp_path):
    loaded = load_scene("fountain", ("simulation.frames=40", "emitters[0].rate=2000",
                                     "emitters[0].lifetime=0.4",
                                     "emitters[0].lifetime_variation=0.2"))
    run_scene(loaded, tmp_path)
    frames_of: dict[int, list[int]] = {}
    for frame in _frames(tmp_path):
        for particle in frame.arrays["id"].tolist():
            frames_of.setdefault(particle, []).append(frame.index)
    assert len(frames_of) > 1000
    for seen in frames_of.values():
        assert seen == list(range(seen[0], seen[-1] + 1))


def test_fused_path_is_thread_count_independent(tmp_path):
    loaded = load_scene("bounce", ("simulation.frames=2", "particles[0].count=3000"))
    previous = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        run_scene(loaded, tmp_path / "one")
        numba.set_num_threads(2)
        run_scene(loaded, tmp_path / "two")
    finally:
        numba.set_num_threads(previous)
    for a, b in zip(_frames(tmp_path / "one"), _frames(tmp_path / "two"), strict=True):
        np.testing.assert_array_equal(a.arrays["position"], b.arrays["position"])


@pytest.mark.slow
def test_sigkill_leaves_every_finished_frame_readable(tmp_path):
    out = tmp_path / "killed"
    process = subprocess.Popen(
        [sys.executable, "-m", "motes", "run", "bounce", "-o", str(out), "--render", "none",
         "--quiet", "--set", "simulation.frames=400", "--set", "simulation.checkpoint_every=2"],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 240
        while time.monotonic() < deadline:
            time.sleep(0.2)
            frames = out / "frames"
            if frames.exists() and len(list(frames.glob("0*.h5"))) >= 6:
                break
        else:
            pytest.fail("the run produced no frames in time")
        time.sleep(0.37)  # land somewhere inside a later frame
        os.kill(process.pid, signal.SIGKILL)
        process.wait(timeout=30)
    finally:
        if process.poll() is None:
            process.kill()
    with h5py.File(out / "run.h5", "r") as run:
        count = int(run.attrs["frame_count"])
        assert count >= 6
        assert sorted(run["frames"]) == [f"{i:06d}" for i in range(count)]
        for name in run["frames"]:
            group = run["frames"][name]
            assert group["position"].shape == (60000, 3)
            assert np.isfinite(group["position"][...]).all()
    # The checkpoint survived too, and the run continues from it.
    result = subprocess.run(
        [sys.executable, "-m", "motes", "resume", str(out), "--frames", str(count + 2),
         "--render", "none", "--quiet"], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    assert int(run_info(out)["frame_count"]) == count + 3


def test_ctrl_c_stops_at_a_frame_boundary_with_a_checkpoint(tmp_path):
    out = tmp_path / "interrupted"
    process = subprocess.Popen(
        [sys.executable, "-m", "motes", "run", "jelly", "-o", str(out), "--render", "none",
         "--set", "simulation.frames=3000", "--set", "simulation.checkpoint_every=1000"],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 240
        while time.monotonic() < deadline:
            time.sleep(0.2)
            if (out / "frames").exists() and len(list((out / "frames").glob("0*.h5"))) >= 3:
                break
        process.send_signal(signal.SIGINT)
        _, stderr = process.communicate(timeout=60)
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode == 130
    assert "motes resume" in stderr and "Traceback" not in stderr
    frames = int(run_info(out)["frame_count"])
    assert frames < 3001
    state = h5py.File(out / "checkpoint.h5", "r")
    with state:
        assert json_frame(state) == frames - 1


def json_frame(checkpoint):
    import json

    return int(json.loads(checkpoint["world"].attrs["frame"]))
