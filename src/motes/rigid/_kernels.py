"""Numba kernels of rigid-body contacts (see :mod:`motes.rigid.contact`).

Sequential impulses are sequential by nature (each impulse sees the velocities the ones
before it left), so the kernel is serial; it replaces a Python loop over contacts and
iterations. Bodies are 3-D here (2-D ones embedded with z = 0 and ω along z).
"""

from __future__ import annotations

import numba as nb
import numpy as np


@nb.njit(cache=True)
def _cross(a, b):
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


@nb.njit(cache=True)
def _angular(inverse, r, d):
    """(r × d)·I⁻¹(r × d): the rotational part of an effective mass."""
    rd = _cross(r, d)
    return rd @ (inverse @ rd)


@nb.njit(cache=True)
def _point_velocity(v, w, body, r):
    if body < 0:
        return np.zeros(3)
    return v[body] + _cross(w[body], r)


@nb.njit(cache=True)
def _push(v, w, inverse_mass, inverse_inertia, body, r, impulse):
    if body < 0:
        return
    v[body] += inverse_mass[body] * impulse
    w[body] += inverse_inertia[body] @ _cross(r, impulse)


@nb.njit(cache=True)
def sequential_impulses(a, b, ra, rb, n, target, mu, v, w, inverse_mass, inverse_inertia,
                        normal_total, tangent_total, iterations):
    """Impulses at contacts ``c`` between bodies ``a[c]`` and ``b[c]`` (−1: a fixed wall),
    applied to the velocities ``v``, ``w`` (k, 3) in place.

    Each contact's normal velocity ``(v_a(p) − v_b(p))·n`` is driven to ``target[c]`` by a
    normal impulse whose running total stays ≥ 0 (contacts push, never pull), and its
    slip stopped by a friction impulse whose running total stays within ``mu[c]`` times
    the normal total (Catto 2005, *Iterative dynamics with temporal coherence*). The
    totals start from ``normal_total`` (c,) and ``tangent_total`` (c, 3) — last step's, a
    warm start that lets a stack converge over steps — which are applied first and left
    holding this step's.
    """
    count = a.shape[0]
    for c in range(count):
        tangent_total[c] -= (tangent_total[c] @ n[c]) * n[c]
        start = normal_total[c] * n[c] + tangent_total[c]
        _push(v, w, inverse_mass, inverse_inertia, a[c], ra[c], start)
        _push(v, w, inverse_mass, inverse_inertia, b[c], rb[c], -start)
    for _ in range(iterations):
        for c in range(count):
            i, j = a[c], b[c]
            relative = _point_velocity(v, w, i, ra[c]) - _point_velocity(v, w, j, rb[c])
            k = inverse_mass[i] + _angular(inverse_inertia[i], ra[c], n[c])
            if j >= 0:
                k += inverse_mass[j] + _angular(inverse_inertia[j], rb[c], n[c])
            if k <= 0.0:
                continue  # two bodies that do not move
            impulse = (target[c] - relative @ n[c]) / k
            total = max(normal_total[c] + impulse, 0.0)
            impulse, normal_total[c] = total - normal_total[c], total
            _push(v, w, inverse_mass, inverse_inertia, i, ra[c], impulse * n[c])
            _push(v, w, inverse_mass, inverse_inertia, j, rb[c], -impulse * n[c])
            if mu[c] <= 0.0:
                continue
            relative = _point_velocity(v, w, i, ra[c]) - _point_velocity(v, w, j, rb[c])
            slip = relative - (relative @ n[c]) * n[c]
            speed = np.sqrt(slip @ slip)
            if speed <= 0.0:
                continue
            t = slip / speed
            kt = inverse_mass[i] + _angular(inverse_inertia[i], ra[c], t)
            if j >= 0:
                kt += inverse_mass[j] + _angular(inverse_inertia[j], rb[c], t)
            wanted = tangent_total[c] - (speed / kt) * t
            size = np.sqrt(wanted @ wanted)
            limit = mu[c] * normal_total[c]
            if size > limit:
                wanted = wanted * (limit / size)
            change = wanted - tangent_total[c]
            tangent_total[c] = wanted
            _push(v, w, inverse_mass, inverse_inertia, i, ra[c], change)
            _push(v, w, inverse_mass, inverse_inertia, j, rb[c], -change)
