"""Couplings between world models: solids seen by a fluid, porous bodies wetted by it."""

from motes.coupling.boundary import SolidBoundary
from motes.coupling.wetting import Wetting

__all__ = ["SolidBoundary", "Wetting"]
