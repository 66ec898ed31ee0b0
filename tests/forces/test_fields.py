"""Gravity and drag against closed forms; user forces."""

import numpy as np
import pytest

from motes.forces import CallableForce, ForceContext, Gravity, LinearDrag
from motes.particles.system import ParticleSystem
from motes.state import Particles
from motes.world.simulation import Simulation


def test_projectile_with_gravity_and_drag_matches_closed_form():
    """m v̇ = m g − k v: v = v∞ + (v0 − v∞) e^(−t/τ), τ = m/k, v∞ = g τ."""
    mass, k = 2.0, 0.8
    g = np.array([0.0, 0.0, -9.81])
    v0 = np.array([3.0, 1.0, 10.0])
    particles = Particles(3)
    particles.add([[0.0, 0.0, 0.0]], [v0], mass=mass)
    system = ParticleSystem(particles=particles, forces=[Gravity(acceleration=g),
                                                         LinearDrag(coefficient=k)])
    simulation = Simulation(system=system, method="rk4", dt=1e-3, fps=10)
    simulation.run(frames=20)
    t, tau = 2.0, mass / k
    v_inf = g * tau
    velocity = v_inf + (v0 - v_inf) * np.exp(-t / tau)
    position = v_inf * t + (v0 - v_inf) * tau * (1 - np.exp(-t / tau))
    np.testing.assert_allclose(particles.velocity[0], velocity, rtol=1e-10)
    np.testing.assert_allclose(particles.position[0], position, rtol=1e-10)


def test_gravity_energy_is_potential_of_its_force():
    particles = Particles(2)
    particles.add([[1.0, 2.0], [0.0, -3.0]], mass=[1.0, 4.0])
    ctx = ForceContext(t=0.0, position=particles.position, velocity=particles.velocity,
                       mass=particles.mass, particles=particles)
    gravity = Gravity(acceleration=(0.0, -9.81))
    assert gravity.energy(ctx) == pytest.approx(9.81 * (1.0 * 2.0 + 4.0 * -3.0))
    force = np.zeros((2, 2))
    gravity.accumulate(ctx, force)
    np.testing.assert_allclose(force, [[0.0, -9.81], [0.0, -4 * 9.81]])


def test_gravity_dimension_mismatch_is_reported():
    particles = Particles(2)
    particles.add([[0.0, 0.0]])
    ctx = ForceContext(t=0.0, position=particles.position, velocity=particles.velocity,
                       mass=particles.mass, particles=particles)
    with pytest.raises(ValueError, match="3 components for a 2-D"):
        Gravity(acceleration=(0, 0, -1)).accumulate(ctx, np.zeros((1, 2)))


def test_callable_force_sees_the_stage_state():
    """A central spring x'' = −x given as a Python callable reproduces cos t."""
    particles = Particles(2)
    particles.add([[1.0, 0.0]], [[0.0, 1.0]])
    force = CallableForce(function=lambda t, x, v, m: -x * m[:, None])
    system = ParticleSystem(particles=particles, forces=[force])
    Simulation(system=system, method="rk4", dt=0.01, fps=1).run(frames=3)
    np.testing.assert_allclose(particles.position[0], [np.cos(3.0), np.sin(3.0)], atol=1e-9)


def test_callable_force_with_wrong_shape_is_reported():
    particles = Particles(2)
    particles.add([[1.0, 0.0]])
    system = ParticleSystem(particles=particles, forces=[
        CallableForce(function=lambda t, x, v, m: np.zeros(3))])
    with pytest.raises(ValueError, match="shape"):
        system.derivative(0.0, system.state(), np.empty_like(system.state()))


def test_negative_drag_is_refused():
    with pytest.raises(ValueError, match=r"drag coefficient must be ≥ 0, got -1\.0"):
        LinearDrag(coefficient=-1.0)


def _ctx(position, velocity=None, mass=None):
    particles = Particles(position.shape[1])
    particles.add(position, velocity, 1.0 if mass is None else mass)
    return ForceContext(t=0.0, position=particles.position, velocity=particles.velocity,
                        mass=particles.mass, particles=particles)


def test_attractor_force_is_minus_the_gradient_of_its_potential():
    from motes.forces import Attractor

    attractor = Attractor(center=(0.3, -0.2, 0.1), strength=2.0, softening=0.2)
    rng = np.random.default_rng(1)
    position = rng.normal(size=(30, 3))
    mass = rng.uniform(0.5, 2.0, 30)
    force = np.zeros_like(position)
    attractor.accumulate(_ctx(position, mass=mass), force)
    h = 1e-6
    numeric = np.zeros_like(position)
    for i in range(30):
        for k in range(3):
            plus, minus = position.copy(), position.copy()
            plus[i, k] += h
            minus[i, k] -= h
            numeric[i, k] = -(attractor.energy(_ctx(plus, mass=mass))
                              - attractor.energy(_ctx(minus, mass=mass))) / (2 * h)
    np.testing.assert_allclose(force, numeric, rtol=1e-6, atol=1e-9)


def test_vortex_flow_swirls_about_its_axis_and_is_divergence_free():
    from motes.forces import Vortex

    vortex = Vortex(center=(0.5, 0.0, 0.0), axis=(0.0, 0.3, 1.0), angular_speed=2.0,
                    radius=0.8, coefficient=1.0)
    axis = np.array([0.0, 0.3, 1.0]) / np.linalg.norm([0.0, 0.3, 1.0])

    def flow(points):
        # With v = 0 and m = c = 1 the force is the flow velocity itself.
        out = np.zeros_like(points)
        vortex.accumulate(_ctx(points), out)
        return out

    rng = np.random.default_rng(2)
    points = rng.normal(0.0, 0.6, (200, 3))
    u = flow(points)
    np.testing.assert_allclose(u @ axis, 0.0, atol=1e-12)  # no flow along the axis
    offset = points - np.array([0.5, 0.0, 0.0])
    np.testing.assert_allclose(np.einsum("ij,ij->i", u, offset), 0.0, atol=1e-12)  # no radial
    h = 1e-5
    divergence = sum((flow(points + h * e)[:, k] - flow(points - h * e)[:, k]) / (2 * h)
                     for k, e in enumerate(np.eye(3)))
    assert np.max(np.abs(divergence)) < 1e-8
