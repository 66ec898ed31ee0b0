"""The fused explicit Runge–Kutta step for particles under pointwise forces: a template.

When no force couples particles, the stages of one particle need nothing but that
particle, so the step runs over chunks of particles with every stage in cache: the state
is read once and written once, instead of once per stage and force.

The kernel inlines its forces and has the dimension compiled in, so there is one per
chain of force kernels and dimension. :mod:`motes.particles.fused_modules` makes each
one as a module: this file from :data:`TEXT_STARTS` down, under a header that imports the
forces' kernels, chains them into ``accelerate`` and sets ``D`` and ``CACHE``. Written to a file,
the module is compiled once and then loaded from Numba's cache by every later process; a
closure over the forces (what this was before) cannot be cached, and every run compiled
its kernel again, 2–9 s. ``accelerate`` and ``D`` below stand in for the header's, so that
this file is checked and importable like any other.
"""

import numba as nb
import numpy as np

CHUNK = 512
"""Particles per chunk: stage arrays of a chunk stay in L1/L2 cache."""
CACHE = False
D = 3


@nb.njit(inline="always")
def accelerate(t, x, v, m, base, d, params, offsets, acc):
    """The chain of forces: ``acc[base:base+d] +=`` each one's acceleration."""
    return None


TEXT_STARTS = "# The generated module's text starts here."


# The generated module's text starts here.
@nb.njit(parallel=True, fastmath=True, error_model="numpy", cache=CACHE)
def kernel(y, n, t, dt, a, b, c, mass, params, offsets, out):
    """Write ``y + dt Σ b_i k_i`` into ``out`` for the state ``y = [x, v]`` of ``n``
    particles in ``D`` dimensions, where the tableau is ``(a, b, c)``."""
    # D is a compile-time constant: the forces' per-component loops unroll and the
    # per-particle offsets become shifts (benchmarks/bench_particles.py: a 10⁶-particle
    # RK4 step ~30 → ~27 ms against passing the dimension as an argument).
    d = D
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
