"""Crystal lattices from a reduced density and a cell count (LAMMPS ``lattice`` conventions)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

__all__ = ["BASES", "lattice"]

BASES: dict[str, tuple[int, NDArray[np.float64], NDArray[np.float64]]] = {
    # name: (dimension, basis atoms in units of the cell, cell edge ratios)
    "sc": (3, np.array([[0.0, 0.0, 0.0]]), np.array([1.0, 1.0, 1.0])),
    "bcc": (3, np.array([[0.0, 0.0, 0.0], [0.5, 0.5, 0.5]]), np.array([1.0, 1.0, 1.0])),
    "fcc": (3, np.array([[0.0, 0.0, 0.0], [0.5, 0.5, 0.0], [0.5, 0.0, 0.5], [0.0, 0.5, 0.5]]),
            np.array([1.0, 1.0, 1.0])),
    "hex": (2, np.array([[0.0, 0.0], [0.5, 0.5]]), np.array([1.0, np.sqrt(3.0)])),
    "sq": (2, np.array([[0.0, 0.0]]), np.array([1.0, 1.0])),
}
"""Unit cells; ``hex`` is LAMMPS' 2-D hexagonal lattice (a × a√3 cell, 2 atoms)."""


def lattice(kind: str, density: float,
            cells: int | Sequence[int]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Atom positions of a lattice and its box.

    As LAMMPS does for ``lattice <kind> <density>`` in reduced units, the lattice constant
    ``a`` is chosen so that the number density is ``density``: ``a^d · ratios = atoms per
    cell / density``.

    Parameters
    ----------
    kind : {"sc", "bcc", "fcc", "hex", "sq"}
    density : float
        Reduced number density ρ* (atoms per σ^d).
    cells : int or sequence of int
        Unit cells along each axis.

    Returns
    -------
    position : ndarray, shape (atoms per cell × Π cells, d)
        In the box ``[0, upper)``, ordered cell by cell (x slowest), basis atom fastest.
    upper : ndarray, shape (d,)
        Upper box corner (the lower corner is the origin).
    """
    if kind not in BASES:
        raise ValueError(f"unknown lattice {kind!r}; choose one of {', '.join(BASES)}")
    if not density > 0:
        raise ValueError(f"density must be > 0, got {density}")
    dim, basis, ratios = BASES[kind]
    counts = np.broadcast_to(np.asarray(cells, dtype=np.int64), (dim,))
    if np.any(counts < 1):
        raise ValueError(f"cells must be ≥ 1, got {cells}")
    a = (basis.shape[0] / (density * np.prod(ratios))) ** (1.0 / dim)
    edge = a * ratios
    grid = np.stack(np.meshgrid(*[np.arange(c) for c in counts], indexing="ij"), axis=-1)
    origins = grid.reshape(-1, dim)
    position = ((origins[:, None, :] + basis[None, :, :]) * edge).reshape(-1, dim)
    return position, counts * edge
