"""The backward-Euler system matrix, combined on the springs' shared pattern or by sparse
sums, is ``M − h D − h² K`` of every force's Jacobians."""

from __future__ import annotations

import numpy as np
import pytest

from motes.cloth import cloth_grid
from motes.forces import DampedSprings, Gravity, LinearDrag
from motes.particles.implicit import _inertia, _plus, _system_matrix
from motes.particles.system import ParticleSystem
from motes.state import Particles


def _cloth(drag: bool) -> ParticleSystem:
    grid = cloth_grid((6, 5), 0.1, np.array([0.0, 0.0, 1.0]), vertical=True)
    rng = np.random.default_rng(2)
    particles = Particles(3)
    particles.add(grid.position + rng.normal(0, 0.01, grid.position.shape),
                  rng.normal(0, 0.1, grid.position.shape), 0.01)
    pairs = np.concatenate([grid.structural, grid.shear, grid.bend])
    forces = [Gravity(acceleration=(0.0, 0.0, -9.81)),
              DampedSprings.from_positions(pairs, grid.position, stiffness=100.0, damping=0.1)]
    if drag:  # a second D, the identity, summed into the springs'
        forces.append(LinearDrag(coefficient=0.05))
    return ParticleSystem(particles=particles, forces=forces)


@pytest.mark.parametrize("drag", [False, True], ids=["springs", "springs-and-drag"])
def test_the_system_matrix_is_inertia_minus_h_damping_minus_h_squared_stiffness(drag):
    system, h = _cloth(drag), 1.0 / 60.0
    ctx = system.context(0.0, system.state().copy())
    stiffness = damping = None
    dense_k = dense_d = 0.0
    for force in system.forces:
        k, c = force.jacobians(ctx, definite=True)
        stiffness, damping = _plus(stiffness, k), _plus(damping, c)
        dense_k, dense_d = dense_k + k.toarray(), dense_d + c.toarray()
    inertia = _inertia(system.particles)
    expected = inertia.toarray() - h * dense_d - h * h * dense_k
    scale = np.abs(expected).max()
    matrix = _system_matrix(inertia, damping, stiffness, h)  # D and K share a pattern
    assert np.abs(matrix.toarray() - expected).max() <= 1e-14 * scale
    undamped = _system_matrix(inertia, None, stiffness, h)  # no D: the sums' path
    assert np.abs(undamped.toarray() - (expected + h * dense_d)).max() <= 1e-14 * scale
