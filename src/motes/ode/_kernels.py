"""Numba kernels shared by the Runge–Kutta steppers.

Each kernel exists in a serial and a parallel build: thread start-up costs more than
it saves on the small state vectors of textbook ODEs, so the stepper picks the build
by the length of the state.
"""

from __future__ import annotations

import numba as nb
import numpy as np
from numpy.typing import NDArray

PARALLEL_THRESHOLD = 32_768
"""State length from which the parallel builds are used."""


def _lincomb(
    y: NDArray[np.float64],
    h: float,
    coeffs: NDArray[np.float64],
    stages: NDArray[np.float64],
    count: int,
    out: NDArray[np.float64],
) -> None:
    # out = y + h * sum_j coeffs[j] * stages[j] over the first `count` stages, fused in one pass.
    for i in nb.prange(y.shape[0]):
        acc = 0.0
        for j in range(count):
            acc += coeffs[j] * stages[j, i]
        out[i] = y[i] + h * acc


_NORM_CHUNK = 4096
"""Partial sums of the error norm run over fixed chunks, so the total does not depend on
the number of threads (a plain parallel reduction would, in its last bits)."""


def _error_norm(
    y: NDArray[np.float64],
    y_new: NDArray[np.float64],
    h: float,
    error_weights: NDArray[np.float64],
    stages: NDArray[np.float64],
    rtol: float,
    atol: float,
) -> float:
    # RMS of the scaled local error estimate (Hairer, Nørsett & Wanner I, eq. II.4.11).
    size = y.shape[0]
    chunks = (size + _NORM_CHUNK - 1) // _NORM_CHUNK
    partial = np.zeros(chunks)
    for chunk in nb.prange(chunks):
        total = 0.0
        for i in range(chunk * _NORM_CHUNK, min(size, (chunk + 1) * _NORM_CHUNK)):
            err = 0.0
            for j in range(stages.shape[0]):
                err += error_weights[j] * stages[j, i]
            scale = atol + rtol * max(abs(y[i]), abs(y_new[i]))
            ratio = h * err / scale
            total += ratio * ratio
        partial[chunk] = total
    total = 0.0
    for chunk in range(chunks):
        total += partial[chunk]
    return float(np.sqrt(total / max(size, 1)))


def _all_finite(values: NDArray[np.float64]) -> bool:
    bad = 0
    for i in nb.prange(values.shape[0]):
        if not np.isfinite(values[i]):
            bad += 1
    return bad == 0


def _symplectic_euler(y: NDArray[np.float64], derivative: NDArray[np.float64], half: int,
                      dt: float, out: NDArray[np.float64]) -> None:
    # v₁ = v₀ + Δt a, then x₁ = x₀ + Δt v₁, per entry: NumPy's four passes' arithmetic.
    for i in nb.prange(half):
        velocity = y[half + i] + derivative[half + i] * dt
        out[half + i] = velocity
        out[i] = y[i] + velocity * dt


lincomb_serial = nb.njit(cache=True, error_model="numpy")(_lincomb)
lincomb_parallel = nb.njit(parallel=True, cache=True, error_model="numpy")(_lincomb)
error_norm_serial = nb.njit(cache=True, error_model="numpy")(_error_norm)
error_norm_parallel = nb.njit(parallel=True, cache=True, error_model="numpy")(_error_norm)
all_finite_serial = nb.njit(cache=True, error_model="numpy")(_all_finite)
all_finite_parallel = nb.njit(parallel=True, cache=True, error_model="numpy")(_all_finite)
symplectic_euler_serial = nb.njit(cache=True, error_model="numpy")(_symplectic_euler)
symplectic_euler_parallel = nb.njit(parallel=True, cache=True,
                                    error_model="numpy")(_symplectic_euler)


def lincomb(
    y: NDArray[np.float64],
    h: float,
    coeffs: NDArray[np.float64],
    stages: NDArray[np.float64],
    count: int,
    out: NDArray[np.float64],
) -> None:
    """``out = y + h Σ_{j<count} coeffs[j] stages[j]``; arrays 1-D of length N, stages (s, N)."""
    kernel = lincomb_parallel if y.shape[0] >= PARALLEL_THRESHOLD else lincomb_serial
    kernel(y, h, coeffs, stages, count, out)


def error_norm(
    y: NDArray[np.float64],
    y_new: NDArray[np.float64],
    h: float,
    error_weights: NDArray[np.float64],
    stages: NDArray[np.float64],
    rtol: float,
    atol: float,
) -> float:
    """Scaled RMS norm of the embedded error estimate ``h Σ_j e_j stages[j]``."""
    kernel = error_norm_parallel if y.shape[0] >= PARALLEL_THRESHOLD else error_norm_serial
    return float(kernel(y, y_new, h, error_weights, stages, rtol, atol))


def all_finite(values: NDArray[np.float64]) -> bool:
    """Whether every entry of the 1-D array is finite."""
    kernel = all_finite_parallel if values.shape[0] >= PARALLEL_THRESHOLD else all_finite_serial
    return bool(kernel(values))


def symplectic_euler(y: NDArray[np.float64], derivative: NDArray[np.float64], dt: float,
                     out: NDArray[np.float64]) -> None:
    """``out = [x + Δt v₁, v₁]`` with ``v₁ = v + Δt a`` for ``y = [x, v]`` and ``derivative
    = [·, a]``, 1-D arrays of even length, in one pass."""
    half = y.shape[0] // 2
    kernel = (symplectic_euler_parallel if y.shape[0] >= PARALLEL_THRESHOLD
              else symplectic_euler_serial)
    kernel(y, derivative, half, dt, out)
