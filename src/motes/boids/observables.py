"""Order parameters of a flock: polarisation, nearest-neighbour distance, clusters."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from motes.neighbors.grid import Domain

__all__ = ["cluster_count", "nearest_neighbor_distance", "polarization"]


def polarization(velocity: NDArray[np.float64]) -> float:
    """Vicsek's order parameter ``|Σ v_i| / Σ |v_i|`` in [0, 1] (``|Σ v_i|/(N v)`` at speed v).

    1 when every particle flies the same way; about ``√π / (2√N)`` for random 2-D headings.
    """
    speeds = np.sqrt(np.einsum("ij,ij->i", velocity, velocity))
    total = float(speeds.sum())
    return float(np.linalg.norm(velocity.sum(axis=0)) / total) if total > 0 else 0.0


def _tree(position: NDArray[np.float64], domain: Domain | None) -> cKDTree:
    if domain is None or not any(domain.periodic):
        return cKDTree(position)
    # cKDTree's periodic boxes need coordinates in [0, L) along periodic axes; an open axis
    # has box size 0, which cKDTree reads as "not periodic".
    lengths = np.where(domain.periodic, domain.lengths, 0.0)
    return cKDTree(_wrapped(position, domain), boxsize=lengths)


def nearest_neighbor_distance(position: NDArray[np.float64], domain: Domain | None = None
                              ) -> float:
    """Mean distance from each particle to its nearest other particle (minimum image)."""
    if position.shape[0] < 2:
        return float("nan")
    distance, _ = _tree(position, domain).query(_wrapped(position, domain), k=2)
    return float(np.mean(distance[:, 1]))


def cluster_count(position: NDArray[np.float64], radius: float,
                  domain: Domain | None = None) -> int:
    """Connected groups when particles closer than ``radius`` are linked (minimum image)."""
    n = position.shape[0]
    if n == 0:
        return 0
    pairs = _tree(position, domain).query_pairs(radius, output_type="ndarray")
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    count, _ = connected_components(graph, directed=False)
    return int(count)


def _wrapped(position: NDArray[np.float64], domain: Domain | None) -> NDArray[np.float64]:
    if domain is None or not any(domain.periodic):
        return position
    lengths = domain.lengths
    shifted = position - np.asarray(domain.lower, float)
    # np.mod of a tiny negative number can round up to L itself, outside [0, L).
    wrapped = np.minimum(np.mod(shifted, lengths), np.nextafter(lengths, 0.0))
    return np.where(domain.periodic, wrapped, shifted)
