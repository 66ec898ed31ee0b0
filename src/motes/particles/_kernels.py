"""Compiled helpers of the particle operators (the fused step kernel is
:mod:`motes.particles.fused_source`)."""

from __future__ import annotations

import numba as nb
import numpy as np

__all__ = ["age_and_ramp", "curve_slopes", "piecewise_linear"]


@nb.njit(cache=True)
def curve_slopes(at, values):
    """Each segment's slope of a piecewise-linear curve, (max(stops − 1, 1), columns), as
    NumPy's ``interp`` precomputes them."""
    stops, columns = values.shape
    slopes = np.zeros((max(stops - 1, 1), columns))
    for j in range(stops - 1):
        for k in range(columns):
            slopes[j, k] = (values[j + 1, k] - values[j, k]) / (at[j + 1] - at[j])
    return slopes


@nb.njit(inline="always")
def _segment(at, value):
    """j with ``at[j] <= value < at[j + 1]`` (−1 below the first stop, the last index at or
    past the last, −1 for NaN): ``searchsorted(at, value, "right") − 1`` for increasing
    stops, as a count of the stops at or below ``value``. Branch-free: with random ages a
    search's exit is mispredicted (a scan or Numba's searchsorted took 6 ms of 10 at 10⁶)."""
    j = -1
    for m in range(at.shape[0]):
        j += 1 if at[m] <= value else 0
    return j


@nb.njit(inline="always")
def _interp(value, j, at, values, slopes, k):
    """Column k of the curve at ``value``, whose segment is j (``at[j] <= value``): the
    arithmetic of NumPy's ``interp`` (the exact-stop and NaN fallbacks, clamping to the
    end values), bit for bit."""
    stops = values.shape[0]
    if stops == 1:
        return values[0, k]  # one stop: constant, as NumPy's
    if value != value:
        return value  # NaN in, NaN out
    if j < 0:
        return values[0, k]
    if j >= stops - 1:
        return values[stops - 1, k]
    if at[j] == value:
        return values[j, k]
    result = slopes[j, k] * (value - at[j]) + values[j, k]
    if result != result:
        result = slopes[j, k] * (value - at[j + 1]) + values[j + 1, k]
        if result != result and values[j, k] == values[j + 1, k]:
            result = values[j, k]
    return result


@nb.njit(parallel=True, cache=True)
def piecewise_linear(x, at, values, out):
    """``out[i, k] = np.interp(x[i], at, values[:, k])`` for every column k, bit for bit,
    in one parallel pass over ``x`` (n,) for all columns of ``values`` (stops, columns) —
    NumPy walks the ages once per column."""
    slopes = curve_slopes(at, values)
    for i in nb.prange(x.shape[0]):
        j = _segment(at, x[i])
        for k in range(values.shape[1]):
            out[i, k] = _interp(x[i], j, at, values, slopes, k)


@nb.njit(parallel=True, cache=True)
def age_and_ramp(dt, age, lifetime, position, lower, upper, region, touching, touched,
                 tint, color_at, color_values, ramp_color, color,
                 alpha_birth, alpha_at, alpha_values, ramp_alpha, alpha, min_intensity,
                 radius_birth, size_at, size_values, ramp_size, radius, dead):
    """Reeves' life of every particle in one pass: ``age += dt``; the colour ``tint × C(a)``,
    alpha ``alpha_birth × A(a)`` and radius ``radius_birth × R(a)`` at the normalised age
    ``a = clip(age / lifetime, 0, 1)`` (each curve only where its flag is set); and
    ``dead[i]``: past its lifetime, outside the box ``lower``–``upper`` (with ``region``),
    ``touching`` a deadly collider (with ``touched``), or with ``alpha × max(colour)`` under
    ``min_intensity`` (when that is > 0). Returns how many died.

    The same arithmetic, in the same order, as the NumPy passes it replaces (ageing, the
    three :func:`piecewise_linear` ramps, the products and the tests), so the results are
    the same bits; one pass reads and writes each particle's fields once.
    """
    color_slopes = curve_slopes(color_at, color_values)
    alpha_slopes = curve_slopes(alpha_at, alpha_values)
    size_slopes = curve_slopes(size_at, size_values)
    n, dim = age.shape[0], position.shape[1]
    for i in nb.prange(n):
        age[i] += dt
        gone = age[i] > lifetime[i]
        if region:
            for d in range(dim):
                if position[i, d] < lower[d] or position[i, d] > upper[d]:
                    gone = True
        if touched and touching[i]:
            gone = True
        a = min(max(age[i] / lifetime[i], 0.0), 1.0)
        brightest = -np.inf
        j = _segment(color_at, a) if ramp_color else 0
        for k in range(3):
            c = tint[i, k]
            if ramp_color:
                c = c * _interp(a, j, color_at, color_values, color_slopes,
                                min(k, color_values.shape[1] - 1))
            color[i, k] = c
            brightest = max(brightest, c)
        if ramp_alpha:
            j = _segment(alpha_at, a)
            alpha[i] = alpha_birth[i] * _interp(a, j, alpha_at, alpha_values, alpha_slopes, 0)
        if min_intensity > 0 and alpha[i] * brightest < min_intensity:
            gone = True
        if ramp_size:
            j = _segment(size_at, a)
            radius[i] = radius_birth[i] * _interp(a, j, size_at, size_values, size_slopes, 0)
        dead[i] = gone
    return np.count_nonzero(dead)
