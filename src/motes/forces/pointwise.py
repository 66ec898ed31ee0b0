"""Pointwise forces: forces on a particle that depend on that particle alone.

Unary forces (gravity, drag, wind, vortices, noise fields) never look at other
particles, so a whole explicit Runge–Kutta step can run particle by particle with every
stage held in cache (:mod:`motes.particles._kernels`). A pointwise force opts in by giving, next
to its ``accumulate`` method:

* ``pointwise_kernel``: a Numba function, compiled with ``inline="always"``, with the
  signature ``kernel(t, x, v, m, base, d, params, acc)`` that **adds** the acceleration
  (m/s²) of one particle of mass ``m``, whose position and velocity are
  ``x[base:base+d]`` and ``v[base:base+d]``, into ``acc[base:base+d]``;
* ``pointwise_parameters()``: the float64 array ``params`` the kernel reads.

``accumulate`` must stay consistent with the kernel (tests compare the two); it is what
every non-fused evaluation uses.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import lru_cache
from typing import Any, Protocol, runtime_checkable

import numba as nb
import numpy as np
from numpy.typing import NDArray

__all__ = ["PointwiseForce", "chain_kernels", "pack_parameters"]


@runtime_checkable
class PointwiseForce(Protocol):
    """A force with a per-particle Numba kernel; see the module docstring."""

    pointwise_kernel: Any

    def pointwise_parameters(self) -> NDArray[np.float64]:
        """Parameters passed to ``pointwise_kernel``."""


@nb.njit(inline="always")
def _no_force(t, x, v, m, base, d, params, offsets, acc):
    return None


def _bind(kernel: Callable[..., None], index: int, rest: Callable[..., None]) -> Any:
    @nb.njit(inline="always")
    def bound(t, x, v, m, base, d, params, offsets, acc):
        kernel(t, x, v, m, base, d, params[offsets[index] : offsets[index + 1]], acc)
        rest(t, x, v, m, base, d, params, offsets, acc)

    return bound


@lru_cache(maxsize=64)
def chain_kernels(kernels: tuple[Callable[..., None], ...]) -> Any:
    """One inline Numba function applying every kernel in turn.

    The result has the signature ``(t, x, v, m, base, d, params, offsets, acc)``; kernel ``j``
    reads ``params[offsets[j]:offsets[j+1]]`` (see :func:`pack_parameters`).
    """
    chained: Any = _no_force
    for index in range(len(kernels) - 1, -1, -1):
        chained = _bind(kernels[index], index, chained)
    return chained


def pack_parameters(
    forces: Sequence[PointwiseForce],
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Concatenate the forces' parameters; return ``(params, offsets)``."""
    arrays = [np.asarray(f.pointwise_parameters(), dtype=np.float64).ravel() for f in forces]
    offsets = np.zeros(len(arrays) + 1, dtype=np.int64)
    np.cumsum([a.shape[0] for a in arrays], out=offsets[1:])
    params = np.concatenate(arrays) if arrays else np.zeros(0)
    return params, offsets
