"""Damped springs: the lecture's formula, f = −∇E, Newton's third law, dissipation."""

import numpy as np
import pytest

from motes.forces import DampedSprings, ForceContext
from motes.state import Particles


def _context(position, velocity):
    particles = Particles(position.shape[1])
    particles.add(position, velocity)
    return ForceContext(t=0.0, position=particles.position, velocity=particles.velocity,
                        mass=particles.mass, particles=particles)


def _random_network(dim, rng, n=12, m=30):
    pairs = []
    while len(pairs) < m:
        a, b = rng.integers(0, n, 2)
        if a != b:
            pairs.append((a, b))
    return np.array(pairs), rng.normal(size=(n, dim)), rng.normal(size=(n, dim))


@pytest.mark.parametrize("dim", [2, 3])
def test_force_is_minus_energy_gradient(dim):
    rng = np.random.default_rng(3)
    pairs, x, v = _random_network(dim, rng)
    springs = DampedSprings(pairs=pairs, rest_length=rng.uniform(0.5, 1.5, len(pairs)),
                            stiffness=rng.uniform(1, 10, len(pairs)), damping=0.0)
    ctx = _context(x, v)
    force = np.zeros_like(x)
    springs.accumulate(ctx, force)
    step = 1e-6
    gradient = np.zeros_like(x)
    for i in range(x.shape[0]):
        for k in range(dim):
            plus, minus = x.copy(), x.copy()
            plus[i, k] += step
            minus[i, k] -= step
            gradient[i, k] = (springs.energy(_context(plus, v)) -
                              springs.energy(_context(minus, v))) / (2 * step)
    np.testing.assert_allclose(force, -gradient, rtol=1e-6, atol=1e-7)


@pytest.mark.parametrize("dim", [2, 3])
def test_internal_forces_sum_to_zero(dim):
    rng = np.random.default_rng(4)
    pairs, x, v = _random_network(dim, rng)
    springs = DampedSprings(pairs=pairs, rest_length=1.0, stiffness=5.0, damping=2.0)
    force = np.zeros_like(x)
    springs.accumulate(_context(x, v), force)
    np.testing.assert_allclose(force.sum(axis=0), 0.0, atol=1e-12)
    # Torque too: central forces exert no net torque about the origin (3-D cross product).
    if dim == 3:
        np.testing.assert_allclose(np.cross(x, force).sum(axis=0), 0.0, atol=1e-11)


def test_matches_the_lecture_formula_for_one_spring():
    x = np.array([[0.0, 0.0, 0.0], [2.0, 1.0, 0.0]])
    v = np.array([[0.5, 0.0, 0.0], [0.0, -1.0, 0.0]])
    ks, kd, r = 3.0, 0.7, 1.2
    springs = DampedSprings(pairs=[[0, 1]], rest_length=r, stiffness=ks, damping=kd)
    force = np.zeros_like(x)
    springs.accumulate(_context(x, v), force)
    ell, ell_dot = x[0] - x[1], v[0] - v[1]  # l and l̇ of the formula
    length = np.linalg.norm(ell)
    expected = -(ks * (length - r) + kd * ell_dot @ ell / length) * ell / length
    np.testing.assert_allclose(force[0], expected, rtol=1e-14)
    np.testing.assert_allclose(force[1], -expected, rtol=1e-14)


def test_damping_only_removes_energy():
    """Power of the damping term, Σ f·v, is −k_d (l̇·l̂)² ≤ 0."""
    rng = np.random.default_rng(5)
    pairs, x, v = _random_network(3, rng)
    rest = np.linalg.norm(x[pairs[:, 0]] - x[pairs[:, 1]], axis=1)  # at rest: no elastic force
    springs = DampedSprings(pairs=pairs, rest_length=rest, stiffness=10.0, damping=1.5)
    force = np.zeros_like(x)
    springs.accumulate(_context(x, v), force)
    assert np.sum(force * v) < 0


def test_index_out_of_range_is_reported():
    springs = DampedSprings(pairs=[[0, 5]], rest_length=1.0, stiffness=1.0)
    with pytest.raises(IndexError, match="out of range"):
        springs.accumulate(_context(np.zeros((2, 2)), np.zeros((2, 2))), np.zeros((2, 2)))


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [({"pairs": [[0, 0]]}, "two different particles"), ({"pairs": [[-1, 0]]}, "indices must be"),
     ({"pairs": [[0, 1]], "stiffness": -1.0}, "spring stiffness must be finite and ≥ 0")],
)
def test_bad_springs_are_refused(kwargs, message):
    values = {"pairs": [[0, 1]], "rest_length": 1.0, "stiffness": 1.0, **kwargs}
    with pytest.raises(ValueError, match=message):
        DampedSprings(**values)
