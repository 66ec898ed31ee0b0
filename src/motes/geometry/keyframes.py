"""Keyframed motion: a piecewise-linear path through (time, vector) keys.

Emitters follow one (their position), keyframed bodies and porous bodies another (their
offset from where they are placed).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["Keyframes"]


@dataclass(frozen=True, init=False)
class Keyframes:
    """A piecewise-linear path ``p(t)`` through keys ``(t_k, p_k)``.

    Held at the first key's value before it and at the last key's after it. The velocity is
    the slope of the segment holding t (``[t_k, t_{k+1})``, the last one closed), zero
    before the first key and after the last.

    Parameters
    ----------
    keys : sequence of (float, sequence of float)
        ``(time, vector)`` pairs, s and m; times strictly increasing, vectors all of one
        length d.
    """

    times: NDArray[np.float64]
    values: NDArray[np.float64]

    def __init__(self, keys: Sequence[tuple[float, Sequence[float]]]) -> None:
        if len(keys) < 1:
            raise ValueError("keyframes need at least one (time, vector) key")
        times = np.array([float(key[0]) for key in keys])
        try:
            values = np.array([np.asarray(key[1], dtype=np.float64) for key in keys])
        except ValueError:
            raise ValueError("keyframe vectors must all have the same length") from None
        if values.ndim != 2 or not np.all(np.isfinite(values)) or not np.all(np.isfinite(times)):
            raise ValueError("keyframes need finite (time, vector) keys")
        if np.any(np.diff(times) <= 0):
            raise ValueError("keyframe times must increase strictly")
        object.__setattr__(self, "times", times)
        object.__setattr__(self, "values", values)

    @property
    def dim(self) -> int:
        """Length d of the vectors."""
        return int(self.values.shape[1])

    def at(self, t: float) -> NDArray[np.float64]:
        """p(t), shape (d,)."""
        return np.array([np.interp(t, self.times, self.values[:, axis])
                         for axis in range(self.dim)])

    def velocity(self, t: float) -> NDArray[np.float64]:
        """dp/dt on the segment holding t, shape (d,) (per second)."""
        if len(self.times) < 2 or t < self.times[0] or t > self.times[-1]:
            return np.zeros(self.dim)
        k = int(np.clip(np.searchsorted(self.times, t, side="right") - 1, 0,
                        len(self.times) - 2))
        return np.asarray((self.values[k + 1] - self.values[k])
                          / (self.times[k + 1] - self.times[k]))
