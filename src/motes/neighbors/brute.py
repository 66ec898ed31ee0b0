"""Brute-force neighbour search: the test oracle for the cell list."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from motes.neighbors.grid import Domain

__all__ = ["brute_force_pairs"]


def brute_force_pairs(position: NDArray[np.float64], radius: float,
                      domain: Domain | None = None) -> set[tuple[int, int]]:
    """Every unordered pair ``i < j`` closer than ``radius`` (minimum image if periodic)."""
    n = position.shape[0]
    d = position[:, None, :] - position[None, :, :]
    if domain is not None:
        d = domain.displacement(position[:, None, :], position[None, :, :])
    distance_sq = np.einsum("ijk,ijk->ij", d, d)
    i, j = np.nonzero(np.triu(distance_sq < radius * radius, k=1))
    return {(int(a), int(b)) for a, b in zip(i, j, strict=True)} if n else set()
