"""Kinematic obstacles (``motion`` on ``[[spheres]]``/``[[meshes]]``): a sunk cylinder
displaces its area of water (Archimedes), and the towed one of ``tow`` moves on its
keyframes, pushes the water along, keeps it out and resumes bit for bit."""

from __future__ import annotations

import csv

import h5py
import numpy as np
import pytest

from motes.app.runner import run_scene
from motes.io.runfile import read_frame
from motes.scene.load import load_scene

COARSE = ("fluid.spacing=0.01", "simulation.checkpoint_every=1000")


@pytest.mark.slow
def test_a_sunk_cylinder_raises_the_pool_by_its_area_over_the_width(tmp_path):
    # A 0.5 m tank, a 14 cm pool, a cylinder of radius 5 cm lowered from above until its
    # centre is 7 cm up (5 mm spacing). The samples are the cylinder's surface and the
    # fluid keeps its own half spacing from it, as from the tank's walls, so the water
    # around it rises by π (r + s/2)² / 0.5 m = 17.3 mm. (At 1 cm, a cylinder ten spacings
    # across, it kept r + 1.3 s: coarse obstacles displace more.)
    spacing, radius, width = 0.005, 0.05, 0.5
    run_scene(load_scene("tow", (f"fluid.spacing={spacing}", "simulation.checkpoint_every=1000",
                                 "container.upper=[0.5, 0.3]", "blocks.0.upper=[0.5, 0.14]",
                                 f"spheres.0.radius={radius}", "spheres.0.center=[0.25, 0.23]",
                                 "spheres.0.motion=[[0.1, [0.0, 0.0]], [0.8, [0.0, -0.16]]]",
                                 "simulation.frames=75")), tmp_path)
    far_width = 0.2  # the columns x < 0.1 and x > 0.4
    levels = []
    for index in range(45, 76):  # from 0.7 s after it stopped
        position = read_frame(tmp_path, index).arrays["position"]
        far = (position[:, 0] < 0.1) | (position[:, 0] > 0.4)
        levels.append(np.count_nonzero(far) * spacing**2 / far_width)
    rise = np.mean(levels) - 0.14
    # Measured 17.0 mm; the tolerance is the slosh left in a 1 s average.
    assert rise == pytest.approx(np.pi * (radius + 0.5 * spacing) ** 2 / width, rel=0.04)


def test_the_towed_cylinder_follows_its_keys_and_pushes_the_water(tmp_path):
    run_scene(load_scene("tow", (*COARSE, "simulation.frames=45")), tmp_path)
    with h5py.File(tmp_path / "run.h5") as file:
        frames = file["frames"]
        for name in sorted(frames):
            frame = frames[name]
            samples = frame["models/obstacles/position"][()]
            time = frame.attrs["time"]
            expected_x = 0.1 + 0.3 * min(max(time - 0.3, 0.0), 2.0)  # 0.3 m/s from 0.3 s
            np.testing.assert_allclose(samples.mean(axis=0), [expected_x, 0.1], atol=1e-9)
            fluid = frame["position"][()]
            gap = np.linalg.norm(fluid - [expected_x, 0.1], axis=1)
            assert gap.min() > 0.03 - 0.005, name  # none inside the cylinder
    # Towing at U, the water moves at least as much as the potential flow round the
    # cylinder, whose kinetic energy is the added mass's ½ ρ π r² U² (Kelvin: the least any
    # flow with that boundary motion has in an unbounded fluid; walls and waves add).
    with open(tmp_path / "diagnostics.csv") as handle:
        rows = {int(r["frame"]): float(r["kinetic"]) for r in csv.DictReader(handle)}
    assert rows[45] > 0.5 * 1000.0 * np.pi * 0.03**2 * 0.3**2


def test_a_resumed_tow_continues_bit_for_bit(resumes_bit_for_bit):
    resumes_bit_for_bit("tow", COARSE, split=18, total=24)  # split mid-tow
