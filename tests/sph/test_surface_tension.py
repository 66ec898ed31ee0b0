"""Akinci et al.'s surface tension: a square drop in zero gravity pulls itself round.

A 2-D drop minimises its perimeter at fixed area: from a square of side L (farthest
particle L/√2 from the centre) it tends to the circle of radius L/√π, 0.80 of that
distance, and oscillates about it. The pair forces are antisymmetric, so without the
(non-conservative at a free surface) viscosity the momentum stays zero to round-off.

Why there is no Laplace-pressure or oscillation-period check (Rayleigh's ω² = 6σ/(ρR³) in
2-D): Akinci et al.'s (2013) γ is the coefficient of a cohesion kernel and a curvature
term, not the physical surface tension σ — the pressure jump it makes across a drop of
radius R depends on the kernel's support h and the particle spacing, not only on γ/R. A
physical check needs γ calibrated against σ first (or a continuum-surface-force model
whose coefficient is σ); until then this test checks what the model promises — the drop
rounds up and keeps its momentum — and claims nothing about σ.
"""

from __future__ import annotations

import numpy as np
import pytest

from motes.particles.system import ParticleSystem
from motes.sph import DFSPH, PRESSURE_SOLVERS, WCSPH, SPHFluid, SPHStepper, fluid_block
from motes.state import Particles
from motes.world.simulation import Simulation

SIDE, SPACING = 0.04, 0.002


def _drop(solver: str, gamma: float) -> tuple[Simulation, Particles]:
    pressure = DFSPH() if solver == "dfsph" else WCSPH(sound_speed=5.0)
    fluid = SPHFluid(spacing=SPACING, dim=2, viscosity=0.0,
                     surface_tension=gamma)
    block = fluid_block([0.0, 0.0], [SIDE, SIDE], SPACING)
    particles = Particles(2, capacity=len(block))
    particles.add(block, None, fluid.particle_mass)
    simulation = Simulation(system=ParticleSystem(particles=particles),
                            method=SPHStepper(fluid, pressure, max_step=1e-3), dt=1e-4, fps=50)
    return simulation, particles


def _farthest(particles: Particles) -> float:
    centre = particles.position.mean(axis=0)
    return float(np.linalg.norm(particles.position - centre, axis=1).max())


@pytest.mark.parametrize("solver", sorted(PRESSURE_SOLVERS))
def test_square_drop_rounds_up_and_keeps_its_momentum(solver):
    simulation, particles = _drop(solver, gamma=0.5)
    start = _farthest(particles)
    ratios = []
    for frame in range(20):  # 0.4 s
        simulation.advance_frame()
        if frame >= 4:
            ratios.append(_farthest(particles) / start)
        momentum = (particles.mass[:, None] * particles.velocity).sum(axis=0)
        assert np.abs(momentum).max() < 1e-12 * particles.mass.sum()
    circle = np.sqrt(2.0 / np.pi)  # (L/√π) / (L/√2)
    assert circle - 0.05 < np.mean(ratios) < 0.95
    assert min(ratios) > circle - 0.08


def test_without_surface_tension_the_square_stays_square():
    simulation, particles = _drop("dfsph", gamma=0.0)
    start = _farthest(particles)
    simulation.run(frames=5)
    assert _farthest(particles) == pytest.approx(start, rel=1e-6)
