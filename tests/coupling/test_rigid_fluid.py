"""Two-way coupling of rigid bodies and SPH: with no gravity and no walls, a disc shot into
a block of water hands it momentum, and fluid plus disc keep their total linear and
angular momentum (the pair forces, pressure and wall friction, are equal, opposite and
central; symplectic Euler with forces at the step's start keeps both exactly), with both
pressure solvers."""

from __future__ import annotations

import numpy as np
import pytest

from motes.coupling import RigidFluid, SolidBoundary
from motes.geometry.surface import sphere_samples
from motes.particles.system import ParticleSystem
from motes.rigid import Body, RigidBodies
from motes.rigid import mass as shapes
from motes.sph import DFSPH, WCSPH, FluidModel, SPHFluid, SPHStepper, fluid_block
from motes.sph.boundary import boundary_volumes
from motes.state import Particles
from motes.world import World

SPACING, RADIUS = 0.01, 0.03


def _world(solver, friction=0.0):
    rest = sphere_samples([0.0, 0.0], RADIUS, SPACING, 2)
    volume = boundary_volumes(rest, 2.0 * SPACING, 2)
    start = np.array([-0.05, 0.1])
    fluid = SPHFluid(spacing=SPACING, dim=2, viscosity=0.0, boundary_viscosity=friction,
                     boundary=rest + start, boundary_volume=volume)
    block = fluid_block([0.0, 0.0], [0.2, 0.2], SPACING)
    particles = Particles(2, capacity=len(block))
    particles.add(block, None, fluid.particle_mass)
    water = FluidModel(ParticleSystem(particles=particles),
                       SPHStepper(fluid, solver, max_step=1e-3), 1e-4, fps=50.0)
    disc = RigidBodies([Body(properties=shapes.sphere(RADIUS, 1000.0, dim=2))], [start],
                       velocity=[[1.0, 0.1]],
                       angular_velocity=[0.0], samples=[rest], sample_volume=[volume],
                       sample_spacing=SPACING)
    couplings = [SolidBoundary(fluid, [(disc.boundary_samples, [0])]),
                 RigidFluid(water, disc, [0])]
    return World([water, disc], couplings, fps=50.0), water, disc


def _momenta(water, disc):
    particles = water.particles
    linear = water.momentum() + disc.momentum()
    x, p = particles.position, particles.mass[:, None] * particles.velocity
    angular = float(np.sum(x[:, 0] * p[:, 1] - x[:, 1] * p[:, 0])) + disc.angular_momentum()
    return linear, angular


@pytest.mark.parametrize(("solver", "friction"), [
    pytest.param(DFSPH(), 0.0, marks=pytest.mark.slow),  # 14 s
    pytest.param(WCSPH(sound_speed=20.0), 0.0, marks=pytest.mark.slow),  # friction's covers
    pytest.param(WCSPH(sound_speed=20.0), 0.05, marks=pytest.mark.slow)],  # 33 s
    ids=["dfsph", "wcsph", "wcsph-friction"])
def test_fluid_and_a_free_body_keep_their_momentum(solver, friction):
    """With wall friction ν_b the disc also takes the viscous force it exerts."""
    world, water, disc = _world(solver, friction)
    linear0, angular0 = _momenta(water, disc)
    scale = float(np.linalg.norm(linear0))
    world.run(frames=10)  # 0.2 s: the disc ploughs into the block
    linear, angular = _momenta(water, disc)
    assert np.linalg.norm(disc.velocity[0]) < 0.9 * np.linalg.norm([1.0, 0.1])  # it pushed
    np.testing.assert_allclose(linear, linear0, atol=1e-10 * scale)
    assert abs(angular - angular0) <= 1e-8 * scale * 0.3
    friction_forces = water.fluid.viscous_boundary_forces()
    assert (np.abs(friction_forces).max() > 0) == (friction > 0)
    books = world.couplings[1].books()
    np.testing.assert_allclose([books["impulse_x"], books["impulse_y"]],
                               disc.momentum() - disc.mass() * np.array([1.0, 0.1]),
                               atol=1e-10 * scale)
