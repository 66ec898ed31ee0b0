"""A force given as a Python callable on arrays."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motes.forces.base import ForceContext

__all__ = ["CallableForce"]

ForceFunction = Callable[
    [float, NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]], ArrayLike
]


@dataclass(frozen=True, kw_only=True)
class CallableForce:
    """A user force ``function(t, position, velocity, mass) -> forces``.

    Parameters
    ----------
    function : callable
        Receives the time (s), positions and velocities (n, d) and masses (n,) and returns
        forces of shape (n, d) in newtons. It must not modify its inputs. Vectorise it
        with NumPy: it is called once per derivative evaluation, not per particle.
    potential : callable, optional
        ``potential(t, position) -> float``: the energy, for a conservative force.
    """

    function: ForceFunction
    potential: Callable[[float, NDArray[np.float64]], float] | None = None

    def accumulate(self, ctx: ForceContext, out: NDArray[np.float64]) -> None:
        forces = np.asarray(self.function(ctx.t, ctx.position, ctx.velocity, ctx.mass))
        if forces.shape != out.shape:
            raise ValueError(
                f"force function returned shape {forces.shape}, expected {out.shape}"
            )
        out += forces

    def energy(self, ctx: ForceContext) -> float:
        """The potential's value, or 0 when none was given."""
        return 0.0 if self.potential is None else float(self.potential(ctx.t, ctx.position))
