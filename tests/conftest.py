"""Fixtures shared by the whole suite."""

from __future__ import annotations

import os

# Two test workers share two cores, each running Numba's OpenMP threads. OpenMP threads
# spin after each parallel loop while waiting for the next, taking the core from the other
# worker's threads. Then every small parallel loop there waits a scheduler slice, and a
# test of many tiny steps (2,500 RK4 steps of a small cloth) took 160 s instead of 1.
# Passive threads sleep at once. Set before the first parallel loop loads libgomp; test
# subprocesses inherit it.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

from collections.abc import Callable, Sequence
from pathlib import Path

import numba
import numpy as np
import pytest

from motes.app.runner import resume_run, run_scene
from motes.io.runfile import read_frame, run_info
from motes.scene import load_scene

SHORT = {"particles": ("simulation.frames=3",),
         "md": ("steps=6", "thermo_every=2", "lattice.cells=4"),
         "vicsek": ("steps=6", "output_every=2"), "flock": ("simulation.frames=3",),
         "fluid": ("simulation.frames=3", "simulation.fps=1000")}
"""Overrides that make each kind of built-in scene run three frames quickly."""

ResumeCheck = Callable[..., None]


def _frames(out: Path) -> list:
    return [read_frame(out, i) for i in range(int(run_info(out)["frame_count"]))]


@pytest.fixture
def resumes_bit_for_bit(tmp_path: Path) -> ResumeCheck:
    """``resumes_bit_for_bit(scene, overrides=(), split=2, total=4)``: run ``total`` frames
    straight on 2 threads, and ``split`` frames then resumed to ``total`` on 1 thread, and
    assert that every frame — times, every per-particle array and every model's arrays —
    is exactly equal (``np.array_equal``)."""

    def check(scene: str, overrides: Sequence[str] = (), split: int = 2, total: int = 4,
              ) -> None:
        loaded = load_scene(scene, tuple(overrides))
        whole, part = tmp_path / f"{scene}-whole", tmp_path / f"{scene}-part"
        previous = numba.get_num_threads()
        try:
            numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
            run_scene(loaded, whole, frames=total)
            run_scene(loaded, part, frames=split)
            numba.set_num_threads(1)
            resume_run(part, frames=total)
        finally:
            numba.set_num_threads(previous)
        straight, resumed = _frames(whole), _frames(part)
        assert len(straight) == len(resumed) == total + 1
        for a, b in zip(straight, resumed, strict=True):
            assert a.time == b.time, a.index
            assert a.arrays.keys() == b.arrays.keys()
            for name in a.arrays:
                assert np.array_equal(a.arrays[name], b.arrays[name]), (a.index, name)
            assert a.models.keys() == b.models.keys()
            for model, arrays in a.models.items():
                for name in arrays:
                    assert np.array_equal(arrays[name], b.models[model][name]), (
                        a.index, model, name)

    return check
