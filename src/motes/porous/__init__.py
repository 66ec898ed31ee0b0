"""Porous solids that soak up, carry and drip the water of an SPH fluid."""

from motes.porous.body import PorousBody, lattice_faces
from motes.porous.material import MATERIALS, PorousMaterial

__all__ = ["MATERIALS", "PorousBody", "PorousMaterial", "lattice_faces"]
