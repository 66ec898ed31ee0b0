"""Porous bodies that are rigid bodies (:class:`motes.coupling.Soaking`).

* The mass properties of lattice cells equal a box's closed forms (independent formulas,
  :mod:`motes.rigid.mass`), and water held in one half moves the centre of mass where the
  lever rule puts it.
* With no gravity and no walls, a spinning dry sponge shot into a block of water soaks
  some of it up: fluid plus sponge keep their linear and angular momentum across the
  absorption (to round-off; the pressure forces are pairwise equal and opposite).
* A drop leaving a moving, spinning sponge takes the velocity of its sample, v + ω × r,
  and fluid plus sponge keep their momentum.
* In the built-in ``sponge-drop`` the sponge's mass less its dry mass is the water it
  holds, to 1e-12, in every frame, and the water books balance; it floats, soaks, grows
  heavy and settles lower.
* Archimedes with the water held: a sponge at a uniform saturation S (no absorption)
  floats at the draft of its wet density, ``(ρ_s + φ S ρ_w)/ρ_w · H``, within 5 % (the
  bound of the rigid slabs of tests/coupling/test_floating.py, measured the same way).
"""

from __future__ import annotations

import numpy as np
import pytest

from motes.coupling import RigidFluid, Soaking, SolidBoundary, Wetting
from motes.coupling.soaking import lattice_properties
from motes.particles.system import ParticleSystem
from motes.porous import MATERIALS, PorousBody, PorousModel
from motes.rigid import Body, Box, RigidBodies
from motes.rigid import mass as shapes
from motes.scene.build import build_scene
from motes.scene.load import load_scene
from motes.sph import DFSPH, FluidModel, SPHFluid, SPHStepper, fluid_block
from motes.state import Particles
from motes.world import World

S = 0.01


@pytest.mark.parametrize("dim", [2, 3])
def test_lattice_cells_weigh_what_a_box_does(dim):
    size = np.array([0.08, 0.05, 0.03][:dim])
    cells = fluid_block(-size / 2, size / 2, S)
    density = 40.0
    lattice = lattice_properties(cells, np.full(len(cells), density * S**dim), S)
    box = shapes.box(size, density)
    assert lattice.mass == pytest.approx(box.mass, rel=1e-12)
    np.testing.assert_allclose(lattice.center, 0.0, atol=1e-15)
    np.testing.assert_allclose(lattice.inertia, box.inertia, rtol=1e-12,
                               atol=1e-12 * float(np.max(box.inertia)))
    # Water of mass W in the upper half (x > 0): the centre moves W/(M + W) · a/4 along x.
    held = np.where(cells[:, 0] > 0, 2.0 * density * S**dim, 0.0)
    wet = lattice_properties(cells, density * S**dim + held, S)
    water = held.sum()
    assert wet.center[0] == pytest.approx(water / wet.mass * size[0] / 4, rel=1e-12)


def _sponge_in_water(gravity: tuple[float, float]):
    """A 8 × 8 cm dry sponge, spinning and moving, carried by a rigid body, beside a block
    of water (no walls)."""
    lattice = fluid_block([-0.1, 0.05], [-0.02, 0.13], S)
    material = MATERIALS["sponge"]
    sponge = PorousBody(position=lattice, spacing=S, material=material, gravity=gravity,
                        carried=True)
    porous = PorousModel([sponge])
    fluid = SPHFluid(spacing=S, dim=2, viscosity=0.0, boundary_viscosity=0.0,
                     boundary=lattice.copy(), boundary_volume=np.full(len(lattice), S * S))
    block = fluid_block([0.0, 0.0], [0.2, 0.2], S)
    particles = Particles(2, capacity=len(block))
    particles.add(block, None, fluid.particle_mass)
    water = FluidModel(ParticleSystem(particles=particles),
                       SPHStepper(fluid, DFSPH(), max_step=1e-3), 1e-4, fps=50.0)
    box = Body.of(Box((0.08, 0.08)), density=material.solid_density, name="sponge")
    rigid = RigidBodies([box], [[-0.06, 0.09]], velocity=[[1.0, 0.1]], angular_velocity=[2.0],
                        gravity=gravity, samples=[np.zeros((0, 2))],
                        sample_volume=[np.zeros(0)], sample_spacing=S)
    soaking = Soaking(porous, rigid, [(0, 0)])
    soaking.publish(0.0)
    boundary = SolidBoundary(fluid, [(porous.boundary_samples, [0])])
    boundary.publish(0.0)
    wetting = Wetting(fluid=fluid, particles=particles, porous=porous, seed=1)
    couplings = [RigidFluid(water, rigid, [0], [len(lattice)]), soaking, boundary, wetting]
    world = World([water, porous, rigid], couplings, fps=50.0)
    return world, water, rigid, sponge, soaking, wetting


def _momenta(water, rigid):
    particles = water.particles
    x, p = particles.position, particles.mass[:, None] * particles.velocity
    linear = p.sum(axis=0) + rigid.momentum()
    angular = float(np.sum(x[:, 0] * p[:, 1] - x[:, 1] * p[:, 0])) + rigid.angular_momentum()
    return linear, angular


@pytest.mark.slow  # 17-24 s: CI time (checked here before each change to soaking)
def test_fluid_and_a_soaking_sponge_keep_their_momentum():
    world, water, rigid, sponge, soaking, wetting = _sponge_in_water((0.0, 0.0))
    linear0, angular0 = _momenta(water, rigid)
    scale = float(np.linalg.norm(linear0))
    water0 = water.particles.mass.sum() + sponge.total_water()
    world.run(frames=10)  # 0.2 s: it ploughs in and soaks some up
    linear, angular = _momenta(water, rigid)
    assert wetting.absorbed >= 5  # the momentum of that water went into the sponge
    np.testing.assert_allclose(linear, linear0, atol=1e-12 * scale)
    assert abs(angular - angular0) <= 1e-10 * scale * 0.1  # 0.1 m: the lever's scale
    assert rigid.mass_of[0] - soaking.dry_mass(0) == pytest.approx(sponge.total_water(),
                                                                    abs=1e-12)
    assert water.particles.mass.sum() + sponge.total_water() == pytest.approx(water0, abs=1e-12)


def test_a_drop_leaves_with_its_sample_velocity_and_takes_its_momentum():
    _, water, rigid, sponge, soaking, wetting = _sponge_in_water((0.0, -9.81))
    water.particles.remove(np.ones(water.particles.n, dtype=bool))  # no fluid in the way
    bottom = np.flatnonzero(sponge.rest_position[:, 1] == sponge.rest_position[:, 1].min())
    sponge.drip[bottom[3]] = 1.5 * wetting.fluid.particle_mass  # a drop ready to fall
    soaking.publish(0.0)  # its weight is the sponge's
    linear0, angular0 = _momenta(water, rigid)
    wetting.exchange(1e-6, 1e-6)  # it falls (and the pores barely move their water)
    assert wetting.dripped == 1
    drop = water.particles.velocity[0]
    np.testing.assert_allclose(drop, sponge.velocity[bottom[3]], rtol=1e-15)
    arm = sponge.position[bottom[3]] - rigid.position[0]
    spin = rigid.angular_velocity[0]
    np.testing.assert_allclose(drop, rigid.velocity[0] + spin * np.array([-arm[1], arm[0]]),
                               rtol=1e-12)
    soaking.publish(1e-6)  # the sponge is lighter by the drop and gave it its momentum
    linear, angular = _momenta(water, rigid)
    np.testing.assert_allclose(linear, linear0, atol=1e-14)
    assert angular == pytest.approx(angular0, abs=1e-14)
    assert rigid.mass_of[0] - soaking.dry_mass(0) == pytest.approx(sponge.total_water(),
                                                                    abs=1e-12)


@pytest.mark.slow  # 26 s in CI; the scene tests check its books and weight every frame
def test_sponge_drop_soaks_grows_heavy_and_keeps_its_books():
    built = build_scene(load_scene("sponge-drop", ("simulation.frames=60",)).scene)
    world = built.world
    rigid, porous = world.models["bodies"], world.models["porous"]
    soaking = next(c for c in world.couplings if isinstance(c, Soaking))
    sponge = porous.bodies[0]
    total0 = world.primary.particles.mass.sum() + sponge.total_water()
    heights = []
    for _ in range(60):  # 2 s
        world.advance_frame()
        held = sponge.total_water()
        assert abs(rigid.mass_of[0] - soaking.dry_mass(0) - held) <= 1e-12 * rigid.mass_of[0]
        total = world.primary.particles.mass.sum() + held
        assert total == pytest.approx(total0, rel=1e-12)
        heights.append(rigid.position[0, 1] + (rigid.rotation(0) @ rigid.offset[0])[1])
    assert rigid.mass_of[0] > 20 * soaking.dry_mass(0)  # it soaked up more than 20× itself
    assert heights[-1] < heights[5] - 0.015  # and settled lower (1.5 cm of 6)


@pytest.mark.slow
@pytest.mark.parametrize("ratio", [0.25, 0.5])
def test_a_wet_sponge_floats_at_the_draft_of_its_wet_density(ratio):
    material = MATERIALS["sponge"]
    saturation = (1000.0 * ratio - material.solid_density) / (1000.0 * material.porosity)
    built = build_scene(load_scene("sponge-drop", (f"porous[0].saturation={saturation}",
                                                   "porous[0].absorption_rate=0")).scene)
    world, rigid = built.world, built.world.models["bodies"]
    height, width, tank, spacing = 0.06, 0.12, 0.5, 0.005
    area = world.primary.particles.n * spacing**2  # the free water (the pores hold theirs)
    drafts, tilts = [], []
    for frame in range(120):  # 4 s
        world.advance_frame()
        angle = float(rigid.orientation[0])
        centre = rigid.position[0] + rigid.rotation(0) @ rigid.offset[0]
        bottom = (centre[1] - height / 2 * abs(np.cos(angle))
                  - width / 2 * abs(np.sin(angle)))
        tilts.append(abs(angle))
        if frame >= 60:  # water level from mass conservation, as test_floating.py
            drafts.append((area - tank * bottom) / (tank - width))
    assert rigid.mass_of[0] == pytest.approx(1000.0 * ratio * height * width, rel=1e-9)
    assert max(tilts) < 0.05
    assert np.mean(drafts) == pytest.approx(ratio * height, rel=0.05)
