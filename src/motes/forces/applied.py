"""Loads set from outside the particle system: what a coupling hands a model each step."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from motes.forces.base import ForceContext

if TYPE_CHECKING:  # SciPy's sparse modules are imported where used (start-up time)
    import scipy.sparse as sp

__all__ = ["AppliedLoads"]


@dataclass(kw_only=True)
class AppliedLoads:
    """Per-particle forces held for the next steps (a fluid's pressure on a cloth's
    nodes, set by :class:`motes.coupling.ClothFluid` after every fluid step).

    Over one step the loads are constant: to an implicit integrator they depend on
    neither positions nor velocities (both Jacobians are zero), as an explicit coupling's
    forces are (Akinci et al. 2012 hand the solid the fluid's force of the step).

    Parameters
    ----------
    count : int
        Particles of the system, n.
    dim : int

    Attributes
    ----------
    force : ndarray, shape (n, dim)
        The loads, N; rows past the system's particles are ignored.
    """

    count: int
    dim: int
    force: NDArray[np.float64] = field(init=False)

    def __post_init__(self) -> None:
        self.force = np.zeros((self.count, self.dim))

    def accumulate(self, ctx: ForceContext, out: NDArray[np.float64]) -> None:
        n = min(ctx.n, self.count)
        out[:n] += self.force[:n]

    def jacobians(self, ctx: ForceContext, definite: bool = False
                  ) -> tuple[sp.csr_matrix, sp.csr_matrix]:
        """Constant over a step: both Jacobians are 0."""
        import scipy.sparse as sp
        size = ctx.n * ctx.dim
        return sp.csr_matrix((size, size)), sp.csr_matrix((size, size))
