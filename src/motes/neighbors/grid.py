"""Neighbour search: a uniform-grid cell list with counting sort and an optional Verlet skin.

Lists are plain data (CSR arrays, as in jax-md): particle ``i``'s neighbours are
``indices[starts[i]:starts[i+1]]``, every pair listed from both sides, so a force kernel
gathers into ``i`` alone. With a skin the lists are built for ``radius + skin`` and kept
until some particle has moved more than ``skin/2`` since the build (then no pair within
``radius`` can be missing).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motes.neighbors import _kernels
from motes.ode.driver import NonFiniteStateError

__all__ = ["CrowdedError", "Domain", "NeighborList", "NeighborSearch", "pair_budget"]


class CrowdedError(NonFiniteStateError):
    """Particles crowded together past what neighbour lists can hold in memory: a state
    that blew up (thousands of particles squeezed into one spot), stopped before the
    lists exhaust the machine's memory."""


def pair_budget() -> int:
    """Most neighbour pairs one build may hold: a quarter of this machine's memory at
    8 bytes a pair (2**28 where the memory size is unknown)."""
    try:
        memory = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (AttributeError, ValueError, OSError):
        return 2**28
    return max(2**20, memory // 32)


@dataclass(frozen=True, kw_only=True)
class Domain:
    """The simulation box: periodic along some axes, open along the others.

    Parameters
    ----------
    lower, upper : sequence of float
        Corners of the box, m; used along periodic axes (open axes take the particles'
        extent).
    periodic : sequence of bool
        Per axis.
    """

    lower: ArrayLike
    upper: ArrayLike
    periodic: Sequence[bool]

    def __post_init__(self) -> None:
        lower, upper = np.asarray(self.lower, float), np.asarray(self.upper, float)
        if lower.shape != upper.shape or len(self.periodic) != lower.shape[0]:
            raise ValueError("domain lower, upper and periodic need one entry per axis")
        if np.any(upper <= lower):
            raise ValueError("domain upper must exceed lower on every axis")

    @property
    def lengths(self) -> NDArray[np.float64]:
        """Box edge lengths, shape (d,)."""
        return np.asarray(self.upper, float) - np.asarray(self.lower, float)

    @property
    def volume(self) -> float:
        """Box volume (area in 2-D)."""
        return float(np.prod(self.lengths))

    def wrap(self, position: NDArray[np.float64]) -> None:
        """Move positions back into the box along periodic axes, in place."""
        lower, lengths = np.asarray(self.lower, float), self.lengths
        for k, periodic in enumerate(self.periodic):
            if periodic:
                position[:, k] = lower[k] + np.mod(position[:, k] - lower[k], lengths[k])

    def displacement(self, a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
        """``a − b`` with the minimum-image convention along periodic axes."""
        d = np.asarray(a - b, dtype=np.float64)
        lengths = self.lengths
        for k, periodic in enumerate(self.periodic):
            if periodic:
                d[..., k] -= lengths[k] * np.floor(d[..., k] / lengths[k] + 0.5)
        return d


@dataclass(frozen=True)
class NeighborList:
    """CSR neighbour lists for a search radius.

    Attributes
    ----------
    starts : ndarray of int64, shape (n + 1,)
    indices : ndarray of int64, shape (pairs × 2,)
    radius : float
        The radius the lists are complete for (may be exceeded by listed pairs).
    """

    starts: NDArray[np.int64]
    indices: NDArray[np.int64]
    radius: float

    def pairs(self) -> set[tuple[int, int]]:
        """Unordered pairs ``(i, j)``, ``i < j`` (for tests)."""
        result = set()
        for i in range(self.starts.shape[0] - 1):
            for j in self.indices[self.starts[i] : self.starts[i + 1]]:
                result.add((min(i, int(j)), max(i, int(j))))
        return result


@dataclass(kw_only=True)
class NeighborSearch:
    """Shared, reusable neighbour search for every spatial force of a system.

    Parameters
    ----------
    domain : Domain, optional
        Periodic box; None means open along every axis.
    skin : float
        Verlet skin, m; 0 rebuilds at every query.
    cell_reach : int, optional
        Cells of ``radius / cell_reach`` searched ``cell_reach`` cells deep; by default 2
        for large 3-D boxes (dense LJ lists: 40 % fewer candidates) and 1 otherwise.
        SPH, with ~30 neighbours in 3-D, is faster with 1.
    grid_bounds : (lower, upper), optional
        Fixed extent of the cell grid along open axes (points outside fall into the edge
        cells, still correctly searched). A fixed grid keeps its stencil table from build
        to build; by default the grid spans the points' bounding box.
    every : int
        Consider a rebuild only from the ``every``-th step after the last build on (steps
        are counted by :meth:`step`; LAMMPS' ``neigh_modify every``); 1 considers one at
        every query.
    check : bool
        At a step where a rebuild is considered, rebuild only if some particle has moved
        more than half the skin since the last build (the default, and safe); False
        rebuilds then regardless (LAMMPS' ``check no``, as in its ``bench/in.lj``).

    Attributes
    ----------
    builds : int
        Lists built so far.
    dangerous : int
        Steps whose lists were kept although some particle had moved more than half the
        skin since they were built: pairs may have been missed (an upper bound on the steps
        that missed one). Always 0 with ``every = 1`` and ``check``. LAMMPS' "dangerous
        builds" count something related but different: rebuilds at the first step
        allowed.
    """

    domain: Domain | None = None
    skin: float = 0.0
    cell_reach: int | None = None
    grid_bounds: tuple[Any, Any] | None = None
    every: int = 1
    check: bool = True
    builds: int = 0
    dangerous: int = 0
    _steps: int = field(default=0, repr=False)
    _counted: bool = field(default=False, repr=False)
    _lists: NeighborList | None = field(default=None, repr=False)
    _reference: NDArray[np.float64] | None = field(default=None, repr=False)
    _capacity: int = field(default=0, repr=False)
    _built_with: int = field(default=0, repr=False)
    _tables: tuple[Any, Any] = field(default=(None, None), repr=False)
    _geometry: tuple[Any, Any] = field(default=(None, None), repr=False)
    _rows: NDArray[np.int64] = field(default_factory=lambda: np.empty(0, dtype=np.int64),
                                     repr=False)

    def __post_init__(self) -> None:
        if self.skin < 0:
            raise ValueError(f"skin must be ≥ 0, got {self.skin}")
        if self.every < 1:
            raise ValueError(f"every must be ≥ 1, got {self.every}")

    def _arrays(self, dim: int) -> tuple[NDArray[np.bool_], NDArray[np.float64]]:
        if self.domain is None:
            return np.zeros(dim, dtype=np.bool_), np.ones(dim)
        return np.asarray(self.domain.periodic, dtype=np.bool_), self.domain.lengths

    def invalidate(self) -> None:
        """Drop the kept lists (the particles were reordered or replaced)."""
        self._lists = None
        self._reference = None

    def get_state(self) -> dict[str, Any]:
        """Where the kept lists were built, for checkpoints.

        A resumed run must reuse the lists an uninterrupted one would have kept: lists
        rebuilt at another point hold the same pairs in another order, and sums over them
        differ in the last bits. The lists are rebuilt from these positions on restore
        (cheaper to store than the lists themselves).
        """
        counts = {"builds": self.builds, "dangerous": self.dangerous, "steps": self._steps,
                  "counted": self._counted}
        if self._lists is None or self._reference is None:
            return {"built": False, **counts}
        return {"built": True, **counts, "reference": self._reference.copy(),
                "radius": self._lists.radius, "capacity": self._built_with}

    def set_state(self, state: dict[str, Any]) -> None:
        """Restore :meth:`get_state`: rebuild the lists exactly as they were built."""
        self.invalidate()
        if state.get("built"):
            self._capacity = int(state["capacity"])
            reference = np.ascontiguousarray(state["reference"], dtype=np.float64)
            self._lists = self.build(reference, float(state["radius"]))
            self._reference = reference
        self.builds = int(state.get("builds", self.builds))
        self.dangerous = int(state.get("dangerous", 0))
        self._steps = int(state.get("steps", 0))
        self._counted = bool(state.get("counted", False))

    def step(self) -> None:
        """A step has been taken (the system calls this after each): the clock of
        ``every``."""
        self._steps += 1
        self._counted = False

    def query(self, position: NDArray[np.float64], radius: float) -> NeighborList:
        """Neighbour lists complete for ``radius`` at ``position`` (n, d)."""
        if not radius > 0:
            raise ValueError(f"search radius must be > 0, got {radius}")
        periodic, box = self._arrays(position.shape[1])
        lists, reference = self._lists, self._reference
        if (lists is not None and reference is not None and lists.radius >= radius
                and reference.shape == position.shape and self.skin > 0):
            moved = _kernels.max_displacement_sq(position, reference, periodic, box)
            safe = np.sqrt(moved) <= 0.5 * (lists.radius - radius)
            considered = self._steps + 1 >= self.every  # this query's step is the every-th
            if not considered or (self.check and safe):
                if not safe and not self._counted:  # once a step, however many queries
                    self.dangerous += 1
                    self._counted = True
                return lists
        self._lists = self.build(position, radius + self.skin)
        self._reference = position.copy()
        self._steps = 0
        return self._lists

    def _grid(self, position: NDArray[np.float64], radius: float,
              periodic: NDArray[np.bool_], box: NDArray[np.float64]
              ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.int64], int]:
        """The cell grid for a build: lower corner, cell size, cells per axis, reach."""
        n, dim = position.shape
        if self.domain is not None:
            lower = np.asarray(self.domain.lower, float).copy()
            extent = box.copy()
        else:
            lower, extent = np.zeros(dim), np.ones(dim)
        if n and not periodic.all():
            # One pass for the bounds of every open axis (column-wise reductions over a
            # strided array cost as much again).
            if self.grid_bounds is not None:
                low, high = (np.asarray(b, dtype=np.float64) for b in self.grid_bounds)
            else:
                low, high = _kernels.bounds(position)
            lower = np.where(periodic, lower, low)
            extent = np.where(periodic, extent, np.maximum(high - low, radius))
        for k in range(dim):
            if periodic[k] and extent[k] < 2 * radius:
                raise ValueError(f"periodic box length {extent[k]:.4g} along axis {k} is less "
                                 f"than twice the search radius {radius:.4g}")
        # Cells of half the radius with a 5^d block test ~40 % fewer candidates than
        # radius-sized cells with a 3^d block; fall back when the box is too small for it.
        reach = self.cell_reach or (2 if np.all(extent / radius >= 10) and dim == 3 else 1)
        cells = np.maximum(1, np.floor(reach * extent / radius)).astype(np.int64)
        # Bound the number of cells by the particle count so sparse systems stay cheap.
        while np.prod(cells) > max(8 * n, 27):
            cells = np.maximum(1, cells // 2)
        cell_size = extent / cells
        return lower, cell_size, cells, int(reach)

    def build(self, position: NDArray[np.float64], radius: float) -> NeighborList:
        """Fresh lists of every pair closer than ``radius``."""
        n, dim = position.shape
        periodic, box = self._arrays(dim)
        # One memory layout for the kernels: a strided view (a fluid's rows inside a larger
        # store) would compile each of them a second time (15 s for ``build_lists``).
        position = np.ascontiguousarray(position)
        if self.domain is not None and periodic.any():
            # The kernels take one nearest-image shift per axis: start from wrapped positions.
            position = position.copy()
            self.domain.wrap(position)
        geometry_key = (radius, n, dim)
        if self.grid_bounds is not None and self._geometry[0] == geometry_key:
            # A fixed grid (SPH's tank) has the same cells build after build.
            lower, cell_size, cells, reach = self._geometry[1]
        else:
            lower, cell_size, cells, reach = self._grid(position, radius, periodic, box)
            self._geometry = (geometry_key, (lower, cell_size, cells, reach))
        cell_of, offsets, order = _kernels.cell_sort(position, lower, cell_size, cells,
                                                     periodic, box)
        # The stencil table depends only on the grid, so it is kept between builds.
        key = (tuple(cells), tuple(periodic), reach, tuple(box))
        if self._tables[0] != key:
            self._tables = (key, _kernels.neighbour_cells(cells, periodic, reach, box))
        table, shifts = self._tables[1]
        width = 2 * reach + 1
        self._built_with = self._capacity
        budget = pair_budget()
        # Rows as long as the longest list of the last build, unless they would not fit.
        fast = (self._capacity > 0 and n * self._capacity <= budget
                and not np.any(periodic & (cells < width)))
        lists, longest = None, -1
        if fast:
            # Positions in cell order, so every candidate cell is a contiguous block. The
            # rows are kept from build to build: a fresh 72 MB for 195,112 SPH particles
            # was first touched by both threads at once, 50 of a build's 120 ms.
            if self._rows.shape[0] < n * self._capacity:
                self._rows = np.empty(n * self._capacity, dtype=np.int64)
            counts, rows = _kernels.build_rows_by_cell(position[order], offsets, order, table,
                                                       shifts, radius, self._capacity,
                                                       self._rows)
            longest = int(counts.max())
            if longest <= self._capacity:
                lists = _kernels.compact_rows(counts, rows, self._capacity)
        starts, indices = lists if lists is not None else _kernels.build_lists(
            position, cell_of, offsets, order, table, periodic, box, radius, budget)
        if starts[-1] > indices.shape[0]:
            raise _crowded(position, starts)
        # Next time, one pass into rows a little longer than the longest list seen.
        if longest < 0:
            longest = int(np.max(np.diff(starts))) if n else 0
        self._capacity = int(1.25 * longest) + 8
        self.builds += 1
        return NeighborList(starts=starts, indices=indices, radius=radius)


def _crowded(position: NDArray[np.float64], starts: NDArray[np.int64]) -> CrowdedError:
    """The error for lists too long to build, naming where the crowd is."""
    counts = np.diff(starts)
    worst = int(np.argmax(counts))
    where = ", ".join(f"{v:.4g}" for v in position[worst])
    return CrowdedError(
        f"{len(position):,} particles would need {int(starts[-1]):,} neighbour pairs "
        f"({8 * int(starts[-1]) / 2**30:.1f} GiB), {int(counts[worst]):,} of them around the "
        f"particle at ({where}): particles have crowded together")
