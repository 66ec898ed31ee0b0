"""Neighbour search shared by every spatial force, boids and SPH."""

from motes.neighbors.brute import brute_force_pairs
from motes.neighbors.cells import CellGrid
from motes.neighbors.grid import Domain, NeighborList, NeighborSearch

__all__ = ["CellGrid", "Domain", "NeighborList", "NeighborSearch", "brute_force_pairs"]
