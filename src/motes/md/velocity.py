"""Initial velocities at a temperature with zero total momentum."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["degrees_of_freedom", "temperature", "thermal_velocities"]


def degrees_of_freedom(n: int, dim: int) -> int:
    """``d·N − d``: the centre-of-mass motion is removed (LAMMPS' default ``compute temp``)."""
    return dim * n - dim


def temperature(velocity: NDArray[np.float64], mass: NDArray[np.float64]) -> float:
    """Kinetic temperature ``T = Σ m v² / N_f`` in reduced units (k_B = 1)."""
    n, dim = velocity.shape
    dof = degrees_of_freedom(n, dim)
    return float(np.sum(mass[:, None] * velocity**2) / dof) if dof > 0 else 0.0


def thermal_velocities(mass: NDArray[np.float64], dim: int, target: float,
                       rng: np.random.Generator) -> NDArray[np.float64]:
    """Velocities with zero total momentum scaled to temperature ``target`` exactly.

    Components are drawn uniformly (as LAMMPS' ``velocity create`` does by default), the
    mass-weighted mean is removed and the result rescaled to ``target``.
    """
    if target < 0:
        raise ValueError(f"temperature must be ≥ 0, got {target}")
    n = mass.shape[0]
    velocity = rng.uniform(-0.5, 0.5, (n, dim)) / np.sqrt(mass)[:, None]
    velocity -= (mass @ velocity) / mass.sum()
    current = temperature(velocity, mass)
    if current > 0:
        velocity *= np.sqrt(target / current)
    return np.asarray(velocity)
