"""Kinematic boundaries: samples moved by ``SPHFluid.move_boundary`` are re-binned, and the
fluid sees their velocity (Galilean invariance of the density rate and the wall friction)."""

from __future__ import annotations

import numpy as np
import pytest

from motes.sph import SPHFluid, _kernels, container_samples, fluid_block

SPACING = 0.01


def _fluid(dim: int) -> tuple[SPHFluid, np.ndarray]:
    size = [0.05] * (dim - 1) + [0.06]
    walls = container_samples([0.0] * dim, [*size[:-1], 0.2], SPACING)
    probe = SPHFluid(spacing=SPACING, dim=dim)
    fluid = SPHFluid(spacing=SPACING, dim=dim, boundary=walls, viscosity=0.0,
                     boundary_viscosity=1e-3,
                     boundary_volume=np.full(len(walls), probe.lattice_volume))
    return fluid, fluid_block([0.0] * dim, size, SPACING)


@pytest.mark.parametrize("dim", [2, 3])
def test_moving_everything_together_leaves_the_densities(dim):
    fluid, block = _fluid(dim)
    mass = np.full(len(block), fluid.particle_mass)
    fluid.update(block, mass)
    at_rest = fluid.density.copy()
    # Far outside the grid the samples were first binned into: the grid must follow them.
    shift = np.array([3.0, -2.0, 1.5][:dim])
    fluid.move_boundary(0, fluid.boundary_samples + shift, np.zeros(dim))
    fluid.update(block + shift, mass)
    np.testing.assert_allclose(fluid.density, at_rest, rtol=1e-12)


@pytest.mark.parametrize("dim", [2, 3])
def test_a_wall_moving_with_the_fluid_neither_compresses_nor_drags_it(dim):
    fluid, block = _fluid(dim)
    mass = np.full(len(block), fluid.particle_mass)
    fluid.update(block, mass)
    carried = np.zeros(3)
    carried[:dim] = [0.4, -0.3, 0.2][:dim]
    velocity = np.tile(carried, (fluid.n, 1))

    def rates() -> tuple[np.ndarray, np.ndarray]:
        hood = fluid.neighbourhood
        assert hood is not None
        n = hood.n
        divergence = np.empty(n)
        _kernels.velocity_divergence(velocity, hood.boundary_velocity, hood.mass,
                                     hood.boundary_volume, n, hood.starts, hood.indices,
                                     hood.gradients, hood.rest_density, divergence)
        friction = np.zeros((n, 3))
        fluid.nonpressure_accelerations(velocity, friction)
        return divergence, friction

    divergence, friction = rates()  # the walls at rest: the fluid runs into them
    assert np.abs(divergence).max() > 1.0 and np.abs(friction).max() > 1e-3
    fluid.move_boundary(0, fluid.boundary_samples, carried[:dim])
    fluid.update(block, mass)
    divergence, friction = rates()  # the walls move with it: nothing happens
    assert np.abs(divergence).max() < 1e-9
    assert np.abs(friction).max() < 1e-12


def test_moving_samples_that_do_not_exist_is_refused():
    fluid, _ = _fluid(2)
    count = len(fluid.boundary_samples)
    with pytest.raises(ValueError, match="do not exist"):
        fluid.move_boundary(count - 1, np.zeros((2, 2)), np.zeros(2))
