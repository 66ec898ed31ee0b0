"""Cloth and ropes: spring networks from geometry (grids with structural, shear and bend
springs; chains), integrated implicitly by :mod:`motes.ode.implicit`; points carried
by a sheet's nodes (what a fluid sees of it)."""

from motes.cloth.samples import SheetSamples, grid_samples
from motes.cloth.springs import ClothGrid, chain_pairs, cloth_grid, mesh_springs

__all__ = ["ClothGrid", "SheetSamples", "chain_pairs", "cloth_grid", "grid_samples",
           "mesh_springs"]
