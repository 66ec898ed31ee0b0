"""ParticleSystem: the phase-space derivative, energies, and the fused pointwise RK step."""

import numpy as np
import pytest

from motes.forces import CallableForce, DampedSprings, Gravity, LinearDrag
from motes.ode import METHODS, ExplicitRK
from motes.ode.integrate import FunctionSystem
from motes.particles.system import ParticleSystem
from motes.state import Particles

RK_METHODS = sorted(name for name, cls in METHODS.items() if issubclass(cls, ExplicitRK))


def _system(dim, forces, n=2000, seed=0):
    rng = np.random.default_rng(seed)
    particles = Particles(dim)
    particles.add(rng.normal(size=(n, dim)), rng.normal(size=(n, dim)),
                  mass=rng.uniform(0.5, 2.0, n))
    return ParticleSystem(particles=particles, forces=forces)


@pytest.mark.parametrize("dim", [2, 3])
def test_derivative_is_velocity_then_force_over_mass(dim):
    g = np.arange(1.0, dim + 1)
    system = _system(dim, [Gravity(acceleration=g), LinearDrag(coefficient=0.3)], n=5)
    y = system.state().copy()
    out = np.empty_like(y)
    system.derivative(0.0, y, out)
    p = system.particles
    np.testing.assert_array_equal(out[: 5 * dim], y[5 * dim :])
    expected = g - 0.3 * p.velocity / p.mass[:, None]
    np.testing.assert_allclose(out[5 * dim :].reshape(5, dim), expected, rtol=1e-14)


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("name", RK_METHODS)
def test_fused_pointwise_step_equals_the_stage_by_stage_step(name, dim):
    g = (0.0, -9.81) if dim == 2 else (0.0, 0.0, -9.81)
    system = _system(dim, [Gravity(acceleration=g), LinearDrag(coefficient=0.7)], n=1500)
    stepper = ExplicitRK(METHODS[name].tableau)
    y = system.state().copy()
    fused, _ = stepper.step(system, 0.3, y, 0.01)
    fused = fused.copy()
    # FunctionSystem hides the fused capability, so the generic stage path runs.
    generic, _ = ExplicitRK(METHODS[name].tableau).step(FunctionSystem(system, y), 0.3, y, 0.01)
    np.testing.assert_allclose(fused, generic, rtol=1e-13, atol=1e-15)


def test_a_fused_step_of_the_live_state_is_taken_in_place_with_the_same_bits():
    system = _system(3, [Gravity(acceleration=(0.0, 0.0, -9.81)), LinearDrag(coefficient=0.7)],
                     n=1500)
    on_copy, _ = ExplicitRK(METHODS["rk4"].tableau).step(system, 0.3, system.state().copy(),
                                                         0.01)
    on_copy = on_copy.copy()
    live = system.state()
    result, _ = ExplicitRK(METHODS["rk4"].tableau).step(system, 0.3, live, 0.01)
    assert system.particles.holds_state(result)  # nothing left for set_state to copy
    np.testing.assert_array_equal(live, on_copy)


def test_coupled_forces_use_the_generic_path():
    springs = DampedSprings(pairs=[[0, 1]], rest_length=1.0, stiffness=1.0)
    assert _system(3, [springs], n=2).fused_plan is None
    assert _system(3, [CallableForce(function=lambda t, x, v, m: 0 * x)], n=2).fused_plan is None
    assert _system(3, [Gravity(acceleration=(0, 0, -1))], n=2).fused_plan is not None


def test_energy_of_a_spring_pair_is_conserved_by_verlet():
    particles = Particles(2)
    particles.add([[0.0, 0.0], [1.5, 0.0]], [[0.0, 0.3], [0.0, -0.3]])
    system = ParticleSystem(particles=particles, forces=[
        DampedSprings(pairs=[[0, 1]], rest_length=1.0, stiffness=4.0)])
    from motes.world.simulation import Simulation

    energy = system.kinetic_energy() + system.potential_energy()
    energies = []
    Simulation(system=system, method="verlet", dt=1e-3, fps=20, observers=[
        lambda s: energies.append(system.kinetic_energy() + system.potential_energy())
    ]).run(frames=200)
    assert np.max(np.abs(np.array(energies) - energy)) < 1e-5 * energy
