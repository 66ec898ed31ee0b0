"""A whole explicit Runge–Kutta step for particles under pointwise forces, in one kernel.

When no force couples particles, the stages of one particle need nothing but that
particle, so the step runs over chunks of particles with every stage in cache: the state
is read once and written once, instead of once per stage and force. The kernel is built
per combination of force kernels (they are inlined into it) and kept for the process.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import lru_cache
from typing import Any

import numba as nb
import numpy as np

__all__ = ["CHUNK", "fused_rk_kernel"]

CHUNK = 512
"""Particles per chunk: stage arrays of a chunk stay in L1/L2 cache."""


@lru_cache(maxsize=64)
def fused_rk_kernel(accelerate: Callable[..., None], dim: int) -> Any:
    """Compile the step kernel for one chained acceleration (see ``chain_kernels``) in
    ``dim`` dimensions.

    The kernel ``(y, n, t, dt, a, b, c, mass, params, offsets, out)`` writes
    ``y + dt Σ b_i k_i`` into ``out`` for the particle state ``y = [x, v]`` of ``n``
    particles, where the tableau is ``(a, b, c)``.
    """
    # The dimension is a constant of the closure, so Numba compiles it in: the forces'
    # per-component loops unroll and the per-particle offsets become shifts. That halves
    # a 10⁶-particle RK4 step against passing it as an argument (52 → 25 ms).
    d = int(dim)

    @nb.njit(parallel=True, fastmath=True, error_model="numpy")
    def kernel(y, n, t, dt, a, b, c, mass, params, offsets, out):
        size = n * d
        stages = b.shape[0]
        chunks = (n + CHUNK - 1) // CHUNK
        for chunk in nb.prange(chunks):
            first = chunk * CHUNK
            count = min(n, first + CHUNK) - first
            # A chunk's positions and velocities are contiguous runs of y.
            offset, length = first * d, count * d
            kx = np.empty((stages, length))  # k of the position half: the stage velocity
            kv = np.empty((stages, length))  # k of the velocity half: the acceleration
            xs = np.empty(length)
            for s in range(stages):
                vs, acc = kx[s], kv[s]
                for q in range(length):
                    xs[q] = y[offset + q]
                    vs[q] = y[size + offset + q]
                    acc[q] = 0.0
                for j in range(s):
                    weight = dt * a[s, j]
                    if weight != 0.0:
                        for q in range(length):
                            xs[q] += weight * kx[j, q]
                            vs[q] += weight * kv[j, q]
                time = t + c[s] * dt
                for p in range(count):
                    accelerate(time, xs, vs, mass[first + p], p * d, d, params, offsets, acc)
            for q in range(length):
                sx = 0.0
                sv = 0.0
                for j in range(stages):
                    sx += b[j] * kx[j, q]
                    sv += b[j] * kv[j, q]
                out[offset + q] = y[offset + q] + dt * sx
                out[size + offset + q] = y[size + offset + q] + dt * sv

    return kernel


@nb.njit(parallel=True, cache=True)
def piecewise_linear(x, at, values, out):
    """``out[i, k] = np.interp(x[i], at, values[:, k])`` for every column k, bit for bit.

    The arithmetic of NumPy's ``interp`` (its precomputed slopes, the exact-stop and NaN
    fallbacks, clamping to the end values) in one parallel pass over ``x`` (n,) for all
    columns of ``values`` (stops, columns) — NumPy walks the ages once per column.
    """
    stops, columns = values.shape
    slopes = np.zeros((max(stops - 1, 1), columns))
    for j in range(stops - 1):
        for k in range(columns):
            slopes[j, k] = (values[j + 1, k] - values[j, k]) / (at[j + 1] - at[j])
    for i in nb.prange(x.shape[0]):
        value = x[i]
        j = np.searchsorted(at, value, side="right") - 1  # at[j] <= value < at[j + 1]
        for k in range(columns):
            if stops == 1:
                result = values[0, k]  # one stop: constant, as NumPy's
            elif value != value:
                result = value  # NaN in, NaN out
            elif j < 0:
                result = values[0, k]
            elif j >= stops - 1:
                result = values[stops - 1, k]
            elif at[j] == value:
                result = values[j, k]
            else:
                result = slopes[j, k] * (value - at[j]) + values[j, k]
                if result != result:
                    result = slopes[j, k] * (value - at[j + 1]) + values[j + 1, k]
                    if result != result and values[j, k] == values[j + 1, k]:
                        result = values[j, k]
            out[i, k] = result
