"""Lennard-Jones and soft repulsion: the minimum, f = −∇E, Newton's third law, the virial."""

import numpy as np
import pytest

from motes.forces import LennardJones, SoftRepulsion
from motes.forces.base import ForceContext
from motes.neighbors import Domain, NeighborSearch
from motes.state import Particles


def _ctx(position, domain=None):
    particles = Particles(position.shape[1])
    particles.add(position)
    return ForceContext(t=0.0, position=particles.position, velocity=particles.velocity,
                        mass=particles.mass, particles=particles,
                        search=NeighborSearch(domain=domain))


def test_minimum_is_minus_epsilon_at_two_to_the_sixth_sigma():
    lj = LennardJones(epsilon=1.7, sigma=0.9, cutoff=3.0)
    r = np.linspace(0.9, 2.5, 200001)
    energy = lj.potential(r)
    assert energy.min() == pytest.approx(-1.7, rel=1e-9)
    assert r[np.argmin(energy)] == pytest.approx(2 ** (1 / 6) * 0.9, abs=1e-5)
    pair = _ctx(np.array([[0.0, 0.0, 0.0], [2 ** (1 / 6) * 0.9, 0.0, 0.0]]))
    force = np.zeros((2, 3))
    lj.accumulate(pair, force)
    np.testing.assert_allclose(force, 0.0, atol=1e-12)


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("force", [LennardJones(cutoff=2.5), LennardJones(cutoff=2.5, shift=True),
                                   SoftRepulsion(stiffness=3.0, radius=1.3)])
def test_force_is_minus_energy_gradient_in_a_periodic_box(dim, force):
    rng = np.random.default_rng(dim)
    lengths = np.full(dim, 5.5)
    domain = Domain(lower=np.zeros(dim), upper=lengths, periodic=[True] * dim)
    # Jittered lattice: no pair closer than ~0.9 σ, so forces stay moderate.
    grid = np.stack(np.meshgrid(*[np.arange(4)] * dim, indexing="ij"), -1).reshape(-1, dim)
    position = (grid + 0.5) * lengths / 4 + rng.uniform(-0.12, 0.12, grid.shape)
    analytic = np.zeros_like(position)
    force.accumulate(_ctx(position, domain), analytic)
    numeric = np.zeros_like(position)
    step = 1e-6
    for i in range(0, position.shape[0], 3):
        for k in range(dim):
            plus, minus = position.copy(), position.copy()
            plus[i, k] += step
            minus[i, k] -= step
            numeric[i, k] = -(force.energy(_ctx(plus, domain)) -
                              force.energy(_ctx(minus, domain))) / (2 * step)
    rows = slice(0, position.shape[0], 3)
    np.testing.assert_allclose(analytic[rows], numeric[rows], rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(analytic.sum(axis=0), 0.0, atol=1e-10)


def test_virial_pressure_equals_minus_energy_derivative_with_volume():
    """W = −d·V dE/dV under uniform scaling of positions and box (the virial theorem)."""
    rng = np.random.default_rng(5)
    lengths = np.full(3, 6.0)
    grid = np.stack(np.meshgrid(*[np.arange(5)] * 3, indexing="ij"), -1).reshape(-1, 3)
    position = (grid + 0.5) * lengths / 5 + rng.uniform(-0.1, 0.1, grid.shape)
    lj = LennardJones(cutoff=2.5, shift=True)

    def energy(scale):
        domain = Domain(lower=np.zeros(3), upper=lengths * scale, periodic=[True] * 3)
        return lj.energy(_ctx(position * scale, domain))

    domain = Domain(lower=np.zeros(3), upper=lengths, periodic=[True] * 3)
    virial = lj.virial(_ctx(position, domain))
    volume = float(np.prod(lengths))
    h = 1e-6
    # V ∝ s³, so dE/dV = (dE/ds) / (3 V) at s = 1.
    dE_dV = (energy(1 + h) - energy(1 - h)) / (2 * h) / (3 * volume)
    assert virial == pytest.approx(-3 * volume * dE_dV, rel=1e-6)


def test_pair_force_without_a_search_says_what_to_do():
    particles = Particles(2)
    particles.add(np.zeros((2, 2)))
    ctx = ForceContext(t=0.0, position=particles.position, velocity=particles.velocity,
                       mass=particles.mass, particles=particles)
    with pytest.raises(ValueError, match="NeighborSearch"):
        LennardJones().accumulate(ctx, np.zeros((2, 2)))
