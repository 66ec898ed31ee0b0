"""The added mass of a circular cylinder between a rigid floor and a free surface.

A reference for towed-cylinder checks, computed from potential flow alone. A circle of
radius ``a`` moves horizontally at speed U through water at rest, its centre ``b`` above
a rigid floor and ``c`` below the free surface. In the impulsive (infinite-frequency)
limit the surface keeps its potential, ``φ = 0``; the floor is impermeable,
``∂φ/∂n = 0``; and on the circle ``∂φ/∂n = U n_x``. The kinetic energy of that flow is
``T = ½ C_a ρ π a² U²`` per unit length, and ``C_a = 1`` in unbounded water.

**Kelvin's minimum-energy theorem** (Lamb, *Hydrodynamics*, 6th ed. 1932, §45) makes T a
lower bound. Take any incompressible flow u with the same normal velocities on the circle
and the floor, and write u = ∇φ + w. Then w is divergence-free, with w·n = 0 there, and

    ∫ ∇φ · w dA = ∮ φ w·n ds − ∫ φ ∇·w dA = 0,

since φ = 0 on the surface. So ``½ρ∫|u|² = T + ½ρ∫|w|² ≥ T``. Walls at the channel's ends
only raise the bound: a flow in a closed tank, extended by zero, is one such flow in the
channel. The surface is taken flat; waves move it.

**Method.** Multipoles ``(a/(z − z_0))^k`` at the centre ``z_0``, k = 1…K, both phases,
each summed over its images in the channel. The image sum is even about the floor and
odd about the surface (Milne-Thomson, *Theoretical Hydrodynamics*, 5th ed. 1968, ch. IX,
the method of images), so it repeats with period 4(b + c). The coefficients are fitted by
least squares to the normal velocity at points round the circle, and then
``T = ½ρ ∮ φ ∂φ/∂n ds`` is taken over the fluid's boundary: only the circle contributes.
Checks (``tests/lab/test_added_mass.py``): ``C_a → 1`` far from both boundaries, and
touching a rigid wall it tends to ``π²/3 − 1``, the contact value for motion along the
wall.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["towed_cylinder_added_mass"]


def towed_cylinder_added_mass(radius: float, above_floor: float, below_surface: float, *,
                              order: int = 16, images: int = 50, points: int = 128) -> float:
    """The added-mass coefficient ``C_a`` of a circle moving along a floor under a surface.

    Parameters
    ----------
    radius : float
        The circle's radius a, m.
    above_floor, below_surface : float
        Its centre's height b above the rigid floor and depth c under the surface (φ = 0),
        m; both larger than the radius.
    order : int
        Highest multipole order K (16 fits the normal velocity to 1e-8 when the gaps are
        half a radius; a gap of 1 % of the radius needs about 250).
    images : int
        Periods of the image lattice summed on each side (the series of a dipole's images
        converges like the inverse square of the distance).
    points : int
        Collocation points on the circle (at least 4 × ``order``).

    Returns
    -------
    float
        ``C_a = T / (½ ρ π a² U²)``.
    """
    if not (above_floor > radius and below_surface > radius):
        raise ValueError("the circle must clear the floor and the surface")
    a, depth = radius, above_floor + below_surface
    theta = np.linspace(0.0, 2.0 * np.pi, max(points, 4 * order), endpoint=False)
    x, y = a * np.cos(theta), above_floor + a * np.sin(theta)  # the circle, floor at y = 0
    shifts = 4.0 * depth * np.arange(-images, images + 1)[:, None]
    # Each image as (its sign, the offset and the sign of y in its height): even about the
    # floor (y → −y), odd about the surface (y → 2(b + c) − y).
    reflections = ((1.0, 0.0, 1.0), (1.0, 0.0, -1.0), (-1.0, 2.0 * depth, -1.0),
                   (-1.0, 2.0 * depth, 1.0))
    values, normals = [], []
    for k in range(1, order + 1):
        for phase in (1.0, 1.0j):
            value, gx, gy = np.zeros_like(x), np.zeros_like(x), np.zeros_like(x)
            for sign, offset, flip in reflections:
                f, fx, fy = _multipole(x, offset + flip * y - shifts, a, above_floor, k, phase)
                value += sign * f.sum(axis=0)
                gx += sign * fx.sum(axis=0)
                gy += sign * flip * fy.sum(axis=0)
            values.append(value)
            normals.append(gx * np.cos(theta) + gy * np.sin(theta))
    # ∂φ/∂r = U cos θ on the circle (U = 1).
    coefficients, *_ = np.linalg.lstsq(np.array(normals).T, np.cos(theta), rcond=None)
    phi = np.array(values).T @ coefficients
    # T/ρ = ½ ∮ φ ∂φ/∂n ds with n out of the fluid (into the circle): ∂φ/∂n = −cos θ.
    energy = -0.5 * float(np.sum(phi * np.cos(theta))) * a * (2.0 * np.pi / len(theta))
    return energy / (0.5 * np.pi * a**2)


def _multipole(x: NDArray[np.float64], y: NDArray[np.float64], a: float, centre: float,
               k: int, phase: complex) -> tuple[NDArray[np.float64], ...]:
    """``Re(phase (a/(z − i·centre))^k)`` at points (x, y) and its gradient (∂x, ∂y)."""
    w = x + 1j * (y - centre)
    f = phase * (a / w) ** k
    df = -k * f / w  # d/dz of the analytic function: ∂x Re = Re f', ∂y Re = −Im f'
    return np.real(f), np.real(df), -np.imag(df)
