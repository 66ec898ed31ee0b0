"""Long-time behaviour on the Kepler orbit (e = 0.5): energy and angular momentum are
invariants of the exact flow."""

import numpy as np
import pytest

from motes.lab.problems import KeplerOrbit
from motes.ode import integrate

KEPLER = KeplerOrbit(eccentricity=0.5)
PERIOD = 2.0 * np.pi
STEPS_PER_ORBIT = 100


def _energy_error_by_orbit(method: str, orbits: int) -> np.ndarray:
    """Max |ΔE|/|E0| within each orbit, shape (orbits,)."""
    result = integrate(KEPLER.rhs, KEPLER.initial_state(), (0.0, orbits * PERIOD),
                       dt=PERIOD / STEPS_PER_ORBIT, method=method)
    energy = KEPLER.energy(result.y)
    relative = np.abs(energy - energy[0]) / abs(energy[0])
    return relative[1:].reshape(orbits, STEPS_PER_ORBIT).max(axis=1)


def test_initial_conditions_are_the_published_ones():
    y0 = KEPLER.initial_state()
    assert KEPLER.energy(y0) == pytest.approx(-0.5, abs=1e-15)
    assert KEPLER.angular_momentum(y0) == pytest.approx(np.sqrt(0.75), abs=1e-15)


@pytest.mark.parametrize("method", ["verlet", "symplectic_euler"])
def test_symplectic_energy_error_stays_bounded_over_1000_orbits(method):
    per_orbit = _energy_error_by_orbit(method, 1000)
    assert per_orbit[899:].max() <= 1.1 * per_orbit[0]


@pytest.mark.slow
def test_rk4_energy_drifts_linearly():
    per_orbit = _energy_error_by_orbit("rk4", 1000)
    # Drift ∝ t: ten times the orbits, about ten times the error.
    assert per_orbit[999] > 100 * per_orbit[0]
    assert per_orbit[999] / per_orbit[99] == pytest.approx(10.0, rel=0.2)


def test_euler_energy_grows_every_orbit():
    result = integrate(KEPLER.rhs, KEPLER.initial_state(), (0.0, 20 * PERIOD),
                       dt=PERIOD / 1000, method="euler")
    energy_at_perihelion = KEPLER.energy(result.y[::1000])
    assert np.all(np.diff(energy_at_perihelion) > 0)


@pytest.mark.parametrize("method", ["verlet", "symplectic_euler"])
def test_symplectic_methods_conserve_angular_momentum_to_round_off(method):
    result = integrate(KEPLER.rhs, KEPLER.initial_state(), (0.0, 100 * PERIOD),
                       dt=PERIOD / STEPS_PER_ORBIT, method=method)
    momentum = KEPLER.angular_momentum(result.y)
    assert np.max(np.abs(momentum - momentum[0])) < 1e-12
