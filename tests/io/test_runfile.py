"""run.h5 read back: whole frames, and only the arrays asked for (what the viewer streams)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from motes.io.runfile import RunFileWriter, read_arrays, read_frame, run_info
from motes.state import FieldSpec, Particles


@pytest.fixture
def run(tmp_path: Path) -> Path:
    rng = np.random.default_rng(7)
    particles = Particles(3, fields={"temperature": FieldSpec()})
    particles.add(rng.random((5, 3)), rng.random((5, 3)), temperature=rng.random(5))
    writer = RunFileWriter(tmp_path, {"dim": 3, "fps": 30.0})
    for index in range(3):
        particles.position[:] += 0.1
        models = {"porous": {"position": rng.random((4, 3)), "saturation": rng.random(4)}}
        writer.write(index, 0.5 * index, particles, step=10 * index, models=models)
    return tmp_path


def test_frames_read_back_whole(run):
    assert run_info(run)["frame_count"] == 3
    frame = read_frame(run, 2)
    assert frame.time == 1.0
    assert {"position", "velocity", "mass", "id", "temperature"} <= set(frame.arrays)
    assert set(frame.models["porous"]) == {"position", "saturation"}


def test_read_arrays_returns_just_the_arrays_asked_for(run):
    frame = read_frame(run, 1)
    time, arrays = read_arrays(run, 1, ("position", "temperature", "absent"))
    assert time == frame.time and set(arrays) == {"position", "temperature"}
    for name, values in arrays.items():
        np.testing.assert_array_equal(values, frame.arrays[name])
    time, arrays = read_arrays(run, 1, ("saturation",), model="porous")
    np.testing.assert_array_equal(arrays["saturation"], frame.models["porous"]["saturation"])


def test_read_arrays_of_a_missing_model_raises_key_error(run):
    with pytest.raises(KeyError, match="cloth"):
        read_arrays(run, 0, ("position",), model="cloth")


def test_datasets_carry_their_units(run):
    import h5py

    with h5py.File(run / "run.h5") as file:
        frame = file["frames"]["000000"]
        assert frame["position"].attrs["units"] == "m"
        assert frame["velocity"].attrs["units"] == "m/s"


def test_a_run_h5_without_its_frames_names_the_missing_file(run, tmp_path):
    import shutil

    alone = tmp_path / "alone"
    alone.mkdir()
    shutil.copy(run / "run.h5", alone / "run.h5")
    with pytest.raises(FileNotFoundError, match=r"frames/000000\.h5.*motes pack"):
        read_frame(alone, 0)


def test_a_packed_run_stands_alone(run, tmp_path):
    from motes.io.runfile import pack_run

    packed = tmp_path / "packed"
    packed.mkdir()
    pack_run(run, packed / "run.h5")
    assert run_info(packed) == run_info(run)
    for index in range(int(run_info(run)["frame_count"])):
        a, b = read_frame(run, index), read_frame(packed, index)
        assert a.time == b.time and a.arrays.keys() == b.arrays.keys()
        for name in a.arrays:
            np.testing.assert_array_equal(a.arrays[name], b.arrays[name])


def test_diagnostics_rows_are_appended_and_a_resume_keeps_its_rows(tmp_path):
    from motes.io.diagnostics import DiagnosticsWriter

    path = tmp_path / "diagnostics.csv"
    writer = DiagnosticsWriter(path)
    for frame in range(5):
        writer.add({"frame": frame, "energy": 0.1 * frame})
    assert path.read_text().splitlines()[1:] == [f"{k},{0.1 * k!r}" for k in range(5)]
    resumed = DiagnosticsWriter(path, keep_frames=3)  # resuming from frame 2
    resumed.add({"frame": 3, "energy": 9.0})
    assert path.read_text().splitlines() == ["frame,energy", "0,0.0", "1,0.1",
                                             f"2,{0.2!r}", "3,9.0"]


def test_a_reader_waits_out_a_writers_lock(tmp_path):
    """A run being written holds run.h5's lock for moments; readers (the viewer following
    a live run) try again instead of failing, and give up with HDF5's error after their
    attempts."""
    import subprocess
    import sys
    import time

    import h5py

    from motes.io.runfile import open_run, run_info

    with h5py.File(tmp_path / "run.h5", "w") as file:
        file.attrs["frame_count"] = 3
    holder = subprocess.Popen([sys.executable, "-c", (
        "import h5py, sys, time\n"
        f"f = h5py.File({str(tmp_path / 'run.h5')!r}, 'r+')\n"
        "print('held', flush=True)\n"
        "time.sleep(1.0)\n")], stdout=subprocess.PIPE)
    try:
        assert holder.stdout is not None and holder.stdout.readline() == b"held\n"
        with pytest.raises(OSError, match="unable to lock file"):
            open_run(tmp_path, attempts=1)
        started = time.perf_counter()
        assert run_info(tmp_path)["frame_count"] == 3  # after the holder lets go
        assert time.perf_counter() - started > 0.1
    finally:
        holder.wait(timeout=30)
