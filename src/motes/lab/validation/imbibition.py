"""The similarity solution of horizontal imbibition, solved independently of motes' lattice.

Richards' equation for a horizontal column with the linear retention curve
``p_c = −p_e (1 − S)`` and ``k_r = Sⁿ`` (:class:`motes.porous.PorousMaterial`) is the
nonlinear diffusion equation

``∂S/∂t = ∂/∂x (D₀ Sⁿ ∂S/∂x)``, ``D₀ = K p_e / (μ φ)``,

with S = 1 held at x = 0 and S = 0 ahead. Boltzmann's variable ``ξ = x / √(D₀ t)`` turns it
into the ordinary problem ``−(ξ/2) f' = (fⁿ f')'``, ``f(0) = 1``, which for n ≥ 1 has a
sharp front at a finite ``ξ_f`` where f and the flux vanish (Philip, "The theory of
infiltration: 1", Soil Sci. 83, 1957; Barenblatt's porous-medium fronts). Integrating the
equation from the front gives ``fⁿ ≈ n ξ_f (ξ_f − ξ)/2`` just behind it; from there the
ODE is integrated back to ξ = 0 with SciPy and ``ξ_f`` is shot until ``f(0) = 1``.

The water taken up per unit cross-section is then ``I(t) = φ ∫ S dx = s √t`` with the
sorptivity ``s = φ √D₀ ∫₀^ξ_f f dξ`` (m/√s), and the front is at ``x_f = ξ_f √(D₀ t)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["Similarity", "parlange_sorptivity", "similarity_solution"]


@dataclass(frozen=True)
class Similarity:
    """``f(ξ)`` on a grid, the front ``ξ_f`` and ``∫ f dξ`` (for D₀ = 1)."""

    xi: np.ndarray
    f: np.ndarray
    front: float
    integral: float

    def sorptivity(self, porosity: float, diffusivity: float) -> float:
        """``s = φ √D₀ ∫ f dξ``, m/√s."""
        return porosity * math.sqrt(diffusivity) * self.integral


def _shoot(front: float, n: float, start: float = 1e-6) -> tuple[float, object]:
    """f(0) for a trial front, integrating from just behind it back to ξ = 0."""
    from scipy.integrate import solve_ivp

    xi0 = front * (1.0 - start)
    f0 = (n * front * (front - xi0) / 2.0) ** (1.0 / n)
    flux0 = -front / 2.0 * f0  # fⁿ f' near the front

    def rhs(xi: float, y: np.ndarray) -> np.ndarray:
        f, flux, _ = y
        slope = flux / max(f, 1e-300) ** n
        return np.array([slope, -xi / 2.0 * slope, f])

    solution = solve_ivp(rhs, (xi0, 0.0), [f0, flux0, 0.0], method="LSODA", rtol=1e-10,
                         atol=1e-12, dense_output=True)
    return float(solution.y[0, -1]), solution


def similarity_solution(n: float = 3.0) -> Similarity:
    """Solve ``−(ξ/2) f' = (fⁿ f')'``, ``f(0) = 1``, ``f(ξ_f) = 0`` (D₀ = 1), n ≥ 1."""
    from scipy.optimize import brentq

    if n < 1:
        raise ValueError(f"the front is sharp only for n ≥ 1, got {n}")
    front = brentq(lambda xf: _shoot(xf, n)[0] - 1.0, 0.05, 20.0, xtol=1e-13)
    _, solution = _shoot(front, n)
    xi = np.linspace(front, 0.0, 400)
    values = solution.sol(xi)  # type: ignore[attr-defined]
    # The third component accumulated ∫ f dξ from the front down to 0 (a negative span).
    return Similarity(xi=xi[::-1], f=values[0][::-1], front=front,
                      integral=float(-values[2][-1]))


def parlange_sorptivity(n: float) -> float:
    """Parlange's (1975, Soil Sci. 119) approximation ``s² ≈ ∫₀¹ (1 + S) D(S) dS`` for
    D = Sⁿ (φ = D₀ = 1): an independent estimate, good to a few per cent."""
    return math.sqrt(1.0 / (n + 1.0) + 1.0 / (n + 2.0))
