"""Couplings between world models: solids seen by a fluid, the fluid's pressure on rigid
bodies, porous bodies wetted by it, porous bodies that are rigid bodies, and porous
cloth."""

from motes.coupling.boundary import SolidBoundary
from motes.coupling.rigid import RigidFluid
from motes.coupling.soaking import Soaking
from motes.coupling.wet_cloth import WetCloth, WetSheet
from motes.coupling.wetting import Wetting

__all__ = ["RigidFluid", "Soaking", "SolidBoundary", "WetCloth", "WetSheet", "Wetting"]
