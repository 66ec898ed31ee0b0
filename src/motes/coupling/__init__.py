"""Couplings between world models: solids seen by a fluid, the fluid's pressure on rigid
bodies, porous bodies wetted by it, porous bodies that are rigid bodies or soft ones, and cloth
(pushed by the water, and porous)."""

from motes.coupling.boundary import SolidBoundary
from motes.coupling.cloth_fluid import ClothFluid
from motes.coupling.cloth_wetting import ClothWetting
from motes.coupling.rigid import RigidFluid
from motes.coupling.soaking import Soaking
from motes.coupling.squeezing import Squeezing
from motes.coupling.wet_cloth import WetCloth, WetSheet
from motes.coupling.wetting import Wetting

__all__ = ["ClothFluid", "ClothWetting", "RigidFluid", "Soaking", "SolidBoundary", "Squeezing",
           "WetCloth", "WetSheet", "Wetting"]
