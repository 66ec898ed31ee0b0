"""Porous cloth: a cloth's nodes carry the water of a porous sheet, and grow heavy with it.

A world coupling joining each sheet of a :class:`~motes.porous.PorousSheetModel` to a run
of nodes of the cloth's :class:`~motes.particles.ParticleModel` (its particles ``first …
first + n − 1``):

1. **The sheet is where the cloth is** (publish, before every step): the sheet's nodes
   are placed at the cloth's nodes, moving with them, so gravity's pull along the sheet
   follows the cloth as it hangs, swings and drapes.
2. **Mass and momentum follow the water** (exchange, after both stepped): each node
   weighs ``m_i = m_dry,i + w_i + b_i`` with its water and the drop hanging from it, so
   a wet towel hangs lower and swings slower. Water that moved along the sheet brought
   its donor's momentum (water absorbed from a fluid brings its own, a drop that falls
   takes its node's: :class:`motes.coupling.ClothWetting`), so a node's velocity
   becomes ``v_i' = (m_i v_i + Δp_i) / m_i'`` and the cloth's momentum changes by what
   its water brought and took (to round-off; the water tables' supply arrives with its
   node's velocity, and a pinned node keeps its own: its rail takes the rest).
3. **Wet cloth looks and feels wet**: the nodes' colour darkens as ``c_dry (1 − a S)``
   (a water film lowers diffuse reflectance), and with a ``wet_stiffness`` factor f < 1
   each spring weakens to ``k (1 − (1 − f) S̄)`` with the mean saturation S̄ of its ends.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motes.forces.springs import DampedSprings
from motes.particles.model import ParticleModel
from motes.porous.sheet import PorousSheet
from motes.porous.sheet_model import PorousSheetModel
from motes.world.coupling import Coupling

__all__ = ["WetCloth", "WetSheet"]


@dataclass(frozen=True, kw_only=True)
class WetSheet:
    """One cloth's nodes and springs, and how its sheet's water shows.

    Parameters
    ----------
    first : int
        Index of the cloth's first node among the particles (its nodes are consecutive).
    dry_mass : ndarray, shape (n,)
        Each node's mass without water, kg.
    dry_color : ndarray, shape (n, 3)
        Each node's colour when dry.
    darkening : float
        a, the fraction a saturated node darkens by, in [0, 1).
    springs : sequence of DampedSprings
        The cloth's springs (particle indices), weakened by ``wet_stiffness``.
    wet_stiffness : float
        f, the springs' stiffness when saturated over their dry stiffness, in (0, 1].
    """

    first: int
    dry_mass: NDArray[np.float64]
    dry_color: NDArray[np.float64]
    darkening: float = 0.6
    springs: Sequence[DampedSprings] = ()
    wet_stiffness: float = 1.0

    def __post_init__(self) -> None:
        if not 0 < self.wet_stiffness <= 1:
            raise ValueError(f"wet_stiffness must lie in (0, 1], got {self.wet_stiffness}")
        if not 0 <= self.darkening < 1:
            raise ValueError(f"darkening must lie in [0, 1), got {self.darkening}")


@dataclass(kw_only=True, eq=False)
class WetCloth(Coupling):
    """Couples porous sheets' water to the cloth nodes that carry it.

    Parameters
    ----------
    cloth : ParticleModel
        The model whose particles include the cloth's nodes.
    water : PorousSheetModel
        The sheets, in the order of ``sheets``.
    sheets : sequence of WetSheet
    """

    cloth: ParticleModel
    water: PorousSheetModel
    sheets: Sequence[WetSheet]
    name: str = "wet-cloth"
    _dry_stiffness: list[list[NDArray[np.float64]]] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if len(self.sheets) != len(self.water.sheets):
            raise ValueError(f"{len(self.sheets)} cloths for {len(self.water.sheets)} "
                             "porous sheets")
        count = self.cloth.particles.n
        for wet, sheet in zip(self.sheets, self.water.sheets, strict=True):
            if wet.first < 0 or wet.first + sheet.n > count or wet.dry_mass.shape != (
                    sheet.n,):
                raise ValueError(f"a porous sheet of {sheet.n} nodes from particle "
                                 f"{wet.first} does not fit {count} particles")
        self._dry_stiffness = [[s.stiffness_now.copy() for s in wet.springs]
                               for wet in self.sheets]
        self.publish(0.0)
        self._show_water()

    def _pairs(self) -> Sequence[tuple[WetSheet, PorousSheet, slice]]:
        return [(wet, sheet, slice(wet.first, wet.first + sheet.n))
                for wet, sheet in zip(self.sheets, self.water.sheets, strict=True)]

    def publish(self, t: float) -> None:
        particles = self.cloth.particles
        for _, sheet, nodes in self._pairs():
            sheet.place(particles.position[nodes], particles.velocity[nodes])

    def exchange(self, t: float, dt: float) -> bool:
        particles = self.cloth.particles
        pinned = self.cloth.system.pinned
        for wet, sheet, nodes in self._pairs():
            mass = wet.dry_mass + sheet.water + sheet.drip
            momentum = particles.mass[nodes, None] * particles.velocity[nodes]
            momentum += sheet.take_momentum()
            velocity = momentum / mass[:, None]
            if pinned is not None:  # a pin holds its node: the momentum goes to the rail
                held = pinned[nodes]
                velocity[held] = particles.velocity[nodes][held]
            particles.velocity[nodes] = velocity
        self._show_water()  # the masses, dry plus water, with the velocities they go with
        return True

    def _show_water(self) -> None:
        """Node masses, colours and spring stiffness from the water the sheets hold."""
        particles = self.cloth.particles
        colors = particles.field("color") if "color" in particles.field_names else None
        for k, (wet, sheet, nodes) in enumerate(self._pairs()):
            particles.mass[nodes] = wet.dry_mass + sheet.water + sheet.drip
            saturation = sheet.saturation
            if colors is not None:
                colors[nodes] = wet.dry_color * (1.0 - wet.darkening * saturation)[:, None]
            if wet.wet_stiffness == 1.0:
                continue
            node_saturation = np.zeros(particles.n)
            node_saturation[nodes] = saturation
            for springs, dry in zip(wet.springs, self._dry_stiffness[k], strict=True):
                ends = node_saturation[springs.index_pairs].mean(axis=1)
                springs.set_stiffness(dry * (1.0 - (1.0 - wet.wet_stiffness) * ends))

    def books(self) -> dict[str, float]:
        """The water books (kg) and the cloths' mass, dry plus water (kg)."""
        particles = self.cloth.particles
        held = self.water.water()
        cloth = sum(float(particles.mass[nodes].sum()) for _, _, nodes in self._pairs())
        return {**held, "total_water": held["absorbed_water"] + held["dripping_water"],
                "cloth_mass": cloth}

    def state_dict(self) -> dict[str, Any]:
        return {}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        # Models are restored first: colours and stiffness follow their water again.
        self._show_water()
