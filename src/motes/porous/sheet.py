"""Water in a porous sheet: a cloth's nodes holding water that moves along the cloth.

Each node i stands for its dual patch of the sheet, of area ``A_i`` and thickness ``h``,
holding water ``w_i``; its pores hold ``c_i = ρ_w φ A_i h`` (saturation ``S_i =
min(w_i / c_i, 1)``) and water beyond that is a film whose head is ``ψ_i = |g| (w_i −
c_i)⁺ / A_i``. Water moves along the sheet's edges down the potential (Richards'
equation on the surface)

``Φ_i = p_c(S_i) + ψ_i − ρ_w g·x_i``,

``p_c`` the material's capillary pressure (suction, ≤ 0) and ``−ρ_w g·x`` gravity's
potential, so that on a tilted or hanging sheet the component of gravity along each
edge, ``g·(x_j − x_i) / ℓ_ij``, drives water downhill. Between edge neighbours i, j the
two-point Darcy flux in a step Δt is

``F_ij = ρ_w (K/μ) k_r(S_up) (h w_ij / ℓ_ij) (Φ_j − Φ_i) Δt``,

``w_ij`` the width of the dual face the edge crosses, ``ℓ_ij`` its rest length and
``k_r = S_up^n`` the upstream node's relative permeability (Bear 1972; the same
finite-volume law as :mod:`motes.porous.body`, on the cloth's graph instead of a
lattice). Water keeps its momentum as it moves: each flux carries its donor's velocity
(:attr:`PorousSheet.momentum_in`), for the coupling that sets the nodes' masses.

Where water leaves: a saturated node with no edge neighbour below it along gravity (the
lowest points of a hanging or draped sheet) seeps at gravity's Darcy rate ``ρ_w (K/μ)
(ρ_w |g| + ψ_i / h) A_i`` into its drip store, which a coupling to a fluid lets fall as
drops (a drop hangs on its node, and weighs on it, until it falls). Patkar & Chaudhuri
(2013, *Wetting of porous solids*) diffuse water between cloth particles in the same
spirit; the fluxes here are Darcy's, so a measured permeability and suction give the
rise's speed and height.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motes.porous import _kernels
from motes.porous.material import PorousMaterial

__all__ = ["PARALLEL_NODES", "PorousSheet", "edge_table"]

PARALLEL_NODES = 20_000
"""Sheets of at least this many nodes move their water on every thread."""


def edge_table(edges: NDArray[np.int64], values: NDArray[np.float64],
               count: int) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """Each node's edge neighbours and a per-edge value, padded rows.

    Parameters
    ----------
    edges : ndarray of int, shape (e, 2)
    values : ndarray, shape (e,)
    count : int
        Number of nodes n.

    Returns
    -------
    neighbours : ndarray of int, shape (n, k)
        Row i lists the edges where i is the first end, then those where it is the second,
        each in edge order; −1 past its last (k the largest degree).
    table : ndarray, shape (n, k)
        The value of each listed edge (0 in the padding).
    """
    ends = np.concatenate([edges, edges[:, ::-1]])
    repeated = np.concatenate([values, values])
    order = np.lexsort((np.arange(len(ends)), ends[:, 0]))
    ends, repeated = ends[order], repeated[order]
    degree = np.bincount(ends[:, 0], minlength=count)
    width = max(int(degree.max()) if count else 0, 1)
    first = np.concatenate([[0], np.cumsum(degree)[:-1]])
    slot = np.arange(len(ends)) - first[ends[:, 0]]
    neighbours = np.full((count, width), -1, dtype=np.int64)
    table = np.zeros((count, width))
    neighbours[ends[:, 0], slot] = ends[:, 1]
    table[ends[:, 0], slot] = repeated
    return neighbours, table


@dataclass(kw_only=True, eq=False)
class PorousSheet:
    """A porous sheet's nodes, their patches and the water they hold and move.

    Parameters
    ----------
    position : array_like, shape (n, 3)
        The nodes now, m (a coupling moves them with the cloth: :meth:`place`).
    edges : array_like of int, shape (e, 2)
        Node pairs water flows between (a cloth's structural edges).
    rest_length : ndarray, shape (e,)
        ℓ of each edge, m (a scalar is taken for every edge).
    width : ndarray, shape (e,)
        Width w of the dual face each edge crosses, m.
    area : ndarray, shape (n,)
        Area A of each node's dual patch, m².
    thickness : float
        h, m.
    material : PorousMaterial
    gravity : array_like, shape (3,)
        m/s².
    initial_saturation : float or array_like
        In [0, 1].
    reservoir : array_like of bool, shape (n,), optional
        Nodes held saturated (dipped in a water table); the water they take is counted in
        :attr:`supplied`.

    Attributes
    ----------
    water, drip : ndarray, shape (n,)
        Water held and the drop forming under each node, kg.
    velocity : ndarray, shape (n, 3)
        The nodes' velocities, m/s (set with :meth:`place`): what moving water carries.
    momentum_in : ndarray, shape (n, 3)
        Momentum water carried into each node (out: negative) since :meth:`take_momentum`,
        kg·m/s.
    supplied : float
        Water the reservoir nodes took, kg.
    """

    position: NDArray[np.float64]
    edges: NDArray[np.int64]
    rest_length: NDArray[np.float64]
    width: NDArray[np.float64]
    area: NDArray[np.float64]
    thickness: float
    material: PorousMaterial
    gravity: NDArray[np.float64]
    initial_saturation: ArrayLike = 0.0
    reservoir: NDArray[np.bool_] | None = None
    water: NDArray[np.float64] = field(init=False)
    drip: NDArray[np.float64] = field(init=False)
    velocity: NDArray[np.float64] = field(init=False, repr=False)
    momentum_in: NDArray[np.float64] = field(init=False, repr=False)
    supplied: float = field(init=False, default=0.0)

    def __post_init__(self) -> None:
        self.position = np.array(self.position, dtype=np.float64)
        n = self.position.shape[0]
        if self.position.shape != (n, 3):
            raise ValueError("a porous sheet's nodes must have shape (n, 3)")
        self.edges = np.asarray(self.edges, dtype=np.int64).reshape(-1, 2)
        e = self.edges.shape[0]
        self.rest_length = np.broadcast_to(np.asarray(self.rest_length, float), (e,)).copy()
        self.width = np.broadcast_to(np.asarray(self.width, float), (e,)).copy()
        self.area = np.broadcast_to(np.asarray(self.area, float), (n,)).copy()
        self.gravity = np.asarray(self.gravity, dtype=np.float64).reshape(3)
        if e and (self.edges.min() < 0 or self.edges.max() >= n):
            raise ValueError(f"porous sheet edges must join nodes 0..{n - 1}")
        checks = {"thickness": self.thickness > 0, "area": bool(np.all(self.area > 0)),
                  "width": bool(np.all(self.width > 0)),
                  "rest_length": bool(np.all(self.rest_length > 0))}
        bad = [name for name, ok in checks.items() if not ok]
        if bad:
            raise ValueError(f"porous sheet: {', '.join(bad)} must be > 0")
        start = np.broadcast_to(np.asarray(self.initial_saturation, dtype=np.float64), (n,))
        if np.any((start < 0) | (start > 1)):
            raise ValueError("initial saturation must lie in [0, 1]")
        self.reservoir = (np.zeros(n, dtype=bool) if self.reservoir is None
                          else np.asarray(self.reservoir, dtype=bool).reshape(n))
        m = self.material
        self.capacity = m.water_density * m.porosity * self.area * self.thickness
        self.water = start * self.capacity
        self.water[self.reservoir] = self.capacity[self.reservoir]
        self.drip = np.zeros(n)
        self.velocity = np.zeros((n, 3))
        self.momentum_in = np.zeros((n, 3))
        conductance = (m.water_density * m.permeability * self.thickness * self.width
                       / (m.water_viscosity * self.rest_length))
        self.neighbours, self.conductance = edge_table(self.edges, conductance, n)

    @property
    def n(self) -> int:
        return int(self.position.shape[0])

    def place(self, position: NDArray[np.float64], velocity: NDArray[np.float64]) -> None:
        """Move the nodes to ``position`` (n, 3), m, moving at ``velocity`` (n, 3), m/s."""
        self.position[...] = position
        self.velocity[...] = velocity

    def take_momentum(self) -> NDArray[np.float64]:
        """:attr:`momentum_in` (n, 3), then cleared."""
        taken = self.momentum_in.copy()
        self.momentum_in[...] = 0.0
        return taken

    # -- water -----------------------------------------------------------------------------

    @property
    def saturation(self) -> NDArray[np.float64]:
        """S ∈ [0, 1], shape (n,)."""
        return np.asarray(np.clip(self.water / self.capacity, 0.0, 1.0))

    def total_water(self) -> float:
        """Water held and dripping, kg."""
        return float(self.water.sum() + self.drip.sum())

    def _fall(self) -> NDArray[np.float64]:
        """``g·(x_j − x_i)`` of each listed edge from its node i, (n, k), m²/s² (0 in the
        padding): positive where the neighbour lies below."""
        neighbour = np.maximum(self.neighbours, 0)
        fall = (self.position[neighbour] - self.position[:, None, :]) @ self.gravity
        return np.asarray(np.where(self.neighbours >= 0, fall, 0.0))

    def stable_step(self, fall: NDArray[np.float64] | None = None) -> float:
        """Largest explicit transport step, s (``fall``: :meth:`_fall`, if at hand).

        Each node's rate is the sum over its edges of the conductance over its capacity
        times the potential's sensitivity to its water: ``p_e`` (capillary),
        ``n ρ_w |g| ℓ`` (gravity, through ``k_r``), and ``c |g| / A`` (the film's head).
        """
        m = self.material
        g = float(np.linalg.norm(self.gravity))
        rise = np.abs(self._fall() if fall is None else fall) / max(g, 1e-300)
        sensitivity = (m.entry_suction + m.relative_permeability_exponent * m.water_density
                       * g * rise + self.capacity[:, None] * g / self.area[:, None])
        rate = (self.conductance * sensitivity).sum(axis=1) / self.capacity
        top = float(rate.max()) if self.n else 0.0
        return 0.8 / top if top > 0 else float("inf")

    def lowest(self, fall: NDArray[np.float64] | None = None) -> NDArray[np.bool_]:
        """Nodes with no edge neighbour below them along gravity, (n,)."""
        below = (self._fall() if fall is None else fall) > 0
        return np.asarray(~below.any(axis=1))

    def transport(self, dt: float) -> None:
        """Move water along the sheet for ``dt`` seconds (sub-stepped to stay stable)."""
        if dt <= 0:
            return
        fall = self._fall()  # one gather of the edges serves the step size and the outlets
        steps = max(1, int(np.ceil(dt / self.stable_step(fall))))
        m, g = self.material, float(np.linalg.norm(self.gravity))
        # Height against gravity, m: the nodes stay where the cloth put them for dt.
        elevation = -(self.position @ self.gravity) / g if g > 0 else np.zeros(self.n)
        supplied = np.zeros(self.n)
        kernel = (_kernels.sheet_transport if self.n >= PARALLEL_NODES
                  else _kernels.sheet_transport_serial)
        kernel(
            steps, dt / steps, self.water, self.drip, self.capacity, self.area, elevation,
            self.velocity, self.neighbours, self.conductance, self.lowest(fall), self.reservoir,
            m.entry_suction, m.relative_permeability_exponent, m.water_density,
            m.permeability / m.water_viscosity, g, self.thickness, self.momentum_in,
            supplied)
        self.supplied += float(supplied.sum())

    # -- checkpoints -----------------------------------------------------------------------

    def get_state(self) -> dict[str, Any]:
        return {"water": self.water.copy(), "drip": self.drip.copy(),
                "supplied": self.supplied, "position": self.position.copy(),
                "velocity": self.velocity.copy(), "momentum_in": self.momentum_in.copy()}

    def set_state(self, state: dict[str, Any]) -> None:
        self.water = np.array(state["water"], dtype=np.float64)
        self.drip = np.array(state["drip"], dtype=np.float64)
        self.supplied = float(state["supplied"])
        self.place(np.asarray(state["position"]), np.asarray(state["velocity"]))
        self.momentum_in[...] = state["momentum_in"]
