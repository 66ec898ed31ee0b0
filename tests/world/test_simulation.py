"""Simulation: frame schedule, observers, adaptive steps, blow-up detection."""

import numpy as np
import pytest

from motes.forces import CallableForce, DampedSprings, Gravity
from motes.particles.system import ParticleSystem
from motes.state import Particles
from motes.world.simulation import Simulation, SimulationError


def _spring_pair(stiffness=100.0):
    particles = Particles(3)
    particles.add([[0.0, 0.0, 0.0], [1.2, 0.0, 0.0]], mass=[1.0, 1.0])
    springs = DampedSprings(pairs=[[0, 1]], rest_length=1.0, stiffness=stiffness)
    return ParticleSystem(particles=particles, forces=[springs]), particles


def test_observers_see_every_frame_at_exact_times():
    system, _ = _spring_pair()
    times = []
    simulation = Simulation(system=system, method="rk4", dt=0.007, fps=24,
                            observers=[lambda s: times.append(s.t)])
    simulation.run(frames=48)
    np.testing.assert_allclose(times, np.arange(49) / 24, rtol=0, atol=1e-15)
    assert simulation.frame == 48


def test_two_body_spring_oscillates_at_the_analytic_frequency():
    """Reduced mass μ = ½: ω = √(2k/m), separation 1 + 0.2 cos ωt."""
    system, particles = _spring_pair(stiffness=50.0)
    simulation = Simulation(system=system, method="rk4", dt=1e-3, fps=10)
    simulation.run(frames=10)
    omega = np.sqrt(2 * 50.0)
    separation = particles.position[1, 0] - particles.position[0, 0]
    assert separation == pytest.approx(1.0 + 0.2 * np.cos(omega * 1.0), abs=1e-8)
    np.testing.assert_allclose(system.momentum(), 0.0, atol=1e-14)


@pytest.mark.parametrize("method", ["rk45", "bs23"])
def test_error_controlled_steps_conserve_energy(method):
    system, _ = _spring_pair()
    energy = system.kinetic_energy() + system.potential_energy()
    simulation = Simulation(system=system, method=method, rtol=1e-9, atol=1e-12, fps=30)
    simulation.run(duration=2.0)
    assert simulation.steps > 0
    assert system.kinetic_energy() + system.potential_energy() == pytest.approx(energy, rel=1e-6)


def test_blow_up_is_reported_with_the_frame_and_keeps_the_last_good_state():
    particles = Particles(2)
    particles.add([[1.0, 0.0]])
    explode = CallableForce(function=lambda t, x, v, m: np.where(t > 0.5, np.inf, 0.0) * x)
    system = ParticleSystem(particles=particles, forces=[explode, Gravity(acceleration=(0, -1))])
    simulation = Simulation(system=system, method="rk4", dt=0.01, fps=10)
    with pytest.raises(SimulationError, match="frame 6"):
        simulation.run(frames=10)
    assert np.isfinite(particles.state()).all()


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [({"dt": 0.0}, "dt must be > 0"), ({"dt": -1.0}, "dt must be > 0"),
     ({"fps": 0.0}, "fps must be > 0"), ({"method": "rk4"}, "fixed-step method; give dt"),
     ({"method": "nope"}, "nope")],
)
def test_bad_settings_are_refused(kwargs, message):
    system, _ = _spring_pair()
    settings = {"method": "rk4", "dt": 0.01, **kwargs}
    if kwargs == {"method": "rk4"}:
        settings.pop("dt")
    with pytest.raises(ValueError, match=message):
        Simulation(system=system, **settings)
