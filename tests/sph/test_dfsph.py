"""DFSPH's factor α and the relaxed Jacobi loop, checked on a fluid block at rest."""

from __future__ import annotations

import numpy as np
import pytest

from motes.sph import DFSPH, SPHFluid, _kernels, container_samples, fluid_block

DT = 1e-3


def _block(dim: int) -> SPHFluid:
    spacing = 0.01
    size = [0.05] * (dim - 1) + [0.06]
    walls = container_samples([0.0] * dim, [*size[:-1], 0.2], spacing)
    probe = SPHFluid(spacing=spacing, dim=dim)
    fluid = SPHFluid(spacing=spacing, dim=dim, boundary=walls,
                     boundary_volume=np.full(len(walls), probe.lattice_volume))
    block = fluid_block([0.0] * dim, size, spacing)
    fluid.update(block, np.full(len(block), fluid.particle_mass))
    return fluid


def _response(fluid: SPHFluid) -> tuple[np.ndarray, np.ndarray]:
    """The matrix A of ``Δ(Δt div v) = −A k`` column by column, and α."""
    hood = fluid.neighbourhood
    assert hood is not None
    alpha, count = np.empty(fluid.n), np.empty(fluid.n, np.int64)
    mass, volume, n, rest = hood.mass, hood.boundary_volume, hood.n, hood.rest_density
    starts, indices, gradients = hood.starts, hood.indices, hood.gradients
    _kernels.dfsph_factors(mass, volume, n, starts, indices, gradients, rest, alpha, count)
    matrix = np.empty((fluid.n, fluid.n))
    divergence = np.empty(fluid.n)
    for i in range(fluid.n):
        velocity, unit = np.zeros((fluid.n, 3)), np.zeros(fluid.n)
        unit[i] = 1.0
        _kernels.apply_pressure(mass, volume, n, starts, indices, gradients, rest, unit,
                                1.0 / DT, velocity)
        _kernels.velocity_divergence(velocity, hood.boundary_velocity, mass, volume, n,
                                     starts, indices, gradients, rest, divergence)
        matrix[:, i] = -DT * divergence
    return matrix, alpha


@pytest.mark.parametrize("dim", [2, 3])
def test_alpha_is_the_inverse_of_the_diagonal_response(dim):
    matrix, alpha = _response(_block(dim))
    np.testing.assert_allclose(np.diag(matrix) * alpha, 1.0, rtol=1e-10)


@pytest.mark.parametrize("dim", [2, 3])
def test_chebyshev_spectrum_bounds_the_jacobi_matrix(dim):
    matrix, alpha = _response(_block(dim))
    eigenvalues = np.linalg.eigvals(alpha[:, None] * matrix).real
    # Unrelaxed Jacobi (ω = 1) would amplify the top mode; Chebyshev needs an upper bound.
    assert eigenvalues.max() > 2.0
    assert eigenvalues.max() < DFSPH().spectrum[1]
    assert eigenvalues.min() > 0


def test_density_solve_removes_the_compression_of_a_falling_step():
    fluid = _block(2)
    hood = fluid.neighbourhood
    assert hood is not None
    solver = DFSPH()
    velocity = np.zeros((fluid.n, 3))
    velocity[:, 1] = -9.81 * DT  # gravity's velocity after one step from rest
    solver.density_solve(hood, velocity, DT)
    divergence = np.empty(fluid.n)
    _kernels.velocity_divergence(velocity, hood.boundary_velocity, hood.mass,
                                 hood.boundary_volume, hood.n, hood.starts, hood.indices,
                                 hood.gradients, hood.rest_density, divergence)
    predicted = np.maximum(fluid.density / fluid.rest_density - 1 + DT * divergence, 0)
    assert predicted.mean() <= solver.density_tolerance
    assert solver.summary()["density_iterations"] >= solver.min_iterations


@pytest.mark.parametrize("dim", [2, 3])
def test_a_solve_whose_modes_pass_the_spectrum_recovers_instead_of_diverging(dim):
    """Chebyshev's weights for [0.01, 1.2] amplify the block's modes between 2.4 and 2.5
    (above the bound: as in an impact's crowd); the solve notices the rising error, goes
    back to its best pressure, widens the spectrum and still meets the tolerance."""
    fluid = _block(dim)
    hood = fluid.neighbourhood
    assert hood is not None
    solver = DFSPH(spectrum=(0.01, 1.2), density_tolerance=1e-6, max_iterations=300)
    velocity = np.zeros((fluid.n, 3))
    velocity[:, dim - 1] = -9.81 * DT
    solver.density_solve(hood, velocity, DT)
    assert solver.summary()["predicted_density_error"] <= 1e-6
    assert solver.summary()["density_iterations"] < 300
