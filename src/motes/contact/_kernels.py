"""Numba kernels of the colliders: signed distance per shape, one shared contact response."""

from __future__ import annotations

import numba as nb
import numpy as np
from numpy.typing import NDArray


@nb.njit(inline="always")
def _respond(
    x: NDArray[np.float64],
    v: NDArray[np.float64],
    i: int,
    depth: float,
    normal: tuple[float, float, float],
    restitution: float,
    friction: float,
    gravity_step: float,
) -> None:
    """Resolve one contact of particle ``i`` penetrating ``depth`` > 0 along outward ``normal``.

    Witkin & Baraff's plane response generalised to any surface: the normal velocity
    ``v_n`` is reflected and scaled by the restitution ``e``; the penetration is mirrored
    out scaled by ``e`` too (where the particle would be had it bounced at the surface);
    the tangential velocity loses ``μ·Δv_n`` (Coulomb friction, at most all of it).
    Slow contacts become resting: ``v_n = 0`` and the particle sits on the surface, so it
    neither jitters nor sinks. A step that ends below the surface has gained up to
    ``g·h`` (``gravity_step``) of speed there, so bounce speeds follow
    ``s_{k+1} ≤ e (s_k + g h)`` with the fixed point ``s* = e g h/(1 − e)``: a contact is
    resting when its bounce speed ``e|v_n|`` is below ``g h (1 + e/(1 − e))``, which every
    decaying bounce sequence reaches.
    """
    dim = x.shape[1]
    vn = 0.0
    for k in range(dim):
        vn += v[i, k] * normal[k]
    if vn >= 0.0:
        # Inside but already leaving: only put it back on the surface.
        for k in range(dim):
            x[i, k] += depth * normal[k]
        return
    threshold = gravity_step / (1.0 - restitution) if restitution < 1.0 else gravity_step
    resting = -restitution * vn < threshold
    new_vn = 0.0 if resting else -restitution * vn
    impulse = new_vn - vn
    push = depth if resting else depth * (1.0 + restitution)
    tangential_sq = 0.0
    for k in range(dim):
        vt = v[i, k] - vn * normal[k]
        tangential_sq += vt * vt
    tangential = np.sqrt(tangential_sq)
    keep = 0.0
    if tangential > 0.0:
        keep = max(0.0, 1.0 - friction * impulse / tangential)
    for k in range(dim):
        vt = v[i, k] - vn * normal[k]
        v[i, k] = keep * vt + new_vn * normal[k]
        x[i, k] += push * normal[k]


@nb.njit(inline="always")
def _axis_normal(axis: int, sign: float) -> tuple[float, float, float]:
    return (
        sign if axis == 0 else 0.0,
        sign if axis == 1 else 0.0,
        sign if axis == 2 else 0.0,
    )


@nb.njit(parallel=True, cache=True, error_model="numpy")
def collide_plane(
    x: NDArray[np.float64],
    v: NDArray[np.float64],
    point: NDArray[np.float64],
    normal: NDArray[np.float64],
    restitution: float,
    friction: float,
    gravity_step: float,
) -> int:
    """Half-space ``(x − p)·n ≥ 0``; returns the number of contacts."""
    dim = x.shape[1]
    n3 = (normal[0], normal[1], normal[2] if dim == 3 else 0.0)
    contacts = 0
    for i in nb.prange(x.shape[0]):
        distance = 0.0
        for k in range(dim):
            distance += (x[i, k] - point[k]) * normal[k]
        if distance < 0.0:
            _respond(x, v, i, -distance, n3, restitution, friction, gravity_step)
            contacts += 1
    return contacts


@nb.njit(parallel=True, cache=True, error_model="numpy")
def collide_sphere(
    x: NDArray[np.float64],
    v: NDArray[np.float64],
    center: NDArray[np.float64],
    radius: float,
    inside: bool,
    restitution: float,
    friction: float,
    gravity_step: float,
) -> int:
    """Keep particles outside a solid ball, or inside a spherical container."""
    dim = x.shape[1]
    contacts = 0
    for i in nb.prange(x.shape[0]):
        r_sq = 0.0
        for k in range(dim):
            r_sq += (x[i, k] - center[k]) ** 2
        r = np.sqrt(r_sq)
        depth = (r - radius) if inside else (radius - r)
        if depth <= 0.0 or r == 0.0:
            continue
        sign = -1.0 / r if inside else 1.0 / r
        n0 = sign * (x[i, 0] - center[0])
        n1 = sign * (x[i, 1] - center[1])
        n2 = sign * (x[i, 2] - center[2]) if dim == 3 else 0.0
        _respond(x, v, i, depth, (n0, n1, n2), restitution, friction, gravity_step)
        contacts += 1
    return contacts


@nb.njit(parallel=True, cache=True, error_model="numpy")
def collide_box(
    x: NDArray[np.float64],
    v: NDArray[np.float64],
    lower: NDArray[np.float64],
    upper: NDArray[np.float64],
    inside: bool,
    restitution: float,
    friction: float,
    gravity_step: float,
) -> int:
    """Keep particles inside an axis-aligned box (each wall a plane), or outside a solid one."""
    dim = x.shape[1]
    contacts = 0
    for i in nb.prange(x.shape[0]):
        if inside:
            for k in range(dim):
                below, above = lower[k] - x[i, k], x[i, k] - upper[k]
                if below > 0.0 or above > 0.0:
                    sign = 1.0 if below > 0.0 else -1.0
                    depth = below if below > 0.0 else above
                    _respond(x, v, i, depth, _axis_normal(k, sign), restitution, friction,
                             gravity_step)
                    contacts += 1
            continue
        # Solid box: leave through the face of least penetration.
        best_depth, best_axis, best_sign = np.inf, -1, 0.0
        for k in range(dim):
            to_lower, to_upper = x[i, k] - lower[k], upper[k] - x[i, k]
            if to_lower <= 0.0 or to_upper <= 0.0:
                best_axis = -1
                break
            if to_lower < best_depth:
                best_depth, best_axis, best_sign = to_lower, k, -1.0
            if to_upper < best_depth:
                best_depth, best_axis, best_sign = to_upper, k, 1.0
        if best_axis >= 0:
            _respond(x, v, i, best_depth, _axis_normal(best_axis, best_sign), restitution,
                     friction, gravity_step)
            contacts += 1
    return contacts
