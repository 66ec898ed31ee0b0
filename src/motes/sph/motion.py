"""Prescribed (kinematic) motion of boundaries: a rigid translation through keyframes."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["Keyframes"]


@dataclass(frozen=True, init=False)
class Keyframes:
    """A piecewise-linear translation ``o(t)`` through keys ``(t_k, o_k)``.

    Held at the first key's offset before it and at the last key's after it; the velocity
    is the slope of the segment ``[t_k, t_{k+1})`` holding t (right-continuous), zero
    outside the keys.

    Parameters
    ----------
    keys : array_like, shape (k, 1 + d)
        Rows ``[t, o_1, …, o_d]``: time, s, and offset from the body's rest placement, m;
        times strictly increasing.
    """

    times: NDArray[np.float64]
    offsets: NDArray[np.float64]

    def __init__(self, keys: ArrayLike) -> None:
        table = np.asarray(keys, dtype=np.float64)
        if table.ndim != 2 or table.shape[0] < 1 or table.shape[1] < 2:
            raise ValueError("keyframes need rows [t, offset...] (at least one)")
        if np.any(np.diff(table[:, 0]) <= 0):
            raise ValueError("keyframe times must increase strictly")
        if not np.all(np.isfinite(table)):
            raise ValueError("keyframes must be finite")
        object.__setattr__(self, "times", table[:, 0].copy())
        object.__setattr__(self, "offsets", table[:, 1:].copy())

    @property
    def dim(self) -> int:
        return int(self.offsets.shape[1])

    def offset(self, t: float) -> NDArray[np.float64]:
        """o(t), m, shape (d,)."""
        return np.array([np.interp(t, self.times, self.offsets[:, axis])
                         for axis in range(self.dim)])

    def velocity(self, t: float) -> NDArray[np.float64]:
        """do/dt on the segment holding t, m/s, shape (d,)."""
        k = int(np.searchsorted(self.times, t, side="right")) - 1
        if k < 0 or k >= len(self.times) - 1:
            return np.zeros(self.dim)
        return np.asarray((self.offsets[k + 1] - self.offsets[k])
                          / (self.times[k + 1] - self.times[k]))
