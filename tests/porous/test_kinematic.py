"""Kinematic porous bodies: the fluid displaced and pushed by a moving body (Archimedes),
and the dunk scene's books, drips and resume."""

from __future__ import annotations

import csv

import h5py
import numpy as np
import pytest

from motes.app.runner import run_scene
from motes.io.runfile import read_frame
from motes.scene.load import load_scene

COARSE = ("fluid.spacing=0.01", "simulation.checkpoint_every=1000")
"""The dunk scene at 1 cm (its pool 50 × 11 cm, its sponge 20 × 6 cm)."""


@pytest.mark.slow
def test_a_sunk_block_raises_the_pool_by_its_volume_over_the_width(tmp_path):
    # The sponge made non-absorbent and lowered 16 cm into the 11 cm pool, wholly under:
    # the water around it rises by its area over the tank's width, 0.2 × 0.06 / 0.5 m.
    run_scene(load_scene("dunk", (*COARSE, "porous.0.absorption_rate=0.0",
                                  "porous.0.motion=[[0.2, [0.0, 0.0]], [1.0, [0.0, -0.16]]]",
                                  "simulation.frames=120")), tmp_path)
    spacing, far_width = 0.01, 0.2  # the columns x < 0.1 and x > 0.4, clear of the block
    levels = []
    for index in range(45, 121):  # from 0.5 s after it stopped, over ~3 sloshing periods
        position = read_frame(tmp_path, index).arrays["position"]
        far = (position[:, 0] < 0.1) | (position[:, 0] > 0.4)
        levels.append(np.count_nonzero(far) * spacing**2 / far_width)  # ρ0: area per particle
    rise = np.mean(levels) - 0.11
    # Measured 24.5 mm; the tolerance is the slosh left in a 2.5 s average (σ ≈ 1.5 mm a
    # frame).
    assert rise == pytest.approx(0.2 * 0.06 / 0.5, rel=0.05)


def _rows(out):
    with open(out / "diagnostics.csv") as handle:
        return list(csv.DictReader(handle))


@pytest.mark.slow
def test_a_dunked_sponge_keeps_the_books_carries_water_out_and_drips(tmp_path):
    run_scene(load_scene("dunk", (*COARSE, "simulation.frames=100")), tmp_path)
    rows = _rows(tmp_path)
    total = np.array([float(r["total_water"]) for r in rows])
    assert np.all(np.abs(total - total[0]) <= 1e-12 * total[0])
    assert float(rows[-1]["absorbed_water"]) > 1.0  # kg/m lifted out in the pores
    assert int(rows[-1]["dripped_particles"]) > 0
    with h5py.File(tmp_path / "run.h5") as file:
        first, last = sorted(file["frames"])[0], sorted(file["frames"])[-1]
        start = file["frames"][first]["models/porous/position"][()]
        lowest = min(file["frames"][f]["models/porous/position"][()][:, 1].min()
                     for f in file["frames"])
        # Back where it started at 3 s (the path's last key), having been 16 cm lower.
        np.testing.assert_allclose(file["frames"][last]["models/porous/position"][()], start,
                                   atol=1e-12)
        assert lowest == pytest.approx(start[:, 1].min() - 0.16, abs=1e-12)
        for name in file["frames"]:
            # No fluid particle inside the body (beyond a spacing from its faces).
            frame = file["frames"][name]
            body = frame["models/porous/position"][()]
            inner_low, inner_high = body.min(axis=0) + 0.01, body.max(axis=0) - 0.01
            fluid = frame["position"][()]
            inside = np.all((fluid > inner_low) & (fluid < inner_high), axis=1)
            assert not inside.any(), name


@pytest.mark.slow  # 17 s; dunk's first frames resume bit for bit in tests/io/test_resume.py
def test_a_resumed_dunk_continues_bit_for_bit_mid_motion(resumes_bit_for_bit):
    resumes_bit_for_bit("dunk", COARSE, split=30, total=36)  # split going down
