"""Particle life between steps: ageing, death and attribute ramps over normalised age."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from motes.state import Particles

__all__ = ["Curve", "Life"]


@dataclass(frozen=True, kw_only=True)
class Curve:
    """A piecewise-linear function of normalised age ``a = age / lifetime`` in [0, 1].

    Parameters
    ----------
    stops : sequence of (float, value)
        ``(a, value)`` pairs with increasing ``a``; ``value`` is a number or an RGB triple.
    """

    stops: Sequence[tuple[float, float | Sequence[float]]]
    _at: NDArray[np.float64] = field(init=False, repr=False)
    _values: NDArray[np.float64] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        at = np.array([s[0] for s in self.stops], dtype=np.float64)
        values = np.array([np.atleast_1d(s[1]) for s in self.stops], dtype=np.float64)
        if at.size < 1 or np.any(np.diff(at) <= 0) or at[0] < 0 or at[-1] > 1:
            raise ValueError("curve stops need increasing positions within [0, 1]")
        object.__setattr__(self, "_at", at)
        object.__setattr__(self, "_values", values)

    def __call__(self, a: NDArray[np.float64]) -> NDArray[np.float64]:
        """Values at normalised ages ``a`` (n,): shape (n,) or (n, 3)."""
        columns = [np.interp(a, self._at, self._values[:, k])
                   for k in range(self._values.shape[1])]
        return np.asarray(columns[0] if len(columns) == 1 else np.column_stack(columns))


@dataclass(kw_only=True)
class Life:
    """Ages particles, kills them, and applies ramps (Reeves' extinction and dynamics).

    Death: when age exceeds lifetime, when the ``alpha × brightness`` intensity drops below
    ``min_intensity``, or when outside the box ``region`` (lower, upper).

    Parameters
    ----------
    color : Curve, optional
        RGB multiplier of the birth ``tint`` over normalised age.
    size : Curve, optional
        Multiplier of the birth radius.
    alpha : Curve, optional
        Multiplier of the birth alpha.
    """

    color: Curve | None = None
    size: Curve | None = None
    alpha: Curve | None = None
    min_intensity: float = 0.0
    region: tuple[Sequence[float], Sequence[float]] | None = None
    deaths: int = 0

    def apply(self, particles: Particles, dt: float) -> bool:
        """Advance ages by ``dt``, remove the dead, update ramped fields. True if any died."""
        if particles.n == 0:
            return False
        age = particles.field("age")
        age += dt
        lifetime = particles.field("lifetime")
        dead = age > lifetime
        if self.region is not None:
            lower, upper = (np.asarray(v, dtype=np.float64) for v in self.region)
            outside = np.any((particles.position < lower) | (particles.position > upper), axis=1)
            dead |= outside
        a = np.clip(age / lifetime, 0.0, 1.0)
        tint = particles.field("tint")
        color = tint * self.color(a) if self.color is not None else tint
        alpha = particles.field("alpha")
        if self.alpha is not None:
            alpha_now = particles.field("alpha_birth") * self.alpha(a)
            alpha[:] = alpha_now
        if self.min_intensity > 0:
            dead |= alpha * np.max(color, axis=1) < self.min_intensity
        particles.field("color")[:] = color
        if self.size is not None:
            particles.field("radius")[:] = particles.field("radius_birth") * self.size(a)
        removed = particles.remove(dead) if dead.any() else 0
        self.deaths += removed
        return removed > 0
