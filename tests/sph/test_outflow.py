"""Outflows: a drain at the far end of the dam-break tank takes the surge out, and the
books balance — particles left plus particles drained is what there was."""

from __future__ import annotations

import csv

import numpy as np
import pytest

from motes.app.runner import run_scene
from motes.io.runfile import read_frame
from motes.particles.operators import StepContext
from motes.scene.load import SceneError, load_scene
from motes.sph import SPHFluid
from motes.sph.outflow import Outflow
from motes.state import Particles

DRAIN = "outflows=[{lower = [0.5, 0.0], upper = [0.584, 0.05]}]"  # the tank's far corner


def test_a_drain_takes_the_surge_out_and_the_books_balance(tmp_path):
    run_scene(load_scene("dam-break-2d", ("fluid.spacing=0.0073", DRAIN,
                                          "simulation.frames=40")), tmp_path)
    with open(tmp_path / "diagnostics.csv") as handle:
        rows = list(csv.DictReader(handle))
    count = np.array([int(r["particles"]) for r in rows])
    drained = np.array([float(r["drained_water"]) for r in rows])
    mass = read_frame(tmp_path, 0).arrays["mass"][0]
    np.testing.assert_allclose(count * mass + drained, count[0] * mass, rtol=1e-12)
    assert drained[0] == 0 and drained[-1] > 0.1 * count[0] * mass  # the surge got there
    assert np.all(np.diff(drained) >= 0)
    last = read_frame(tmp_path, 40).arrays["position"]
    inside = np.all((last >= [0.5, 0.0]) & (last <= [0.584, 0.05]), axis=1)
    assert not inside.any()


def test_outflow_removes_exactly_the_particles_in_its_box():
    fluid = SPHFluid(spacing=0.1, dim=2)
    particles = Particles(2)
    particles.add(np.array([[0.05, 0.05], [0.5, 0.5], [0.95, 0.2]]), None, 2.0)
    drain = Outflow(fluid=fluid, lower=np.array([0.4, 0.0]), upper=np.array([1.0, 0.6]))
    assert drain.apply(particles, StepContext(t=0.1, dt=0.1))
    np.testing.assert_array_equal(particles.position, [[0.05, 0.05]])
    assert drain.drained == 2 and drain.drained_mass == 4.0
    assert not drain.apply(particles, StepContext(t=0.2, dt=0.1))


def test_an_empty_drain_is_refused_with_its_place():
    with pytest.raises(SceneError, match=r"outflows\[0\]"):
        load_scene("dam-break-2d", ("outflows=[{lower = [0.5, 0.1], upper = [0.6, 0.1]}]",))
