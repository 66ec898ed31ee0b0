"""Backward Euler on stiff cloth: Jacobians, the filtered CG, pins, and the stability claim."""

from __future__ import annotations

import numpy as np
import pytest

from motes.cloth import cloth_grid
from motes.forces import DampedSprings, Gravity, LinearDrag
from motes.forces.base import ForceContext
from motes.linalg import filtered_cg
from motes.particles.system import ParticleSystem
from motes.state import FieldSpec, Particles
from motes.world.simulation import Simulation, SimulationError


def _cloth(stiffness=1e4, counts=(12, 12), spacing=0.05, mass=5e-4, damping=0.02,
           pin_corners=True, drag=0.0):
    grid = cloth_grid(counts, spacing, np.array([0.0, 0.0, 1.0]), vertical=True)
    particles = Particles(3, capacity=grid.position.shape[0],
                          fields={"pinned": FieldSpec(default=0.0)})
    particles.add(grid.position, None, mass)
    if pin_corners:
        pins = [grid.index(0, -1), grid.index(-1, -1)]
        particles.field("pinned")[pins] = 1.0
    pairs = np.concatenate([grid.structural, grid.shear, grid.bend])
    forces = [Gravity(acceleration=(0.0, 0.0, -9.81)),
              DampedSprings.from_positions(pairs, grid.position, stiffness=stiffness,
                                           damping=damping)]
    if drag:
        forces.append(LinearDrag(coefficient=drag))
    return ParticleSystem(particles=particles, forces=forces), grid


def _finite_difference(force, ctx, wrt):
    n, d = ctx.position.shape
    base = np.zeros((n, d))
    force.accumulate(ctx, base)
    columns = []
    h = 1e-7
    for k in range(n * d):
        x, v = ctx.position.copy(), ctx.velocity.copy()
        (x if wrt == "x" else v).reshape(-1)[k] += h
        moved = ForceContext(t=0.0, position=x, velocity=v, mass=ctx.mass,
                             particles=ctx.particles)
        out = np.zeros((n, d))
        force.accumulate(moved, out)
        columns.append(((out - base) / h).reshape(-1))
    return np.column_stack(columns)


@pytest.mark.parametrize("dim", [2, 3])
def test_spring_and_drag_jacobians_equal_finite_differences(dim):
    rng = np.random.default_rng(3)
    n = 6
    particles = Particles(dim)
    particles.add(rng.normal(size=(n, dim)), rng.normal(size=(n, dim)), 1.0)
    pairs = np.array([[0, 1], [1, 2], [2, 3], [3, 4], [4, 5], [0, 5], [1, 4]])
    springs = DampedSprings(pairs=pairs, rest_length=rng.uniform(0.5, 1.5, len(pairs)),
                            stiffness=rng.uniform(10, 100, len(pairs)),
                            damping=rng.uniform(0.1, 1.0, len(pairs)))
    ctx = ForceContext(t=0.0, position=particles.position, velocity=particles.velocity,
                       mass=particles.mass, particles=particles)
    for force in (springs, LinearDrag(coefficient=0.7)):
        stiffness, damping = force.jacobians(ctx)
        np.testing.assert_allclose(stiffness.toarray(), _finite_difference(force, ctx, "x"),
                                   rtol=1e-5, atol=1e-5)
        np.testing.assert_allclose(damping.toarray(), _finite_difference(force, ctx, "v"),
                                   rtol=1e-5, atol=1e-5)
    definite, _ = springs.jacobians(ctx, definite=True)
    dense = definite.toarray()
    np.testing.assert_allclose(dense, dense.T, atol=1e-12)
    assert np.linalg.eigvalsh(dense).max() <= 1e-9  # −K positive semi-definite


def test_filtered_cg_converges_to_its_tolerance_and_honours_the_filter():
    rng = np.random.default_rng(4)
    a = rng.normal(size=(40, 40))
    matrix = a @ a.T + 40 * np.eye(40)
    b = rng.normal(size=40)
    for tolerance in (1e-4, 1e-8, 1e-12):
        result = filtered_cg(lambda p: matrix @ p, b, diagonal=np.diag(matrix),
                             tolerance=tolerance)
        assert result.converged
        assert np.linalg.norm(b - matrix @ result.x) <= tolerance * np.linalg.norm(b) * 1.0001
    free = np.ones(40)
    free[:7] = 0.0
    result = filtered_cg(lambda p: matrix @ p, b, free=free, tolerance=1e-10)
    np.testing.assert_array_equal(result.x[:7], 0.0)
    # On the free unknowns it solves the reduced system exactly.
    reduced = matrix[7:, 7:]
    np.testing.assert_allclose(result.x[7:], np.linalg.solve(reduced, b[7:]), rtol=1e-6)


def test_pinned_particles_do_not_move():
    system, grid = _cloth()
    pins = [grid.index(0, -1), grid.index(-1, -1)]
    start = system.particles.position[pins].copy()
    for method, dt in (("backward_euler", 1 / 60), ("rk4", 2e-5)):
        system, _ = _cloth()
        simulation = Simulation(system=system, method=method, dt=dt, fps=60)
        simulation.run(frames=3)
        np.testing.assert_array_equal(system.particles.position[pins], start)
        assert np.all(system.particles.position[:, 2].min() < 1.0)  # the rest fell


def test_backward_euler_is_stable_for_stiff_cloth_where_explicit_methods_blow_up():
    """k_s = 10⁴ N/m, 0.5 g nodes: explicit methods need dt ≲ 10⁻⁴ s; backward Euler takes 1/60."""
    system, _ = _cloth(stiffness=1e4)
    simulation = Simulation(system=system, method="backward_euler", dt=1 / 60, fps=60)
    simulation.run(frames=120)  # two seconds
    speed = np.linalg.norm(system.particles.velocity, axis=1)
    assert np.all(np.isfinite(system.particles.position))
    assert speed.max() < 1.0  # hanging, settling
    pairs = system.forces[1].index_pairs
    initial = _cloth()[1].position
    rest = np.linalg.norm(initial[pairs[:, 0]] - initial[pairs[:, 1]], axis=1)
    lengths = system.forces[1].lengths(system.particles.position)
    assert np.max(np.abs(lengths / rest - 1)) < 0.05  # stiff: nearly inextensible
    solve = simulation.stepper.last_solve
    assert solve is not None and solve.converged and solve.iterations < 200
    for method in ("rk4", "verlet", "symplectic_euler"):
        system, _ = _cloth(stiffness=1e4)
        simulation = Simulation(system=system, method=method, dt=1 / 60, fps=60)
        with pytest.raises(SimulationError, match="blew up"):
            simulation.run(frames=120)


def test_forces_without_jacobians_are_differentiated_by_finite_differences():
    """A Jacobian-less force (f = −k x − c v, written as a user callable) takes the same
    backward-Euler step as the exact implicit Euler of that linear system."""
    from motes.forces import CallableForce
    from motes.ode import BackwardEuler

    rng = np.random.default_rng(8)
    stiffness, damping, dt = 400.0, 3.0, 0.05
    particles = Particles(3)
    particles.add(rng.normal(size=(5, 3)), rng.normal(size=(5, 3)), rng.uniform(0.5, 2.0, 5))
    force = CallableForce(function=lambda t, x, v, m: -stiffness * x - damping * v)
    system = ParticleSystem(particles=particles, forces=[force])
    y = system.state().copy()
    stepped, _ = BackwardEuler(tolerance=1e-12).step(system, 0.0, y, dt)
    # Exact: (M + h c + h² k) v₁ = M v₀ − h k x₀, x₁ = x₀ + h v₁, per particle.
    x0, v0 = y[:15].reshape(5, 3), y[15:].reshape(5, 3)
    m = particles.mass[:, None]
    v1 = (m * v0 - dt * stiffness * x0) / (m + dt * damping + dt * dt * stiffness)
    np.testing.assert_allclose(stepped[15:].reshape(5, 3), v1, rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(stepped[:15].reshape(5, 3), x0 + dt * v1, rtol=1e-6, atol=1e-9)
