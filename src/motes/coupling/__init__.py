"""Couplings between world models: solids seen by a fluid, the fluid's pressure on rigid
bodies, porous bodies wetted by it."""

from motes.coupling.boundary import SolidBoundary
from motes.coupling.rigid import RigidFluid
from motes.coupling.wetting import Wetting

__all__ = ["RigidFluid", "SolidBoundary", "Wetting"]
