"""Porous solids that soak up, carry and drip the water of an SPH fluid."""

from motes.porous.body import PorousBody, lattice_faces
from motes.porous.material import MATERIALS, PorousMaterial
from motes.porous.model import PorousModel

__all__ = ["MATERIALS", "PorousBody", "PorousMaterial", "PorousModel", "lattice_faces"]
