"""Test problems with known solutions for the integrator lab.

The harmonic oscillator (closed form) and the Kepler orbit (energy, angular momentum and
the Runge–Lenz vector are invariants; Hairer, Lubich & Wanner, *Geometric Numerical
Integration*, 2006, §I.2).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["PROBLEMS", "HarmonicOscillator", "KeplerOrbit"]


@dataclass(frozen=True, kw_only=True)
class HarmonicOscillator:
    """``ẍ = −ω² x`` as the first-order system ``y = (x, v)``.

    Exact solution ``x = x0 cos ωt + (v0/ω) sin ωt``; energy ``E = ½(v² + ω² x²)``.

    Parameters
    ----------
    omega : float
        Angular frequency ω, rad/s.
    x0, v0 : float
        Initial position and velocity.
    t_end : float
        Length of the convergence run, s.
    """

    omega: float = 1.0
    x0: float = 1.0
    v0: float = 0.0
    t_end: float = 10.0
    steps: tuple[int, ...] = (160, 320, 640, 1280)
    """Step counts over ``t_end`` for the convergence study (h = 0.0625 … 0.0078)."""

    name = "oscillator"

    def initial_state(self) -> NDArray[np.float64]:
        return np.array([self.x0, self.v0])

    def rhs(self, t: float, y: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.array([y[1], -self.omega**2 * y[0]])

    def exact(self, t: float) -> NDArray[np.float64]:
        w = self.omega
        x = self.x0 * np.cos(w * t) + self.v0 / w * np.sin(w * t)
        v = -self.x0 * w * np.sin(w * t) + self.v0 * np.cos(w * t)
        return np.array([x, v])

    def error(self, y_end: NDArray[np.float64]) -> float:
        """Global error of the position at ``t_end``."""
        return float(abs(y_end[0] - self.exact(self.t_end)[0]))

    def energy(self, y: NDArray[np.float64]) -> NDArray[np.float64]:
        """Energy of states ``y`` with shape (..., 2)."""
        return np.asarray(0.5 * (y[..., 1] ** 2 + self.omega**2 * y[..., 0] ** 2))


@dataclass(frozen=True, kw_only=True)
class KeplerOrbit:
    """The Kepler problem ``q̈ = −GM q/|q|³`` in the plane, ``y = (q_x, q_y, p_x, p_y)``.

    Starts at perihelion of an orbit with semi-major axis 1 and eccentricity ``e``
    (GM = 1): ``q0 = (1 − e, 0)``, ``p0 = (0, √((1+e)/(1−e)))``; the period is 2π, the
    energy −½ and the angular momentum √(1 − e²).
    """

    eccentricity: float = 0.5
    orbits: int = 1
    steps: tuple[int, ...] = (400, 800, 1600, 3200)
    """Step counts per orbit for the convergence study."""

    name = "kepler"

    @property
    def t_end(self) -> float:
        return 2.0 * np.pi * self.orbits

    def initial_state(self) -> NDArray[np.float64]:
        e = self.eccentricity
        return np.array([1.0 - e, 0.0, 0.0, np.sqrt((1.0 + e) / (1.0 - e))])

    def rhs(self, t: float, y: NDArray[np.float64]) -> NDArray[np.float64]:
        q = y[:2]
        r3 = float(np.dot(q, q)) ** 1.5
        return np.array([y[2], y[3], -q[0] / r3, -q[1] / r3])

    def exact(self, t: float) -> NDArray[np.float64]:
        """Exact state at whole numbers of periods (the orbit closes)."""
        periods = t / (2.0 * np.pi)
        if abs(periods - round(periods)) > 1e-12:
            raise ValueError("the Kepler reference is known in closed form only at whole periods")
        return self.initial_state()

    def error(self, y_end: NDArray[np.float64]) -> float:
        """Distance of the final position from the exact one."""
        return float(np.linalg.norm(y_end[:2] - self.exact(self.t_end)[:2]))

    def energy(self, y: NDArray[np.float64]) -> NDArray[np.float64]:
        """``E = ½|p|² − 1/|q|`` for states of shape (..., 4)."""
        return np.asarray(
            0.5 * (y[..., 2] ** 2 + y[..., 3] ** 2) - 1.0 / np.hypot(y[..., 0], y[..., 1])
        )

    def angular_momentum(self, y: NDArray[np.float64]) -> NDArray[np.float64]:
        """``L = q × p`` for states of shape (..., 4)."""
        return np.asarray(y[..., 0] * y[..., 3] - y[..., 1] * y[..., 2])


PROBLEMS = {"oscillator": HarmonicOscillator, "kepler": KeplerOrbit}
