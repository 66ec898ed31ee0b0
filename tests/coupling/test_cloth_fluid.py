"""Cloth and an SPH fluid: the water's pressure on a cloth, checked against hydrostatics.

* **A cloth dam** (all its nodes pinned) holding water on one side feels the hydrostatic
  thrust ``ρ g H² W / 2`` on its wetted width W, H the water's depth (its volume over the
  wetted floor: the fluid's edge lies half a spacing off its particles, which keep a
  spacing off the cloth's samples). The mean force over 0.2–0.4 s, from the impulse the
  coupling handed over, within ±10 % (Akinci boundary forces at 12 particles of depth:
  a few per cent, and the pressure's step-to-step flicker averages out).
* A light towel hanging in still water leaves the water still (a stability check of the
  added mass: see the test).
* Cloth samples move with the nodes, and forces on them spread back whole (their sum
  is kept).
"""

from __future__ import annotations

import numpy as np
import pytest

from motes.cloth import cloth_grid, grid_samples
from motes.coupling import ClothFluid
from motes.scene.load import load_scene, parse_scene

DAM = """
model = "fluid"
name = "cloth-dam"
dim = 3
[fluid]
solver = "dfsph"
spacing = 0.01
viscosity = 1e-3
[container]
lower = [0.0, 0.0, 0.0]
upper = [0.15, 0.3, 0.3]
[[blocks]]
lower = [0.0, 0.0, 0.0]
upper = [0.15, 0.15, 0.12]
[[cloth]]
counts = [16, 21]
spacing = 0.01
center = [0.075, 0.165, 0.1]
vertical = true
pins = [%s]
[simulation]
fps = 50
frames = 20
max_step = 2e-3
"""


def _coupling(world):
    return next(c for c in world.couplings if isinstance(c, ClothFluid))


@pytest.mark.slow  # 11 s (CI time); the towel's scene tests keep cloth and water coupled in CI
def test_a_cloth_dam_feels_the_hydrostatic_thrust():
    pins = ", ".join(f"[{i}, {j}]" for i in range(16) for j in range(21))
    built = parse_scene(DAM % pins, "dam").scene.build()
    world = built.world
    coupling = _coupling(world)
    world.run(frames=10)
    start = coupling.books()["cloth_impulse_y"], world.t
    world.run(frames=10)
    thrust = (coupling.books()["cloth_impulse_y"] - start[0]) / (world.t - start[1])
    fluid = world.model("fluid")
    spacing, width = 0.01, 0.15
    depth = fluid.particles.mass.sum() / (1000.0 * width * (0.165 - spacing / 2))
    predicted = 1000.0 * 9.81 * depth**2 * width / 2
    assert thrust == pytest.approx(predicted, rel=0.10), (thrust, predicted)


@pytest.mark.slow
def test_a_light_towel_in_still_water_leaves_it_still():
    """Stability, not physics: a 0.4 kg/m² towel is forty times lighter than the water on
    its faces; without the water it drags along (its added mass) the coupling pumps the
    pool up to ten times the kinetic energy it settles with alone. With it, the pool's
    energy stays within 1.5 times the cloth-free pool's, and the towel barely moves."""
    scene = load_scene("towel").scene
    sheet = scene.cloth[0].model_copy(update={"motion": None, "porous": None})
    energies = {}
    for name, cloth in {"towel": [sheet], "none": []}.items():
        world = scene.model_copy(update={"cloth": cloth}).build().world
        world.run(frames=12)
        energies[name] = world.model("fluid").kinetic_energy()
        if cloth:
            velocity = world.model("cloth").particles.velocity  # type: ignore[attr-defined]
            assert np.abs(velocity).max() < 0.2
    assert energies["towel"] < 1.5 * energies["none"], energies


def test_samples_follow_the_nodes_and_spread_forces_back_exactly():
    grid = cloth_grid((5, 4), 0.1, np.zeros(3))
    samples = grid_samples((5, 4), 0.1, 3)
    rng = np.random.default_rng(0)
    moved = grid.position + rng.normal(scale=0.01, size=grid.position.shape)
    points = samples.blend(moved)
    force = rng.normal(size=points.shape)
    nodes = samples.spread(force, len(moved))
    np.testing.assert_allclose(nodes.sum(axis=0), force.sum(axis=0), rtol=1e-12)
    # Blending is linear: the points of a moved sheet are the moved points.
    shift = np.array([0.3, -0.2, 0.1])
    np.testing.assert_allclose(samples.blend(moved + shift), points + shift, atol=1e-15)
    assert len(samples) == 4 * 3 * 9
    assert np.allclose(samples.area.sum(), 0.4 * 0.3)
