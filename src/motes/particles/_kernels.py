"""Compiled helpers of the particle operators (the fused step kernel is
:mod:`motes.particles.fused_source`)."""

from __future__ import annotations

import numba as nb
import numpy as np

__all__ = ["piecewise_linear"]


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
