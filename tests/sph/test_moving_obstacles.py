"""Kinematic obstacles (``motion`` on ``[[spheres]]``/``[[meshes]]``): a sunk cylinder
displaces its area of water (Archimedes, with a known bias that refinement removes), and
the towed one of ``tow`` moves on its keyframes, pushes the water along, keeps it out and
resumes bit for bit."""

from __future__ import annotations

import csv

import h5py
import numpy as np
import pytest

from motes.app.runner import run_scene
from motes.io.runfile import read_frame
from motes.scene.load import load_scene

COARSE = ("fluid.spacing=0.01", "simulation.checkpoint_every=1000")


def _sunk_cylinder_rise(out, spacing: float, radius: float) -> float:
    """The pool's rise far from a cylinder lowered into it (``tow``, a 0.5 m tank, a 14 cm
    pool, the centre stopping 7 cm up), averaged over 1 s from 0.7 s after it stopped."""
    run_scene(load_scene("tow", (f"fluid.spacing={spacing}", "simulation.checkpoint_every=1000",
                                 "container.upper=[0.5, 0.3]", "blocks.0.upper=[0.5, 0.14]",
                                 f"spheres.0.radius={radius}", "spheres.0.center=[0.25, 0.23]",
                                 "spheres.0.motion=[[0.1, [0.0, 0.0]], [0.8, [0.0, -0.16]]]",
                                 "simulation.frames=75")), out)
    far_width = 0.2  # the columns x < 0.1 and x > 0.4
    levels = []
    for index in range(45, 76):
        position = read_frame(out, index).arrays["position"]
        far = (position[:, 0] < 0.1) | (position[:, 0] > 0.4)
        levels.append(np.count_nonzero(far) * spacing**2 / far_width)
    return float(np.mean(levels) - 0.14)


@pytest.mark.slow
def test_a_sunk_cylinder_raises_the_pool_by_its_area_over_the_width_under_refinement(
        tmp_path):
    """Archimedes: a cylinder of radius r sunk in a tank of width W raises the water by
    π r² / W. Known error: the fluid keeps half a spacing s off the samples on the
    cylinder's surface (as it does off the tank's walls, whose samples sit on the wall), so
    the cylinder displaces about π (r + s/2)²: a bias of (1 + s/2r)² − 1, 10.25 % at
    s = r/10, that vanishes under refinement. Checked: at s = r/10 the rise is within that
    bias above π r²/W (and not below it by more than the 1 s average's slosh, 2 %), and
    halving s from r/5 at least halves the error (first-order convergence to Archimedes)."""
    radius, width = 0.05, 0.5
    truth = np.pi * radius**2 / width
    errors = {}
    for spacing in (0.01, 0.005):
        errors[spacing] = _sunk_cylinder_rise(tmp_path / str(spacing), spacing, radius) / truth - 1
    bias = (1 + 0.005 / (2 * radius)) ** 2 - 1
    assert -0.02 <= errors[0.005] <= bias, errors
    assert abs(errors[0.005]) <= 0.5 * abs(errors[0.01]), errors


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
    # flow with that boundary motion has in an unbounded fluid; walls and waves add). Not
    # rigorous here: a free surface 2 cm above the cylinder lowers its added mass (its
    # image has the opposite sign), so this is a loose check that the water is pushed, not
    # a bound (issue 21; a potential-flow solve of this geometry would make one).
    with open(tmp_path / "diagnostics.csv") as handle:
        rows = {int(r["frame"]): float(r["kinetic"]) for r in csv.DictReader(handle)}
    assert rows[45] > 0.5 * 1000.0 * np.pi * 0.03**2 * 0.3**2


def test_a_resumed_tow_continues_bit_for_bit(resumes_bit_for_bit):
    resumes_bit_for_bit("tow", COARSE, split=18, total=24)  # split mid-tow
