"""Unary forces: each acts on every particle on its own (Witkin & Baraff's unary forces)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from motes.forces import _kernels
from motes.forces.base import ForceContext

__all__ = ["Gravity", "LinearDrag"]


@dataclass(frozen=True, kw_only=True)
class Gravity:
    """Uniform gravity, ``f = m g``.

    Parameters
    ----------
    acceleration : sequence of float, length d
        ``g`` in m/s²; (0, -9.81) or (0, 0, -9.81) for Earth with z (or y) up.
    """

    acceleration: Sequence[float]
    _g: NDArray[np.float64] = field(init=False, repr=False)
    pointwise_kernel: ClassVar[Any] = _kernels.uniform_acceleration_pointwise

    def __post_init__(self) -> None:
        g = np.asarray(self.acceleration, dtype=np.float64)
        if g.ndim != 1 or g.shape[0] not in (2, 3) or not np.isfinite(g).all():
            raise ValueError(f"gravity acceleration must be 2 or 3 finite numbers, got {g}")
        object.__setattr__(self, "_g", g)

    def _check(self, ctx: ForceContext) -> None:
        if self._g.shape[0] != ctx.dim:
            raise ValueError(f"gravity has {self._g.shape[0]} components for a {ctx.dim}-D system")

    def accumulate(self, ctx: ForceContext, out: NDArray[np.float64]) -> None:
        self._check(ctx)
        _kernels.add_uniform_acceleration(ctx.mass, self._g, out)

    def pointwise_parameters(self) -> NDArray[np.float64]:
        return self._g

    def energy(self, ctx: ForceContext) -> float:
        """``E = −Σ_i m_i g·x_i``."""
        self._check(ctx)
        return float(-ctx.mass @ (ctx.position @ self._g))


@dataclass(frozen=True, kw_only=True)
class LinearDrag:
    """Viscous drag, ``f = −k_d v``.

    Parameters
    ----------
    coefficient : float
        ``k_d`` in kg/s, ≥ 0. A particle of mass m slows with time constant m / k_d.
    """

    coefficient: float
    pointwise_kernel: ClassVar[Any] = _kernels.linear_drag_pointwise

    def __post_init__(self) -> None:
        if not self.coefficient >= 0:
            raise ValueError(f"drag coefficient must be ≥ 0, got {self.coefficient}")

    def accumulate(self, ctx: ForceContext, out: NDArray[np.float64]) -> None:
        _kernels.add_linear_drag(ctx.velocity, float(self.coefficient), out)

    def pointwise_parameters(self) -> NDArray[np.float64]:
        return np.array([self.coefficient], dtype=np.float64)
