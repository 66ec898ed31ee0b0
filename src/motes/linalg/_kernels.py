"""Compiled loops of :mod:`motes.linalg`."""

from __future__ import annotations

import numba as nb
import numpy as np
from numpy.typing import NDArray


@nb.njit(cache=True)
def _csr_times(indptr: NDArray[np.int64], indices: NDArray[np.int64],
               data: NDArray[np.float64], p: NDArray[np.float64],
               out: NDArray[np.float64]) -> None:
    for row in range(indptr.shape[0] - 1):
        total = 0.0
        for q in range(indptr[row], indptr[row + 1]):
            total += data[q] * p[indices[q]]
        out[row] = total


@nb.njit(cache=True)
def filtered_cg_csr(indptr: NDArray[np.int64], indices: NDArray[np.int64],
                    data: NDArray[np.float64], b: NDArray[np.float64],
                    mask: NDArray[np.float64], inverse_diagonal: NDArray[np.float64],
                    x: NDArray[np.float64], tolerance: float,
                    max_iterations: int, floor: float) -> tuple[int, float]:
    """The loop of :func:`motes.linalg.filtered_cg` for a CSR matrix, compiled.

    Same algorithm and stopping rule (so the two agree to round-off); returns
    ``(iterations, relative residual)`` and leaves the solution in ``x``.
    """
    size = b.shape[0]
    r = np.empty(size)
    q = np.empty(size)
    _csr_times(indptr, indices, data, x, q)
    scale = 0.0
    for k in range(size):
        r[k] = mask[k] * (b[k] - q[k])
        scale += (mask[k] * b[k]) ** 2
    scale = max(np.sqrt(scale), floor)
    if scale == 0.0:
        return 0, 0.0
    z = mask * inverse_diagonal * r
    p = z.copy()
    rz = np.dot(r, z)
    residual = np.sqrt(np.dot(r, r)) / scale
    iterations = 0
    while residual > tolerance and iterations < max_iterations:
        _csr_times(indptr, indices, data, p, q)
        q *= mask
        curvature = np.dot(p, q)
        if curvature <= 0.0:
            break
        alpha = rz / curvature
        x += alpha * p
        r -= alpha * q
        residual = np.sqrt(np.dot(r, r)) / scale
        iterations += 1
        z = mask * inverse_diagonal * r
        rz_next = np.dot(r, z)
        p = z + (rz_next / rz) * p
        rz = rz_next
    return iterations, residual
