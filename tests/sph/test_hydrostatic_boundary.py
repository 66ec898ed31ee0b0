"""The boundary samples' hydrostatic pressure (Adami, Hu & Adams 2012).

* Newton's third law: what the samples' hydrostatic part does to the fluid and what it
  hands the free bodies' samples add up to nothing, pair by pair.
* A resting pool stays at rest. With the mirrored pressure alone, a particle beside a
  wall feels only its fluid neighbours' share of the pressure gradient along the wall,
  so the water there sinks and the pool turns over (measured in a 1 m pool: 20–40 mm/s
  within 3 cm of the side walls). Hydrostatic equilibrium is a steady state (the truth),
  so after the start-up the water beside the walls must stay where it is: band set
  before measuring at a tenth of a spacing in a second. Measured, DFSPH: +0.5 mm; with
  the mirrored pressure alone −21 mm. WCSPH: −0.5 mm; −19 mm with the mirrored pressure
  alone, and +3.9 mm while the samples read ρ0 beside water compressed by its depth (their
  density now follows their pressure, Adami et al. 2012 eq. 28; with c_s doubled instead,
  +0.3 mm: the turnover was the compression's).
"""

from __future__ import annotations

import numpy as np
import pytest

from motes.geometry.samples import FreeBodies
from motes.scene.build import build_scene
from motes.scene.load import load_scene
from motes.sph import PRESSURE_SOLVERS, SPHFluid, fluid_block
from motes.sph.solver import hydrostatic_boundary

S = 0.01
POOL = """model = "fluid"
name = "pool"
dim = 2
[fluid]
solver = "{solver}"
spacing = 0.01
[container]
lower = [0.0, 0.0]
upper = [0.4, 0.3]
[[blocks]]
lower = [0.0, 0.0]
upper = [0.4, 0.2]
[simulation]
fps = 20
frames = 30
"""


@pytest.mark.parametrize("dim", [2, 3])
def test_the_hydrostatic_part_is_equal_and_opposite(dim):
    rng = np.random.default_rng(3)
    lattice = fluid_block(np.zeros(dim), np.full(dim, 8 * S), S)
    inside = np.all(np.abs(lattice - 4.2 * S) < 2 * S, axis=1)
    body = lattice[inside]
    gravity = np.zeros(dim)
    gravity[-1] = -9.81
    fluid = SPHFluid(spacing=S, dim=dim, boundary=body, gravity=gravity)
    fluid.free_bodies = FreeBodies(
        sample=np.arange(len(body)), owner=np.zeros(len(body), np.int64),
        centre=np.zeros((1, 3)), inverse_mass=np.ones(1),
        inverse_inertia=np.eye(3)[None], acceleration=np.zeros((1, 3)))
    particles = lattice[~inside] + rng.normal(0, 0.05 * S, (int((~inside).sum()), dim))
    hood = fluid.update(particles, np.full(len(particles), fluid.particle_mass))
    floor = rng.uniform(0.0, 0.05, hood.n)  # some particles' floor clips, some not
    result = hydrostatic_boundary(hood, floor)
    assert result is not None
    acceleration, reactions = result
    assert reactions is not None
    on_fluid = (hood.mass[:, None] * acceleration).sum(axis=0)
    scale = np.abs(hood.mass[:, None] * acceleration).sum()
    assert scale > 0
    np.testing.assert_allclose(on_fluid + reactions.sum(axis=0), 0.0, atol=1e-12 * scale)


def test_no_gravity_no_hydrostatic_part():
    lattice = fluid_block(np.zeros(2), np.full(2, 6 * S), S)
    fluid = SPHFluid(spacing=S, dim=2, boundary=lattice[:10])
    hood = fluid.update(lattice[10:], np.full(len(lattice) - 10, fluid.particle_mass))
    assert hydrostatic_boundary(hood, np.zeros(hood.n)) is None


@pytest.mark.parametrize("solver", [
    "dfsph", pytest.param("wcsph", marks=pytest.mark.slow)])
def test_a_resting_pool_stays_at_rest_beside_its_walls(solver, tmp_path):
    assert solver in PRESSURE_SOLVERS
    path = tmp_path / "pool.toml"
    path.write_text(POOL.format(solver=solver))
    world = build_scene(load_scene(str(path)).scene).world
    water = world.primary.particles  # type: ignore[attr-defined]
    for _ in range(10):  # 0.5 s of start-up: the column settles onto its pressure
        world.advance_frame()
    ids = water.id[:water.n].copy()
    start = water.position[:water.n].copy()
    beside = (start[:, 0] < 2 * S) | (start[:, 0] > 0.4 - 2 * S)
    beside &= start[:, 1] < 0.15  # under the surface's rows
    for _ in range(20):  # 1 s
        world.advance_frame()
    assert np.array_equal(water.id[:water.n], ids)
    sank = float((water.position[:water.n][beside, 1] - start[beside, 1]).mean())
    assert abs(sank) < 0.1 * S, sank
