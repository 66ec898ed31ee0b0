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
