"""SPH smoothing kernels in 2-D and 3-D, all with compact support h (zero for r ≥ h).

Each kernel is data: its name, normalisation per dimension and a profile ``f(q)`` with
``q = r/h``, so that ``W(r) = σ_d / h^d · f(q)`` and ``∇W(r) = σ_d / h^(d+1) · f'(q) r̂``.
The constants are checked by integrating W to 1 (tests), not copied.

* cubic spline (Monaghan's M4, support-radius form as in SPlisHSPlasH):
  ``f = 6q³ − 6q² + 1`` for q ≤ ½, ``2(1 − q)³`` for ½ < q ≤ 1; σ = 40/(7π) (2-D), 8/π (3-D).
* Wendland C2 (Wendland 1995; Dehnen & Aly 2012): ``f = (1 − q)⁴ (1 + 4q)``;
  σ = 7/π (2-D), 21/(2π) (3-D).
* Müller et al. 2003 poly6: ``f = (1 − q²)³``; σ = 4/π (2-D), 315/(64π) (3-D).
* Müller et al. 2003 spiky: ``f = (1 − q)³``; σ = 10/π (2-D), 15/π (3-D).
* Müller et al. 2003 viscosity: ``f = −q³/2 + q² + 1/(2q) − 1``; σ = 10/(3π) (2-D),
  15/(2π) (3-D); its Laplacian ``∇²W = σ_lap / h^(d+2) · (1 − q)`` with σ_lap = 45/π (3-D,
  exact) and 40/π (2-D). In 2-D the exact Laplacian is not of this form; 40/π is the
  constant for which ``∫ r² ∇²W dV = 2d`` holds, as it does for every normalised kernel
  (integrate by parts: ``∇²r² = 2d``) — both 20/π and 40/π are in use in the literature
  after Müller et al. 2003; 20/π halves the viscosity.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["KERNELS", "Kernel"]

KernelName = Literal["cubic", "wendland", "poly6", "spiky", "viscosity"]


@dataclass(frozen=True)
class Kernel:
    """A radial kernel of support ``h``; see the module docstring for the profiles."""

    name: KernelName
    normalisation: dict[int, float]

    def _profile(self, q: NDArray[np.float64]) -> tuple[NDArray[np.float64],
                                                         NDArray[np.float64]]:
        """``f(q)`` and ``f'(q)`` for q in [0, 1] (zero outside)."""
        inside = q < 1.0
        q = np.where(inside, q, 1.0)
        if self.name == "cubic":
            near = q <= 0.5
            f = np.where(near, 6 * q**3 - 6 * q**2 + 1, 2 * (1 - q) ** 3)
            df = np.where(near, 18 * q**2 - 12 * q, -6 * (1 - q) ** 2)
        elif self.name == "wendland":
            f = (1 - q) ** 4 * (1 + 4 * q)
            df = -20 * q * (1 - q) ** 3
        elif self.name == "poly6":
            f = (1 - q**2) ** 3
            df = -6 * q * (1 - q**2) ** 2
        elif self.name == "spiky":
            f = (1 - q) ** 3
            df = -3 * (1 - q) ** 2
        else:
            safe = np.maximum(q, 1e-12)
            f = -(safe**3) / 2 + safe**2 + 1 / (2 * safe) - 1
            df = -1.5 * safe**2 + 2 * safe - 1 / (2 * safe**2)
        return np.where(inside, f, 0.0), np.where(inside, df, 0.0)

    def value(self, r: ArrayLike, h: float, dim: int) -> NDArray[np.float64]:
        """``W(r)``, units 1/m^d."""
        f, _ = self._profile(np.asarray(r, dtype=np.float64) / h)
        return np.asarray(self.normalisation[dim] / h**dim * f)

    def gradient(self, displacement: ArrayLike, h: float) -> NDArray[np.float64]:
        """``∇W`` at displacements ``x_i − x_j`` (n, d), units 1/m^(d+1)."""
        d = np.asarray(displacement, dtype=np.float64)
        dim = d.shape[-1]
        r = np.linalg.norm(d, axis=-1)
        _, df = self._profile(r / h)
        unit = d / np.maximum(r, 1e-300)[..., None]
        return np.asarray((self.normalisation[dim] / h ** (dim + 1) * df)[..., None] * unit)

    def laplacian(self, r: ArrayLike, h: float, dim: int) -> NDArray[np.float64]:
        """``∇²W`` of the viscosity kernel (Müller et al. 2003), units 1/m^(d+2)."""
        if self.name != "viscosity":
            raise ValueError("only the viscosity kernel has a closed-form Laplacian here")
        q = np.asarray(r, dtype=np.float64) / h
        factor = {2: 40.0 / np.pi, 3: 45.0 / np.pi}[dim]
        return np.asarray(np.where(q < 1.0, factor / h ** (dim + 2) * (1.0 - q), 0.0))


KERNELS: dict[str, Kernel] = {
    "cubic": Kernel("cubic", {2: 40.0 / (7.0 * np.pi), 3: 8.0 / np.pi}),
    "wendland": Kernel("wendland", {2: 7.0 / np.pi, 3: 21.0 / (2.0 * np.pi)}),
    "poly6": Kernel("poly6", {2: 4.0 / np.pi, 3: 315.0 / (64.0 * np.pi)}),
    "spiky": Kernel("spiky", {2: 10.0 / np.pi, 3: 15.0 / np.pi}),
    "viscosity": Kernel("viscosity", {2: 10.0 / (3.0 * np.pi), 3: 15.0 / (2.0 * np.pi)}),
}
"""Every kernel by name."""
