"""Colliders: restitution, resting contact, friction, and no particle left inside."""

import numpy as np
import pytest

from motes.contact.colliders import Box, Plane, Sphere
from motes.forces import Gravity
from motes.particles.system import ParticleSystem
from motes.state import Particles
from motes.world.simulation import Simulation

G = 9.81


def _drop(height, restitution, dt, frames, fps=100, friction=0.0, v0=(0.0, 0.0)):
    particles = Particles(2)
    particles.add([[0.0, height]], [v0])
    plane = Plane(point=(0.0, 0.0), normal=(0.0, 1.0), restitution=restitution, friction=friction)
    system = ParticleSystem(particles=particles, forces=[Gravity(acceleration=(0.0, -G))],
                            colliders=[plane])
    heights, xs = [], []

    def record(sim):
        heights.append(particles.position[0, 1])
        xs.append(particles.position[0, 0])

    # Observe every step, not just frames, to find the apex of each bounce.
    simulation = Simulation(system=system, method="rk4", dt=dt, fps=fps, observers=[record])
    simulation.run(frames=frames)
    return np.array(heights), np.array(xs), particles


@pytest.mark.parametrize("restitution", [0.5, pytest.param(0.8, marks=pytest.mark.slow)])
def test_rebound_height_is_restitution_squared(restitution):
    dt = 1e-4
    heights, _, _ = _drop(1.0, restitution, dt, frames=int(1.5 / dt), fps=1 / dt)
    first_impact = int(np.argmin(heights[: int(0.5 / dt)]))
    flight = 2 * restitution * np.sqrt(2 * 1.0 / G)  # time between first and second impact
    apex = heights[first_impact : first_impact + int(0.9 * flight / dt)].max()
    assert apex == pytest.approx(restitution**2, rel=2e-3)


def test_rebound_error_shrinks_with_the_step():
    errors = []
    for dt in (1e-3, 1e-4):
        heights, _, _ = _drop(1.0, 0.8, dt, frames=int(1.0 / dt), fps=1 / dt)
        first_impact = int(np.argmin(heights[: int(0.5 / dt)]))
        errors.append(abs(heights[first_impact:].max() - 0.64))
    assert errors[1] < errors[0] / 5


def test_ball_comes_to_rest_without_jitter_or_sinking():
    heights, _, _ = _drop(1.0, 0.7, 1.0 / 600, frames=800)
    assert heights.min() >= 0.0
    resting = heights[-200:]
    assert np.all(resting == 0.0)


def test_coulomb_friction_decelerates_a_sliding_particle_at_mu_g():
    mu, v0 = 0.3, 2.0
    heights, xs, particles = _drop(0.0, 0.0, 1e-3, frames=100, fps=100, friction=mu, v0=(v0, 0.0))
    stop_distance = v0**2 / (2 * mu * G)
    assert particles.velocity[0, 0] == 0.0
    assert xs[-1] == pytest.approx(stop_distance, rel=0.02)
    assert heights.min() >= 0.0


@pytest.mark.parametrize(
    "collider",
    [
        Plane(point=(0, 0, 0), normal=(0, 0, 1), restitution=0.6, friction=0.2),
        Sphere(center=(0, 0, 0), radius=1.0, inside=True, restitution=0.9),
        Sphere(center=(0, 0, -1.5), radius=1.0, restitution=0.4, friction=0.5),
        Box(lower=(-1, -1, -1), upper=(1, 1, 1), restitution=0.8, friction=0.1),
        Box(lower=(-0.5, -0.5, -2.0), upper=(0.5, 0.5, -0.5), inside=False, restitution=0.3),
    ],
    ids=["plane", "sphere-container", "sphere-solid", "box-container", "box-solid"],
)
def test_no_particle_ends_a_step_inside_a_collider(collider):
    rng = np.random.default_rng(7)
    particles = Particles(3)
    start = rng.uniform(-0.7, 0.7, (400, 3))
    start = start[collider.distance(start) > 0]
    particles.add(start, rng.normal(0, 3, start.shape))
    system = ParticleSystem(particles=particles, forces=[Gravity(acceleration=(0, 0, -G))],
                            colliders=[collider])
    worst = []

    def record(sim):
        worst.append(collider.distance(particles.position).min())

    simulation = Simulation(system=system, method="rk4", dt=1e-3, fps=50, observers=[record])
    simulation.run(frames=100)
    assert min(worst) >= -1e-12


def test_sphere_container_conserves_energy_with_elastic_walls():
    particles = Particles(2)
    particles.add([[0.2, 0.1]], [[1.3, -0.7]])
    system = ParticleSystem(particles=particles, colliders=[
        Sphere(center=(0, 0), radius=1.0, inside=True, restitution=1.0)])
    energy0 = system.kinetic_energy()
    Simulation(system=system, method="verlet", dt=1e-3, fps=10).run(frames=50)
    assert system.kinetic_energy() == pytest.approx(energy0, rel=1e-12)
    assert np.linalg.norm(particles.position[0]) <= 1.0 + 1e-12


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: Plane(point=(0, 0), normal=(0, 0)), "normal ≠ 0"),
        (lambda: Plane(point=(0, 0), normal=(0, 1), restitution=1.5),
         r"restitution must be in \[0, 1\], got 1.5"),
        (lambda: Sphere(center=(0, 0), radius=-1.0), "sphere radius must be > 0"),
        (lambda: Box(lower=(0, 0), upper=(0, 1)), "must be below upper"),
        (lambda: Box(lower=(0, 0), upper=(1, 1), friction=-0.1), "friction must be ≥ 0"),
    ],
)
def test_bad_colliders_are_refused(make, message):
    with pytest.raises(ValueError, match=message):
        make()
