"""Minimum-image helpers shared by the compiled pair loops of several packages (neighbour
search, pair forces, boids): inlined Numba functions, public so that kernels elsewhere
need not import another package's private kernels."""

from __future__ import annotations

import numba as nb
import numpy as np

__all__ = ["image_lengths", "minimum_image", "nearest", "nearest_image"]


@nb.njit(cache=True, inline="always")
def nearest_image(value, length):
    """Minimum-image displacement along a periodic axis for |value| < 1.5 length.

    Positions are wrapped into the box after every step, so one conditional shift suffices
    and avoids a floor per pair in the hottest loops.
    """
    if value > 0.5 * length:
        return value - length
    if value < -0.5 * length:
        return value + length
    return value


@nb.njit(cache=True, inline="always")
def minimum_image(d0, d1, d2, periodic, box):
    """A displacement ``(d0, d1, d2)`` shifted to its nearest image along periodic axes.

    ``periodic`` and ``box`` have three entries (2-D callers pad z); see :func:`nearest_image`.
    """
    if periodic[0]:
        d0 = nearest_image(d0, box[0])
    if periodic[1]:
        d1 = nearest_image(d1, box[1])
    if periodic[2]:
        d2 = nearest_image(d2, box[2])
    return d0, d1, d2


@nb.njit(cache=True, inline="always")
def image_lengths(periodic, box):
    """``(L0, L1, L2, 1/L0, 1/L1, 1/L2)`` for :func:`nearest`; an open axis gets 1e300.

    ``periodic`` and ``box`` have three entries (2-D callers pad z).
    """
    l0 = box[0] if periodic[0] else 1e300
    l1 = box[1] if periodic[1] else 1e300
    l2 = box[2] if periodic[2] else 1e300
    return l0, l1, l2, 1.0 / l0, 1.0 / l1, 1.0 / l2


@nb.njit(cache=True, inline="always")
def nearest(value, length, inverse):
    """Branch-free minimum image ``value − L rint(value / L)`` (the identity for L = 1e300).

    Free of the conditionals of :func:`minimum_image`, a pair loop vectorises: the LJ force
    of ``lj-melt`` took 14 ms a step instead of 23 on one core.
    """
    return value - length * np.rint(value * inverse)
