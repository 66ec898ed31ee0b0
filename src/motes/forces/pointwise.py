"""Pointwise forces: forces on a particle that depend on that particle alone.

Unary forces (gravity, drag, wind, vortices, noise fields) never look at other
particles, so a whole explicit Runge–Kutta step can run particle by particle with every
stage held in cache (:mod:`motes.particles.fused_source`). A pointwise force opts in by
giving, next to its ``accumulate`` method:

* ``pointwise_kernel``: a Numba function, compiled with ``inline="always"``, with the
  signature ``kernel(t, x, v, m, base, d, params, acc)`` that **adds** the acceleration
  (m/s²) of one particle of mass ``m``, whose position and velocity are
  ``x[base:base+d]`` and ``v[base:base+d]``, into ``acc[base:base+d]``;
* ``pointwise_parameters()``: the float64 array ``params`` the kernel reads.

``accumulate`` must stay consistent with the kernel (tests compare the two); it is what
every non-fused evaluation uses. A kernel defined at the top level of an importable module
is compiled into its fused step once and then loaded from Numba's cache
(:mod:`motes.particles.fused_modules`); one defined elsewhere (``__main__``, inside a
function) is compiled again in every process.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

__all__ = ["PointwiseForce", "pack_parameters"]


@runtime_checkable
class PointwiseForce(Protocol):
    """A force with a per-particle Numba kernel; see the module docstring."""

    pointwise_kernel: Any

    def pointwise_parameters(self) -> NDArray[np.float64]:
        """Parameters passed to ``pointwise_kernel``."""


def pack_parameters(
    forces: Sequence[PointwiseForce],
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Concatenate the forces' parameters; return ``(params, offsets)``."""
    arrays = [np.asarray(f.pointwise_parameters(), dtype=np.float64).ravel() for f in forces]
    offsets = np.zeros(len(arrays) + 1, dtype=np.int64)
    np.cumsum([a.shape[0] for a in arrays], out=offsets[1:])
    params = np.concatenate(arrays) if arrays else np.zeros(0)
    return params, offsets
