"""Particles: struct-of-arrays storage with a phase-space state block and stable ids."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, DTypeLike, NDArray

from motes.state._kernels import compact_each_in_place, compact_rows

__all__ = ["FieldSpec", "Particles"]


@dataclass(frozen=True, kw_only=True)
class FieldSpec:
    """A named per-particle field.

    Attributes
    ----------
    shape : tuple of int
        Per-particle shape (``()`` for a scalar, ``(3,)`` for a colour).
    dtype : numpy dtype
    default : float
        Value given to new particles that do not specify the field.
    """

    shape: tuple[int, ...] = ()
    dtype: DTypeLike = np.float64
    default: float = 0.0


class Particles:
    """Per-particle arrays of a growing capacity with a live count ``n``.

    Positions and velocities of the live particles are one contiguous state block
    ``[x_0 … x_{n-1}, v_0 … v_{n-1}]`` of length ``2·n·d`` (Witkin & Baraff's phase-space
    vector); :attr:`position` and :attr:`velocity` are ``(n, d)`` views into it, so the
    ODE layer gets and sets state without copies. Views stay valid until the particle
    count changes (:meth:`add`, :meth:`remove`).

    Parameters
    ----------
    dim : int
        Spatial dimension, 2 or 3.
    capacity : int
        Initial capacity; it doubles whenever more particles are added.
    fields : dict of str to FieldSpec, optional
        Extra per-particle fields (``age``, ``color``, ...).
    """

    def __init__(
        self, dim: int, capacity: int = 16, fields: dict[str, FieldSpec] | None = None
    ) -> None:
        if dim not in (2, 3):
            raise ValueError(f"dim must be 2 or 3, got {dim}")
        self.dim = dim
        self.n = 0
        self._next_id = 0
        self._specs: dict[str, FieldSpec] = dict(fields or {})
        self._allocate(max(int(capacity), 1))

    # -- storage -----------------------------------------------------------------------

    def _allocate(self, capacity: int) -> None:
        self.capacity = capacity
        self._block = np.zeros(2 * capacity * self.dim)
        self._mass = np.ones(capacity)
        self._id = np.zeros(capacity, dtype=np.int64)
        self._fields = {
            name: np.full((capacity, *spec.shape), spec.default, dtype=spec.dtype)
            for name, spec in self._specs.items()
        }
        self._refresh_views()

    def _refresh_views(self) -> None:
        size = self.n * self.dim
        self.position: NDArray[np.float64] = self._block[:size].reshape(self.n, self.dim)
        self.velocity: NDArray[np.float64] = self._block[size : 2 * size].reshape(
            self.n, self.dim
        )

    def _grow(self, needed: int) -> None:
        capacity = self.capacity
        while capacity < needed:
            capacity *= 2
        if capacity == self.capacity:
            return
        position, velocity = self.position.copy(), self.velocity.copy()
        mass, ids = self.mass.copy(), self.id.copy()
        fields = {name: values[: self.n].copy() for name, values in self._fields.items()}
        self._allocate(capacity)
        self._write_live(position, velocity)
        self._mass[: self.n] = mass
        self._id[: self.n] = ids
        for name, values in fields.items():
            self._fields[name][: self.n] = values

    def _write_live(self, position: NDArray[np.float64], velocity: NDArray[np.float64]) -> None:
        self._refresh_views()
        self.position[:] = position
        self.velocity[:] = velocity

    # -- public views --------------------------------------------------------------------

    @property
    def mass(self) -> NDArray[np.float64]:
        """Masses, shape (n,), kg."""
        return self._mass[: self.n]

    @property
    def id(self) -> NDArray[np.int64]:
        """Stable ids, shape (n,); never reused."""
        return self._id[: self.n]

    @property
    def field_names(self) -> tuple[str, ...]:
        """Names of the extra per-particle fields."""
        return tuple(self._specs)

    def field(self, name: str) -> NDArray[Any]:
        """The live part of a named field, shape (n, *spec.shape)."""
        try:
            return self._fields[name][: self.n]
        except KeyError:
            raise KeyError(f"no particle field {name!r}; have {self.field_names}") from None

    def add_field(self, name: str, spec: FieldSpec | None = None) -> None:
        """Add a per-particle field, filled with its default for existing particles."""
        if name in self._specs or name in ("position", "velocity", "mass", "id"):
            raise ValueError(f"particle field {name!r} exists already")
        spec = spec or FieldSpec()
        self._specs[name] = spec
        self._fields[name] = np.full((self.capacity, *spec.shape), spec.default, spec.dtype)

    def arrays(self) -> dict[str, NDArray[Any]]:
        """The live arrays by name, views: ``position``, ``velocity``, ``mass``, ``id``, then
        every field (what a frame of a run stores)."""
        arrays: dict[str, NDArray[Any]] = {"position": self.position, "velocity": self.velocity,
                                           "mass": self.mass, "id": self.id}
        arrays.update({name: self.field(name) for name in self.field_names})
        return arrays

    def state(self) -> NDArray[np.float64]:
        """The phase-space block ``[positions, velocities]``, shape (2·n·d,); a view."""
        return self._block[: 2 * self.n * self.dim]

    def holds_state(self, y: NDArray[np.float64]) -> bool:
        """Whether ``y`` is the phase-space block itself (a view of it, as :meth:`state`
        returns) rather than a copy."""
        target = self.state()
        return bool(y.shape == target.shape and y.strides == target.strides
                    and y.__array_interface__["data"][0] == target.__array_interface__["data"][0])

    def set_state(self, y: NDArray[np.float64]) -> None:
        """Copy a state vector of shape (2·n·d,) into the block (nothing to copy where
        ``y`` is the block)."""
        if not self.holds_state(y):
            self.state()[:] = y

    # -- birth and death -----------------------------------------------------------------

    def add(
        self,
        position: ArrayLike,
        velocity: ArrayLike | None = None,
        mass: ArrayLike = 1.0,
        **fields: ArrayLike,
    ) -> NDArray[np.int64]:
        """Append particles and return their new ids.

        Parameters
        ----------
        position : array_like, shape (k, d)
        velocity : array_like, shape (k, d), optional
            Zero when omitted.
        mass : array_like, shape (k,) or scalar
            Must be positive.
        **fields : array_like
            Values of named fields, broadcast to (k, *shape).

        Returns
        -------
        ids : ndarray of int64, shape (k,)
        """
        new_position = np.atleast_2d(np.asarray(position, dtype=np.float64))
        k = new_position.shape[0]
        if new_position.shape != (k, self.dim):
            raise ValueError(f"position must have shape (k, {self.dim}), got {new_position.shape}")
        new_velocity = (
            np.zeros_like(new_position)
            if velocity is None
            else np.broadcast_to(np.asarray(velocity, dtype=np.float64), (k, self.dim))
        )
        new_mass = np.broadcast_to(np.asarray(mass, dtype=np.float64), (k,))
        if np.any(~(new_mass > 0)):
            raise ValueError("particle masses must be positive")
        unknown = set(fields) - set(self._specs)
        if unknown:
            raise KeyError(f"unknown particle fields {sorted(unknown)}; have {self.field_names}")
        old_position, old_velocity = self.position.copy(), self.velocity.copy()
        self._grow(self.n + k)
        start = self.n
        self.n += k
        # The velocity half of the block starts at n·d, so it moves when n changes.
        self._write_live(
            np.concatenate([old_position, new_position]),
            np.concatenate([old_velocity, new_velocity]),
        )
        self._mass[start : self.n] = new_mass
        ids = np.arange(self._next_id, self._next_id + k, dtype=np.int64)
        self._next_id += k
        self._id[start : self.n] = ids
        for name, spec in self._specs.items():
            column = self._fields[name]
            column[start : self.n] = (
                np.broadcast_to(np.asarray(fields[name]), (k, *spec.shape))
                if name in fields
                else spec.default
            )
        return ids

    def reorder(self, order: NDArray[np.int64]) -> None:
        """Put the particles in the order ``order`` (a permutation of ``range(n)``).

        Ids go with their particles; only storage order changes, e.g. to keep neighbours
        near each other in memory (see :class:`motes.particles.projections.SpatialSort`).
        """
        order = np.asarray(order, dtype=np.int64)
        if order.shape != (self.n,):
            raise ValueError(f"order must have shape ({self.n},), got {order.shape}")
        position, velocity = self.position[order], self.velocity[order]
        self._write_live(position, velocity)
        self._mass[: self.n] = self._mass[: self.n][order]
        self._id[: self.n] = self._id[: self.n][order]
        for values in self._fields.values():
            values[: self.n] = values[: self.n][order]

    def remove(self, dead: NDArray[np.bool_]) -> int:
        """Remove the particles where ``dead`` is True, keeping the survivors' order.

        Parameters
        ----------
        dead : ndarray of bool, shape (n,)

        Returns
        -------
        int
            How many were removed.
        """
        dead = np.asarray(dead, dtype=bool)
        if dead.shape != (self.n,):
            raise ValueError(f"mask must have shape ({self.n},), got {dead.shape}")
        alive = ~dead
        removed = int(dead.sum())
        if removed == 0:
            return 0
        # In place, one pass per array (a fire loses ~2 % of 10⁶ particles a step: copying
        # every survivor out and back cost five times as long).
        n, dim = self.n, self.dim
        size, kept = n * dim, (n - removed) * dim
        compact_rows(self._block[:size].reshape(n, dim), alive,
                     self._block[:kept].reshape(n - removed, dim))
        compact_rows(self._block[size : 2 * size].reshape(n, dim), alive,
                     self._block[kept : 2 * kept].reshape(n - removed, dim))
        # The other arrays are independent: the float64 ones are shared among the threads
        # (10⁶ fire particles: 38 → ~20 ms a step), the rest compacted one by one.
        rows = [values[:n].reshape(n, -1) for values in (self._mass, self._id,
                                                         *self._fields.values())]
        floats = [r for r in rows if r.dtype == np.float64]
        if floats:
            from numba.typed import List
            compact_each_in_place(List(floats), alive)
        for r in rows:
            if r.dtype != np.float64:
                compact_rows(r, alive, r)
        self.n -= removed
        self._refresh_views()
        return removed

    def snapshot(self) -> dict[str, NDArray[np.generic]]:
        """Copies of every live array plus the id counter, for checkpoints."""
        data: dict[str, NDArray[np.generic]] = {
            "position": self.position.copy(), "velocity": self.velocity.copy(),
            "mass": self.mass.copy(), "id": self.id.copy(),
            "next_id": np.array(self._next_id, dtype=np.int64),
        }
        for name in self._specs:
            data[f"field/{name}"] = self.field(name).copy()
        return data

    def restore(self, data: dict[str, NDArray[np.generic]]) -> None:
        """Replace every particle by those of a :meth:`snapshot` (same fields)."""
        position = np.asarray(data["position"], dtype=np.float64)
        n = position.shape[0]
        self.n = 0
        self._grow(n)
        self.n = n
        self._write_live(position, np.asarray(data["velocity"], dtype=np.float64))
        self._mass[:n] = data["mass"]
        self._id[:n] = data["id"]
        self._next_id = int(np.asarray(data["next_id"]))
        for name in self._specs:
            self._fields[name][:n] = data[f"field/{name}"]

    @property
    def next_id(self) -> int:
        """The id the next particle will get."""
        return self._next_id

    def __len__(self) -> int:
        return self.n

    def __repr__(self) -> str:
        return f"Particles(n={self.n}, dim={self.dim}, capacity={self.capacity})"
