"""N-ary forces: damped springs between index pairs."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motes.forces import _kernels
from motes.forces.base import ForceContext
from motes.forces.jacobians import BlockPattern, spring_jacobians

if TYPE_CHECKING:  # SciPy's sparse modules are imported where used (start-up time)
    import scipy.sparse as sp

__all__ = ["DampedSprings"]


def _per_spring(value: ArrayLike, count: int, name: str) -> NDArray[np.float64]:
    array = np.broadcast_to(np.asarray(value, dtype=np.float64), (count,)).copy()
    if not np.isfinite(array).all() or np.any(array < 0):
        raise ValueError(f"spring {name} must be finite and ≥ 0")
    return array


@dataclass(frozen=True, kw_only=True)
class DampedSprings:
    """Damped springs between particle pairs (Witkin & Baraff, *Particle System Dynamics*).

    With ``l = x_a − x_b`` and ``l̇ = v_a − v_b`` each spring applies

        f_a = −[k_s(|l| − r) + k_d (l̇·l)/|l|] l/|l|,     f_b = −f_a,

    so internal forces sum to zero and momentum is conserved.

    Parameters
    ----------
    pairs : array_like of int, shape (m, 2)
        Particle indices ``(a, b)`` of each spring.
    rest_length : array_like, shape (m,) or scalar
        ``r``, m.
    stiffness : array_like, shape (m,) or scalar
        ``k_s``, N/m.
    damping : array_like, shape (m,) or scalar
        ``k_d``, kg/s.
    """

    pairs: ArrayLike
    rest_length: ArrayLike
    stiffness: ArrayLike
    damping: ArrayLike = 0.0
    _pairs: NDArray[np.int64] = field(init=False, repr=False)
    _rest: NDArray[np.float64] = field(init=False, repr=False)
    _ks: NDArray[np.float64] = field(init=False, repr=False)
    _kd: NDArray[np.float64] = field(init=False, repr=False)
    _csr: dict[int, tuple[NDArray[np.int64], NDArray[np.int64]]] = field(
        init=False, repr=False, default_factory=dict
    )
    _patterns: dict[tuple[int, int], BlockPattern] = field(
        init=False, repr=False, default_factory=dict
    )

    def __post_init__(self) -> None:
        pairs = np.asarray(self.pairs, dtype=np.int64).reshape(-1, 2)
        if np.any(pairs < 0):
            raise ValueError("spring indices must be ≥ 0")
        if np.any(pairs[:, 0] == pairs[:, 1]):
            raise ValueError("a spring must join two different particles")
        count = pairs.shape[0]
        object.__setattr__(self, "_pairs", np.ascontiguousarray(pairs))
        object.__setattr__(self, "_rest", _per_spring(self.rest_length, count, "rest_length"))
        object.__setattr__(self, "_ks", _per_spring(self.stiffness, count, "stiffness"))
        object.__setattr__(self, "_kd", _per_spring(self.damping, count, "damping"))

    @classmethod
    def from_positions(
        cls, pairs: ArrayLike, position: ArrayLike, *, stiffness: ArrayLike,
        damping: ArrayLike = 0.0,
    ) -> DampedSprings:
        """Springs at rest in the given configuration, shape (n, d)."""
        index = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
        x = np.asarray(position, dtype=np.float64)
        rest = np.linalg.norm(x[index[:, 0]] - x[index[:, 1]], axis=1)
        return cls(pairs=index, rest_length=rest, stiffness=stiffness, damping=damping)

    @property
    def stiffness_now(self) -> NDArray[np.float64]:
        """``k_s`` of every spring now, shape (m,), N/m; read-only view."""
        view = self._ks.view()
        view.flags.writeable = False
        return view

    def set_stiffness(self, stiffness: ArrayLike) -> None:
        """Change ``k_s`` in place, shape (m,) or scalar, N/m (a cloth weakening as it
        wets: :class:`motes.coupling.WetCloth`)."""
        self._ks[...] = _per_spring(stiffness, self.count, "stiffness")

    @property
    def index_pairs(self) -> NDArray[np.int64]:
        """Particle indices of every spring, shape (m, 2); read-only view."""
        view = self._pairs.view()
        view.flags.writeable = False
        return view

    @property
    def count(self) -> int:
        """Number of springs."""
        return int(self._pairs.shape[0])

    def _incidence(self, n: int) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """CSR map particle → incident springs, built once per particle count."""
        if n not in self._csr:
            if self.count and int(self._pairs.max()) >= n:
                raise IndexError(
                    f"spring index {int(self._pairs.max())} out of range for {n} particles"
                )
            ends = self._pairs.reshape(-1)
            order = np.argsort(ends, kind="stable")
            incident = (order // 2).astype(np.int64)
            offsets = np.zeros(n + 1, dtype=np.int64)
            np.cumsum(np.bincount(ends, minlength=n), out=offsets[1:])
            self._csr.clear()
            self._csr[n] = (offsets, incident)
        return self._csr[n]

    def accumulate(self, ctx: ForceContext, out: NDArray[np.float64]) -> None:
        offsets, incident = self._incidence(ctx.n)
        _kernels.add_damped_springs(
            ctx.position, ctx.velocity, self._pairs, self._rest, self._ks, self._kd,
            offsets, incident, out,
        )

    def jacobians(self, ctx: ForceContext, definite: bool = False
                  ) -> tuple[sp.csr_matrix, sp.csr_matrix]:
        """``(∂f/∂x, ∂f/∂v)``, each (n·d, n·d).

        See :func:`motes.forces.jacobians.spring_jacobians`.
        """
        self._incidence(ctx.n)
        key = (ctx.n, ctx.dim)
        if key not in self._patterns:  # the matrices' structure, once per particle count
            self._patterns.clear()
            self._patterns[key] = BlockPattern.of(self._pairs, ctx.n, ctx.dim)
        return spring_jacobians(ctx.position, ctx.velocity, self._pairs, self._rest, self._ks,
                                self._kd, definite, pattern=self._patterns[key])

    def lengths(self, position: NDArray[np.float64]) -> NDArray[np.float64]:
        """Current spring lengths ``|l|``, shape (m,)."""
        return np.asarray(
            np.linalg.norm(position[self._pairs[:, 0]] - position[self._pairs[:, 1]], axis=1)
        )

    def energy(self, ctx: ForceContext) -> float:
        """``E = Σ ½ k_s (|l| − r)²``; the damping term does no conservative work."""
        self._incidence(ctx.n)
        stretch = self.lengths(ctx.position) - self._rest
        return float(0.5 * np.sum(self._ks * stretch**2))
