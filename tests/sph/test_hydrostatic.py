"""A 2-D water column at rest in a tank, for every registered pressure solver.

Checked against hydrostatics: the density stays at ρ0 (within 1 % for WCSPH, 0.1 % for
DFSPH — the issue's bounds), the bottom row's pressure averages ρ g H over the steps of
the last 5 s, and no particle crosses a wall in 10 s.

The bottom row carries the floor's load: a particle half a spacing above two rows of
lattice wall samples feels ``2 V Σ_b V_b ∂W/∂y = 1.011 dx`` per unit pressure (2-D,
computed from the kernel), so its pressure is the floor pressure ρ g H, not the
pressure ρ g (H − dx/2) at its own height. Measured: +2.5 % (WCSPH) and +1.4 % (DFSPH);
worst mean density error after the first second 0.45 % and 0.010 %.
The column is 20 spacings tall: the free surface's thin neighbourhoods shift the pressure
by a fraction of a spacing's depth, a larger share of a shorter column.

DFSPH's pressure is a Lagrange multiplier: a solve that stops at a mean density error
``ε`` fixes the column's slowest pressure mode only to about ``ρ0 ε H² / Δt²`` (1,000 Pa,
half of ρgH, for ε = 10⁻⁴ and Δt = 2 ms), so single steps scatter around ρgH (±41 %)
while their average is hydrostatic. A tight solve (ε = 10⁻⁶) holds every step's bottom
pressure near ρgH (spread 1.4 %, mean +3.7 %), which the last test checks.
"""

from __future__ import annotations

import numpy as np
import pytest

from motes.forces import Gravity
from motes.particles.system import ParticleSystem
from motes.sph import (
    DFSPH,
    PRESSURE_SOLVERS,
    WCSPH,
    PressureSolver,
    SPHFluid,
    SPHStepper,
    container_samples,
    fluid_block,
)
from motes.sph.neighbourhood import Neighbourhood
from motes.state import Particles
from motes.world.simulation import Simulation

SPACING, WIDTH, HEIGHT, REST, G = 0.01, 0.05, 0.2, 1000.0, 9.81
DENSITY_BOUND = {"wcsph": 0.01, "dfsph": 0.001}
SOLVERS: dict[str, PressureSolver] = {"wcsph": WCSPH(sound_speed=20.0), "dfsph": DFSPH()}


def _column(solver: PressureSolver) -> tuple[Simulation, SPHFluid]:
    walls = container_samples([0.0, 0.0], [WIDTH, 2 * HEIGHT], SPACING)
    probe = SPHFluid(spacing=SPACING, dim=2)
    fluid = SPHFluid(spacing=SPACING, dim=2, rest_density=REST, viscosity=5e-3, boundary=walls,
                     boundary_volume=np.full(len(walls), probe.lattice_volume))
    block = fluid_block([0.0, 0.0], [WIDTH, HEIGHT], SPACING)
    particles = Particles(2, capacity=len(block))
    particles.add(block, None, fluid.particle_mass)
    system = ParticleSystem(particles=particles, forces=[Gravity(acceleration=(0.0, -G))])
    stepper = SPHStepper(fluid, solver, max_step=2e-3)
    return Simulation(system=system, method=stepper, dt=1e-4, fps=20), fluid


def test_every_solver_is_tested():
    assert set(SOLVERS) == set(PRESSURE_SOLVERS) == set(DENSITY_BOUND)


def _bottom_pressures(solver: PressureSolver, particles: Particles) -> list[float]:
    """Record the bottom row's mean pressure after every density solve."""
    record: list[float] = []
    solve = solver.density_solve

    def recorded(hood: Neighbourhood, velocity: np.ndarray, dt: float) -> None:
        solve(hood, velocity, dt)
        bottom = particles.position[:, 1] < SPACING
        record.append(float(solver.pressure[bottom].mean()))  # type: ignore[attr-defined]

    solver.density_solve = recorded  # type: ignore[method-assign]
    return record


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(PRESSURE_SOLVERS))
def test_column_at_rest_holds_density_pressure_and_walls(name):
    simulation, fluid = _column(SOLVERS[name])
    particles = simulation.system.particles
    bottom_pressure = _bottom_pressures(SOLVERS[name], particles)
    worst, first_late_step = 0.0, 0
    for frame in range(200):  # 10 s
        simulation.advance_frame()
        x = particles.position
        assert np.all((x[:, 0] > 0) & (x[:, 0] < WIDTH) & (x[:, 1] > 0)), f"leak at {frame}"
        if frame >= 20:  # after the first second's settling
            worst = max(worst, fluid.state_summary()["mean_density_error"])
        if frame == 99:
            first_late_step = len(bottom_pressure)
    assert worst < DENSITY_BOUND[name]
    assert fluid.state_summary()["max_density_error"] < 10 * DENSITY_BOUND[name]
    hydrostatic = REST * G * HEIGHT
    late = np.array(bottom_pressure[first_late_step:])
    assert abs(late.mean() / hydrostatic - 1.0) < 0.05
    # Every particle still carries its mass: the volume is the block's, to 1 %.
    assert abs(fluid.volume() / (WIDTH * HEIGHT) - 1.0) < 0.01


@pytest.mark.slow
def test_tight_dfsph_solve_holds_every_steps_pressure():
    solver = DFSPH(density_tolerance=1e-6, max_iterations=200)
    simulation, _ = _column(solver)
    bottom_pressure = _bottom_pressures(solver, simulation.system.particles)
    for _ in range(60):  # 3 s; the last 2 s checked
        simulation.advance_frame()
    late = np.array(bottom_pressure[-1000:]) / (REST * G * HEIGHT)
    assert abs(late.mean() - 1.0) < 0.05
    assert late.std() < 0.03
