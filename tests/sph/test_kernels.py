"""SPH kernels: normalised to 1, gradients equal finite differences, compact support."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import integrate

from motes.sph import KERNELS


@pytest.mark.parametrize("name", sorted(KERNELS))
@pytest.mark.parametrize("dim", [2, 3])
def test_kernel_integrates_to_one(name, dim):
    kernel, h = KERNELS[name], 0.7
    shell = (lambda r: 2 * np.pi * r) if dim == 2 else (lambda r: 4 * np.pi * r**2)
    total, _ = integrate.quad(lambda r: float(kernel.value(r, h, dim)) * shell(r), 0.0, h,
                              points=[h / 2], limit=200)
    assert total == pytest.approx(1.0, rel=1e-8)


@pytest.mark.parametrize("name", sorted(KERNELS))
@pytest.mark.parametrize("dim", [2, 3])
def test_gradient_equals_finite_differences(name, dim):
    kernel, h = KERNELS[name], 0.5
    rng = np.random.default_rng(3)
    points = rng.uniform(-0.3, 0.3, (40, dim))
    points = points[np.linalg.norm(points, axis=1) > 0.05]  # the viscosity kernel is singular at 0
    step = 1e-6
    numeric = np.stack([
        (kernel.value(np.linalg.norm(points + step * np.eye(dim)[k], axis=1), h, dim)
         - kernel.value(np.linalg.norm(points - step * np.eye(dim)[k], axis=1), h, dim))
        / (2 * step) for k in range(dim)], axis=1)
    np.testing.assert_allclose(kernel.gradient(points, h), numeric, rtol=1e-5, atol=1e-6)


@pytest.mark.parametrize("name", sorted(KERNELS))
def test_compact_support(name):
    kernel = KERNELS[name]
    assert kernel.value(1.0, 1.0, 3) == 0.0
    assert kernel.value(1.3, 1.0, 2) == 0.0
    np.testing.assert_array_equal(kernel.gradient(np.array([[1.2, 0.0, 0.0]]), 1.0), 0.0)


@pytest.mark.parametrize("dim", [2, 3])
def test_viscosity_laplacian_has_the_second_moment_of_a_normalised_kernel(dim):
    """∫ r² ∇²W dV = ∫ W ∇²(r²) dV = 2d for any normalised kernel of compact support."""
    kernel, h = KERNELS["viscosity"], 0.8
    shell = (lambda r: 2 * np.pi * r) if dim == 2 else (lambda r: 4 * np.pi * r**2)
    total, _ = integrate.quad(lambda r: float(kernel.laplacian(r, h, dim)) * r**2 * shell(r),
                              0.0, h)
    assert total == pytest.approx(2 * dim, rel=1e-9)


def test_viscosity_laplacian_is_exact_in_3d():
    kernel, h, step = KERNELS["viscosity"], 1.0, 1e-4
    r = np.linspace(0.2, 0.9, 8)

    def w(x):
        return kernel.value(x, h, 3)

    second = (w(r + step) - 2 * w(r) + w(r - step)) / step**2
    first = (w(r + step) - w(r - step)) / (2 * step)
    np.testing.assert_allclose(second + 2 * first / r, kernel.laplacian(r, h, 3), rtol=1e-5)
