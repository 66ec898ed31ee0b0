"""Porous solids that soak up, carry and drip the water of an SPH fluid: lattice bodies,
and sheets (porous cloth)."""

from motes.porous.body import PorousBody
from motes.porous.faces import lattice_faces
from motes.porous.material import MATERIALS, PorousMaterial
from motes.porous.model import PorousModel
from motes.porous.sheet import PorousSheet, edge_table
from motes.porous.sheet_model import PorousSheetModel

__all__ = ["MATERIALS", "PorousBody", "PorousMaterial", "PorousModel", "PorousSheet",
           "PorousSheetModel", "edge_table", "lattice_faces"]
