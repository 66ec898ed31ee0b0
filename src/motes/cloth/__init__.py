"""Cloth and ropes: spring networks from geometry (grids with structural, shear and bend
springs; chains), integrated implicitly by :mod:`motes.ode.implicit`."""

from motes.cloth.springs import ClothGrid, chain_pairs, cloth_grid, mesh_springs

__all__ = ["ClothGrid", "chain_pairs", "cloth_grid", "mesh_springs"]
