"""Porous materials: porosity, permeability, capillary suction and their presets.

Water in a porous solid moves by Darcy's law with a capillary suction that depends on the
saturation S (Richards' equation; Bear, *Dynamics of Fluids in Porous Media*, 1972). The
suction scale comes from the Leverett J-function scaling (Leverett, "Capillary behavior in
porous solids", Trans. AIME 142, 1941): ``p_e = γ cos θ √(φ / K)`` — finer pores have a
lower permeability and pull harder, so a capillary rise is slower but climbs higher.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

__all__ = ["MATERIALS", "PorousMaterial"]


@dataclass(frozen=True, kw_only=True)
class PorousMaterial:
    """One porous solid's water-transport parameters.

    Parameters
    ----------
    porosity : float
        φ, pore volume over total volume, in (0, 1).
    permeability : float
        Intrinsic permeability K, m².
    water_viscosity : float
        Dynamic viscosity μ of the water, Pa·s.
    water_density : float
        ρ_w, kg/m³.
    surface_tension : float
        γ of water against air, N/m.
    contact_angle : float
        θ of water on the solid, degrees (< 90: wetting).
    suction : float or None
        The capillary entry suction ``p_e``, Pa; None takes Leverett's ``γ cos θ √(φ/K)``.
    relative_permeability_exponent : float
        n of ``k_r(S) = Sⁿ`` (3: Irmay's cube law, a common simple choice).
    absorption_rate : float
        Chance per second, at S = 0, that a fluid particle touching the surface is drawn
        in; it falls as ``1 − S`` (absorption in proportion to the free pore space).
    solid_density : float
        Density of the dry solid as a whole (skeleton mass over total volume), kg/m³.
    dry_color, wet_darkening : tuple of float, float
        Albedo of the dry solid and the fraction it darkens by when saturated.
    """

    porosity: float
    permeability: float
    water_viscosity: float = 1.0e-3
    water_density: float = 1000.0
    surface_tension: float = 0.072
    contact_angle: float = 0.0
    suction: float | None = None
    relative_permeability_exponent: float = 3.0
    absorption_rate: float = 20.0
    solid_density: float = 30.0
    dry_color: tuple[float, float, float] = (0.85, 0.75, 0.35)
    wet_darkening: float = 0.55

    def __post_init__(self) -> None:
        checks = {"porosity": 0 < self.porosity < 1, "permeability": self.permeability > 0,
                  "water_viscosity": self.water_viscosity > 0,
                  "water_density": self.water_density > 0,
                  "surface_tension": self.surface_tension >= 0,
                  "contact_angle": 0 <= self.contact_angle <= 180,
                  "relative_permeability_exponent": self.relative_permeability_exponent >= 1,
                  "absorption_rate": self.absorption_rate >= 0,
                  "solid_density": self.solid_density >= 0,
                  "wet_darkening": 0 <= self.wet_darkening < 1}
        if self.suction is not None:
            checks["suction"] = self.suction >= 0
        bad = [name for name, ok in checks.items() if not ok]
        if bad:
            raise ValueError(f"porous material: {', '.join(bad)} out of range "
                             f"({', '.join(f'{b}={getattr(self, b)}' for b in bad)})")

    @property
    def entry_suction(self) -> float:
        """``p_e`` in Pa: given, or Leverett's ``γ cos θ √(φ / K)`` (0 for θ ≥ 90°)."""
        if self.suction is not None:
            return self.suction
        wetting = max(math.cos(math.radians(self.contact_angle)), 0.0)
        return self.surface_tension * wetting * math.sqrt(self.porosity / self.permeability)

    def capillary_pressure(self, saturation: NDArray[np.float64]) -> NDArray[np.float64]:
        """``p_c(S) = −p_e (1 − S)``, Pa: full suction when dry, none when saturated.

        The linear retention curve keeps the suction finite at S = 0 (Brooks–Corey's
        ``S^(−1/λ)`` diverges there and would need a residual saturation).
        """
        return -self.entry_suction * (1.0 - np.clip(saturation, 0.0, 1.0))

    def rise_height(self) -> float:
        """Equilibrium height of a capillary rise above a free water table, m.

        With ``p_c = −p_e (1 − S)`` the potential ``p_c + ρ_w g z`` is level when S falls
        linearly from 1 at the table to 0 at ``z = p_e / (ρ_w g)`` (Jurin's height for
        a bundle of tubes whose entry suction is ``p_e``).
        """
        return self.entry_suction / (self.water_density * 9.81)

    def with_(self, **changes: float | tuple[float, float, float] | None) -> PorousMaterial:
        """A copy with some parameters changed (scene overrides of a preset)."""
        return replace(self, **changes)  # type: ignore[arg-type]


MATERIALS: dict[str, PorousMaterial] = {
    # Open-cell foam: very porous and permeable, light; permeability and suction scaled
    # for animation (a kitchen sponge wicks centimetres in seconds).
    "sponge": PorousMaterial(porosity=0.9, permeability=2.0e-9, absorption_rate=200.0,
                             solid_density=30.0, dry_color=(0.95, 0.8, 0.25),
                             wet_darkening=0.65),
    # Woven fibres: thin pores, strong wicking.
    "cloth": PorousMaterial(porosity=0.6, permeability=5.0e-10, absorption_rate=30.0,
                            solid_density=300.0, dry_color=(0.8, 0.25, 0.22),
                            wet_darkening=0.7),
    # Sand: φ 0.35–0.45, K ≈ 1e-11 m² (medium sand), heavy grains.
    "sand": PorousMaterial(porosity=0.4, permeability=1.0e-11, absorption_rate=15.0,
                           solid_density=1600.0, dry_color=(0.85, 0.72, 0.5),
                           wet_darkening=0.45),
    # Fired brick: φ 0.2–0.4, K ≈ 1e-14 m² — soaks slowly.
    "brick": PorousMaterial(porosity=0.3, permeability=1.0e-14, absorption_rate=5.0,
                            solid_density=1800.0, dry_color=(0.7, 0.3, 0.2),
                            wet_darkening=0.4),
}
"""Material presets by name; change any parameter with :meth:`PorousMaterial.with_`."""
