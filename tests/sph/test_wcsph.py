"""WCSPH at rest: a 2-D water column in a tank keeps its density and stays in the tank."""

from __future__ import annotations

import numpy as np

from motes.forces import Gravity
from motes.simulation import Simulation
from motes.sph.fluid import WCSPHFluid, wall_samples
from motes.state import Particles
from motes.system import ParticleSystem


def test_hydrostatic_column_keeps_density_within_one_percent_and_does_not_leak():
    dx, width, height, rest = 0.01, 0.1, 0.2, 1000.0
    grid = np.stack(np.meshgrid(np.arange(0.5 * dx, width, dx), np.arange(0.5 * dx, height, dx),
                                indexing="ij"), -1).reshape(-1, 2)
    particles = Particles(2, capacity=len(grid))
    particles.add(grid, None, rest * dx * dx)
    fluid = WCSPHFluid(spacing=dx, dim=2, rest_density=rest, sound_speed=30.0,
                       viscosity=5e-3, boundary=wall_samples([0, 0], [width, 0.4], dx))
    system = ParticleSystem(particles=particles,
                            forces=[Gravity(acceleration=(0.0, -9.81)), fluid])
    simulation = Simulation(system=system, method="symplectic_euler",
                            dt=0.5 * fluid.stable_step(), fps=20)
    worst = 0.0
    for _ in range(30):  # 1.5 s
        simulation.advance_frame()
        summary = fluid.state_summary()
        worst = max(worst, summary["max_density_error"])
        x = particles.position
        assert np.all((x[:, 0] > 0) & (x[:, 0] < width) & (x[:, 1] > 0))
    assert worst < 0.01
    assert fluid.state_summary()["mean_density_error"] < 0.005
    assert np.abs(particles.velocity).max() < 0.05  # at rest, up to acoustic jitter
    # Hydrostatic pressure of the bottom row, ρ g (H − dx/2), to 5 %: 1,909 Pa measured at 1 s.
    bottom = particles.position[:, 1] < dx
    expected = rest * 9.81 * (height - 0.5 * dx)
    assert abs(fluid.pressure[bottom].mean() / expected - 1.0) < 0.05
