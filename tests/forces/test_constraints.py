"""Hard constraints (Witkin 1997): Jacobians, drift, and energy of a frictionless pendulum."""

from __future__ import annotations

import numpy as np
import pytest

from motes.forces import Gravity
from motes.forces.constraints import CircleWire, ConstraintSolver, Distance, Pin
from motes.particles.system import ParticleSystem
from motes.state import Particles
from motes.world.simulation import Simulation


@pytest.mark.parametrize("constraint", [
    Distance(pairs=[[0, 1], [1, 2]], lengths=[1.0, 0.5]),
    CircleWire(particle=1, center=[0.1, -0.2, 0.3], radius=1.0, normal=[0.0, 1.0, 1.0]),
    Pin(particle=2, point=[1.0, 2.0, 3.0]),
])
def test_jacobian_and_rates_equal_finite_differences(constraint):
    rng = np.random.default_rng(2)
    x, v = rng.normal(size=(3, 3)), rng.normal(size=(3, 3))
    solver = ConstraintSolver(constraints=[constraint])
    value, rate, jdot_qdot, jacobian = solver.stack(x, v)
    h = 1e-6
    numeric = np.column_stack([
        (solver.drift(x + h * np.eye(9)[k].reshape(3, 3)) - value) / h for k in range(9)])
    np.testing.assert_allclose(jacobian.toarray(), numeric, atol=1e-5)
    np.testing.assert_allclose(rate, jacobian @ v.ravel(), atol=1e-12)  # Ċ = J q̇
    # J̇q̇ = d/dt (J) q̇ by finite differences along the motion.
    later = solver.stack(x + h * v, v)[3]
    np.testing.assert_allclose(jdot_qdot, ((later - jacobian) / h) @ v.ravel(), atol=1e-4)


def _bead(dt, method="rk4"):
    particles = Particles(2)
    particles.add([[1.0, 0.0]], [[0.0, 0.0]], 1.0)
    solver = ConstraintSolver(constraints=[CircleWire(particle=0, center=[0, 0], radius=1.0)])
    system = ParticleSystem(particles=particles, forces=[Gravity(acceleration=(0.0, -9.81))],
                            constraints=solver)
    return Simulation(system=system, method=method, dt=dt, fps=1.0 / dt), solver


def _chain(links=20, length=0.1):
    particles = Particles(2)
    x = np.column_stack([np.arange(links + 1) * length, np.zeros(links + 1)])
    particles.add(x, None, 0.05)
    pairs = np.column_stack([np.arange(links), np.arange(1, links + 1)])
    solver = ConstraintSolver(constraints=[Distance(pairs=pairs, lengths=length),
                                           Pin(particle=0, point=[0.0, 0.0])])
    system = ParticleSystem(particles=particles, forces=[Gravity(acceleration=(0.0, -9.81))],
                            constraints=solver)
    return system, solver


@pytest.mark.slow
def test_bead_on_wire_drift_stays_below_1e_minus_6_over_ten_thousand_steps():
    simulation, solver = _bead(1e-3)
    worst = 0.0
    for _ in range(100):
        simulation.run(frames=100)
        radius = np.linalg.norm(simulation.system.particles.position[0])
        worst = max(worst, abs(radius - 1.0))
    assert simulation.steps == 10_000
    assert worst < 1e-6
    assert solver.last_solve is not None and solver.last_solve.converged


@pytest.mark.slow
def test_twenty_link_rod_chain_drift_stays_below_1e_minus_6_over_ten_thousand_steps():
    system, _ = _chain()
    simulation = Simulation(system=system, method="rk4", dt=5e-4, fps=2000.0)
    worst, lowest = 0.0, 0.0
    for _ in range(100):
        simulation.run(frames=100)
        x = system.particles.position
        lowest = min(lowest, float(x[-1, 1]))
        lengths = np.linalg.norm(x[1:] - x[:-1], axis=1)
        worst = max(worst, float(np.max(np.abs(lengths / 0.1 - 1.0))),
                    float(np.linalg.norm(x[0])) / 0.1)
    assert simulation.steps == 10_000
    assert worst < 1e-6
    assert lowest < -1.5  # the 2 m chain did swing down


@pytest.mark.slow
def test_frictionless_pendulum_conserves_energy_to_the_integrators_order():
    """Energy error of the bead pendulum after 2 s falls at RK4's fourth order.

    The constraint feedback's own 100 rad/s dynamics keep dt = 2 ms out of the asymptotic
    range (ratio 9.9 to 1 ms), so the order is fitted from 1, 0.5 and 0.25 ms: each halving
    must give log₂(ratio) = 4 ± 0.3 (16× per halving; earlier measurements 13.5 and 14.8).
    """
    errors = []
    for dt in (1e-3, 5e-4, 2.5e-4):
        simulation, _ = _bead(dt)
        system = simulation.system

        def energy(system=system):
            return system.kinetic_energy() + 9.81 * float(system.particles.position[0, 1])

        start = energy()
        simulation.run(duration=2.0)
        errors.append(abs(energy() - start))
    assert errors[-1] < 1e-10
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    np.testing.assert_allclose(orders, 4.0, atol=0.3)


def test_backward_euler_refuses_hard_constraints():
    simulation, _ = _bead(1e-2, method="backward_euler")
    with pytest.raises(ValueError, match="hard constraints"):
        simulation.run(frames=1)
