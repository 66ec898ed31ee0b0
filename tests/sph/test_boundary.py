"""Boundary samples and fluid blocks: spacing, coverage and Akinci volumes."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from motes.sph import SPHFluid, container_samples, fluid_block
from motes.sph.boundary import boundary_volumes


def test_fluid_block_fills_its_box_with_one_particle_per_cell():
    block = fluid_block([0, 0, 0], [0.1, 0.05, 0.02], 0.01)
    assert block.shape == (10 * 5 * 2, 3)
    assert block.min() == pytest.approx(0.005) and block[:, 0].max() == pytest.approx(0.095)
    with pytest.raises(ValueError, match="thinner than one spacing"):
        fluid_block([0, 0], [0.1, 0.005], 0.01)


def test_container_walls_leave_the_inside_and_the_top_open():
    walls = container_samples([0, 0], [0.1, 0.2], 0.01, layers=2)
    inside = np.all((walls > [0, 0]) & (walls < [0.1, 0.2]), axis=1)
    assert not inside.any() and walls[:, 1].max() < 0.2
    assert walls[:, 1].min() == pytest.approx(-0.015)


def test_akinci_volumes_of_a_full_lattice_are_the_lattice_volume():
    # Deep inside a lattice the kernel sum is complete, so V_b is the fluid's own volume.
    spacing = 0.01
    lattice = fluid_block([0, 0], [0.2, 0.2], spacing)
    volumes = boundary_volumes(lattice, 2 * spacing, 2)
    centre = np.all(np.abs(lattice - 0.1) < 0.05, axis=1)
    np.testing.assert_allclose(volumes[centre], SPHFluid(spacing=spacing, dim=2).lattice_volume)
    assert np.all(volumes[~centre] >= volumes[centre].min() - 1e-15)


@pytest.mark.parametrize("dim", [2, 3])
def test_fluid_lists_hold_every_fluid_and_wall_neighbour_within_the_support(dim):
    # The fluid is searched each step, the walls from their grid binned once: together
    # they must give exactly the pairs a k-d tree finds, also for particles above the walls.
    spacing = 0.01
    size = [0.05] * (dim - 1) + [0.06]
    walls = container_samples([0.0] * dim, [*size[:-1], 0.1], spacing)
    rng = np.random.default_rng(3)
    block = fluid_block([0.0] * dim, size, spacing) + rng.normal(0, 1e-3, (1, dim))
    block[:5, -1] += 0.2  # a few splashed far above the tank
    fluid = SPHFluid(spacing=spacing, dim=dim, boundary=walls)
    fluid.update(block, np.full(len(block), fluid.particle_mass))
    assert fluid.lists is not None
    points = fluid.position[:, :dim]
    tree = cKDTree(points)
    for i in range(fluid.n):
        # Pairs exactly one support apart (the lattice has them) may go either way: W = 0.
        inner = set(tree.query_ball_point(points[i], fluid.support * (1 - 1e-9))) - {i}
        outer = set(tree.query_ball_point(points[i], fluid.support * (1 + 1e-9))) - {i}
        listed = fluid.lists.indices[fluid.lists.starts[i]:fluid.lists.starts[i + 1]]
        assert inner <= set(listed.tolist()) <= outer
        assert len(set(listed.tolist())) == len(listed)
