"""A free body moved inside the pressure solve takes exactly the momentum the fluid loses.

:class:`BodyResponse` sums its impulses in NumPy from the neighbour pairs; the fluid's
velocity change comes from the DFSPH kernel. Newton's third law ties the two: for any
pressure change, the fluid's momentum change plus the body's is zero, and so is the
angular momentum's (both about the origin), to round-off.
"""

from __future__ import annotations

import numpy as np
import pytest

from motes.geometry.samples import FreeBodies
from motes.sph import SPHFluid, _kernels, fluid_block
from motes.sph.free_bodies import BodyResponse

S = 0.01


@pytest.mark.parametrize("dim", [2, 3])
def test_the_body_takes_the_momentum_the_fluid_loses(dim):
    rng = np.random.default_rng(7)
    lattice = fluid_block(np.zeros(dim), np.full(dim, 8 * S), S)
    inside = np.all(np.abs(lattice - 4.2 * S) < 2 * S, axis=1)  # an off-centre body
    body = lattice[inside]
    fluid = SPHFluid(spacing=S, dim=dim, boundary=body)
    centre = np.zeros(3)
    centre[:dim] = body.mean(axis=0) + 0.3 * S  # a centre of mass off the samples' middle
    mass, inertia = 0.37, np.diag([2e-4, 3e-4, 5e-4])
    if dim == 2:
        inertia = np.diag([0.0, 0.0, 5e-4])
    inverse_inertia = np.linalg.pinv(inertia)[None]
    fluid.free_bodies = FreeBodies(
        sample=np.arange(len(body)), owner=np.zeros(len(body), np.int64),
        centre=centre[None], inverse_mass=np.array([1 / mass]),
        inverse_inertia=inverse_inertia, acceleration=np.zeros((1, 3)))
    particles = lattice[~inside] + rng.normal(0, 0.05 * S, (int((~inside).sum()), dim))
    hood = fluid.update(particles, np.full(len(particles), fluid.particle_mass))
    response = BodyResponse(hood)
    change, dt = rng.uniform(0, 1e-6, hood.n), 1e-3
    velocity = np.zeros((hood.n, 3))
    _kernels.apply_pressure(hood.mass, hood.boundary_volume, hood.n, hood.starts,
                            hood.indices, hood.gradients, hood.rest_density, change,
                            1.0 / dt, velocity)
    response.push(change, dt)

    fluid_momentum = hood.mass @ velocity
    body_momentum = mass * response.linear[0]
    assert np.abs(body_momentum).max() > 1e-8  # the fluid did push it
    scale = np.abs(body_momentum).max()
    np.testing.assert_allclose(fluid_momentum + body_momentum, 0.0, atol=1e-12 * scale)
    where = hood.position[:hood.n]
    fluid_spin = (hood.mass[:, None] * np.cross(where, velocity)).sum(axis=0)
    body_spin = inertia @ response.angular[0] + np.cross(centre, body_momentum)
    np.testing.assert_allclose(fluid_spin + body_spin, 0.0,
                               atol=1e-12 * np.abs(body_spin).max())
    # The samples now move as the body does: v_B + ω × r.
    arm = hood.position[hood.n:] - centre
    expected = response.linear[0] + np.cross(response.angular[0], arm)
    np.testing.assert_allclose(response.velocity, expected, atol=1e-15)

