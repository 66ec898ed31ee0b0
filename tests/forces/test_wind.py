"""Wind with gusts: the force matches its air velocity, gusts sweep downwind, fused == generic."""

from __future__ import annotations

import numpy as np
import pytest

from motes.forces import Wind
from motes.forces.base import ForceContext
from motes.ode import ExplicitRK, RungeKutta4
from motes.ode.integrate import FunctionSystem
from motes.particles.system import ParticleSystem
from motes.state import Particles


@pytest.mark.parametrize("dim", [2, 3])
def test_force_is_drag_toward_the_air_velocity(dim):
    rng = np.random.default_rng(1)
    particles = Particles(dim)
    particles.add(rng.normal(size=(50, dim)), rng.normal(size=(50, dim)),
                  rng.uniform(0.5, 2.0, 50))
    wind = Wind(direction=[1.0, 0.5, 0.0][:dim], speed=3.0, gust=1.5, coefficient=0.7, seed=4)
    ctx = ForceContext(t=2.3, position=particles.position, velocity=particles.velocity,
                       mass=particles.mass, particles=particles)
    out = np.zeros((50, dim))
    wind.accumulate(ctx, out)
    expected = 0.7 * (wind.air_velocity(particles.position, 2.3) - particles.velocity)
    np.testing.assert_allclose(out, expected, rtol=1e-12, atol=1e-12)


def test_gusts_vary_around_the_mean_and_travel_downwind():
    wind = Wind(direction=[1.0, 0.0, 0.0], speed=4.0, gust=2.0, gust_period=2.0, seed=7)
    times = np.linspace(0.0, 400.0, 40001)
    origin = np.zeros((1, 3))
    speed = np.array([wind.air_velocity(origin, t)[0, 0] for t in times[::10]])
    assert np.all(np.abs(speed - 4.0) <= 2.0 + 1e-12)
    assert speed.std() > 0.3  # it does gust
    assert abs(speed.mean() - 4.0) < 0.1
    downwind = np.array([[8.0, 0.0, 0.0]])
    # The gust felt at the origin at t arrives 8 m downwind 2 s later (8 m at 4 m/s).
    for t in (1.0, 5.5, 12.25):
        np.testing.assert_allclose(wind.air_velocity(downwind, t + 2.0),
                                   wind.air_velocity(origin, t), rtol=1e-12)
    steady = Wind(direction=[0.0, 1.0], speed=2.0)
    np.testing.assert_allclose(steady.air_velocity(np.ones((3, 2)), 9.0), [[0.0, 2.0]] * 3)


def test_fused_step_equals_the_stage_by_stage_step():
    rng = np.random.default_rng(2)
    particles = Particles(3)
    particles.add(rng.normal(size=(300, 3)), rng.normal(size=(300, 3)), 1.3)
    system = ParticleSystem(particles=particles, forces=[
        Wind(direction=[0.2, 1.0, 0.1], speed=2.0, gust=1.0, coefficient=0.5, seed=3)])
    y = system.state().copy()
    fused, _ = RungeKutta4().step(system, 0.7, y, 0.01)
    fused = fused.copy()
    generic, _ = ExplicitRK(RungeKutta4.tableau).step(FunctionSystem(system, y), 0.7, y, 0.01)
    np.testing.assert_allclose(fused, generic, rtol=1e-13, atol=1e-15)


def test_bad_wind():
    with pytest.raises(ValueError, match="direction"):
        Wind(direction=[0.0, 0.0], speed=1.0)
    with pytest.raises(ValueError, match="gust_period"):
        Wind(direction=[1.0, 0.0], speed=1.0, gust_period=0.0)
