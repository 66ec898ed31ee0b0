"""The source text of a fused explicit Runge–Kutta step for particles under pointwise forces.

When no force couples particles, the stages of one particle need nothing but that
particle, so the step runs over chunks of particles with every stage in cache: the state
is read once and written once, instead of once per stage and force.

The kernel is written out for one tableau ``(a, b, c)``, one chain of forces and one
dimension ``D``, all compiled in. Each stage is one pass that forms its state from the
earlier stages whose weight is not zero, with the weights as literals, then one pass of
the forces; the last pass forms ``y + h Σ b_i k_i``. Written against a generic tableau
(weights read from arrays, a loop over every earlier stage) the same step took ~20 ms
for 10⁶ particles against ~16 ms (``benchmarks/bench_particles.py``).
:mod:`motes.particles.fused_modules` writes the text to a file that Numba caches.

Symbols (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.1): the state ``y = [x, v]`` of
``n`` particles, ``k_i = [ẋ_i, v̇_i]`` the stage derivatives — ``kx[i]`` the stage
velocity, ``kv[i]`` the acceleration — and ``h`` the step, ``dt`` in the code.
"""

from __future__ import annotations

from collections.abc import Sequence

__all__ = ["CHUNK", "kernel_text"]

CHUNK = 1024
"""Particles per chunk: a chunk's stage arrays stay in L2 cache (512 and 2048 were within
a few per cent; 256 was 25 % slower)."""


def kernel_text(a: Sequence[Sequence[float]], b: Sequence[float], c: Sequence[float], *,
                dim: int, forces: int, cache: bool, imports: Sequence[str]) -> str:
    """Python source of a module whose ``kernel(y, n, t, dt, mass, params, offsets, out)``
    writes ``y + dt Σ b_i k_i`` into ``out`` (which may be ``y``) for the tableau ``(a, b, c)``.

    Parameters
    ----------
    a, b, c : sequences of float, shapes (s, s), (s,), (s,)
        An explicit tableau: ``a`` strictly lower triangular.
    dim : int
        Dimension of the particles.
    forces : int
        Number of force kernels; ``imports`` names them ``_force_0`` … in order.
    cache : bool
        Whether Numba caches the kernel (only for text written to a file).
    imports : sequence of str
        Import lines of the force kernels (empty where the caller injects them).
    """
    calls = [f"    _force_{j}(t, x, v, m, base, d, params[offsets[{j}]:offsets[{j + 1}]], acc)"
             for j in range(forces)] or ["    return None"]
    stages = len(b)
    lines = ["import numba as nb", "import numpy as np", *imports, "",
             f"CHUNK = {CHUNK}", f"D = {int(dim)}", f"STAGES = {len(b)}", "", "",
             '@nb.njit(inline="always")',
             "def accelerate(t, x, v, m, base, d, params, offsets, acc):", *calls, "", "",
             f'@nb.njit(parallel=True, fastmath=True, error_model="numpy", cache={cache})',
             "def kernel(y, n, t, dt, mass, params, offsets, out):",
             "    size = n * D",
             "    chunks = (n + CHUNK - 1) // CHUNK",
             "    for chunk in nb.prange(chunks):",
             "        first = chunk * CHUNK",
             "        count = min(n, first + CHUNK) - first",
             "        # A chunk's positions and velocities are contiguous runs of y.",
             "        offset, length = first * D, count * D",
             "        xs = np.empty(length)  # the stage position",
             "        kx = np.empty((STAGES, length))  # the stage velocities",
             "        kv = np.empty((STAGES, length))  # the stage accelerations",
             "        for s in range(STAGES):",
             "            vs, acc = kx[s], kv[s]",
             "            time = t"]
    for i in range(stages):
        # Each stage's state from the earlier stages, its weights as literals; the forces
        # below are inlined once, for every stage (written out per stage, a chain of
        # twelve curl-noise modes took 18 s longer to compile).
        lines += [f"            {'if' if i == 0 else 'elif'} s == {i}:",
                  f"                time = t + {float(c[i])!r} * dt",
                  "                for q in range(length):",
                  f"                    xs[q] = y[offset + q]{_weighted(a[i][:i], 'kx')}",
                  f"                    vs[q] = y[size + offset + q]{_weighted(a[i][:i], 'kv')}",
                  "                    acc[q] = 0.0"]
    lines += ["            for p in range(count):",
              "                accelerate(time, xs, vs, mass[first + p], p * D, D, params, "
              "offsets, acc)",
              "        for q in range(length):",
              f"            out[offset + q] = y[offset + q]{_weighted(b, 'kx')}",
              f"            out[size + offset + q] = y[size + offset + q]{_weighted(b, 'kv')}",
              ""]
    return "\n".join(lines)


def _weighted(weights: Sequence[float], name: str) -> str:
    """`` + dt * (w_0 * name[0, q] + …)`` over the weights that are not zero, or ``""``."""
    terms = [f"{float(w)!r} * {name}[{j}, q]" for j, w in enumerate(weights) if w != 0.0]
    return f" + dt * ({' + '.join(terms)})" if terms else ""
