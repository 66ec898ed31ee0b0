"""Porous cloth in an SPH fluid: water soaks in where it touches, by Darcy's law, and
drips from the cloth's lowest saturated points.

A world coupling, in its exchange phase (after the fluid, the cloth and the sheets'
transport stepped to t), for each porous cloth:

1. **Infiltration by Darcy's law.** A fluid particle within ``reach`` of one of the
   cloth's samples touches the node that carries most of that sample. Through a node's
   wetted area ``a_i = min(2 A_i, N_i d²)`` (N_i touching particles of spacing d, on
   either face) water enters across half the cloth's thickness h at the Darcy rate

   ``q_i = ρ_w (K/μ) (p_e (1 − S_i) + p̄_i) a_i / (h/2)``,  kg/s,

   driven by the capillary suction of the unsaturated pores and by the mean pressure
   ``p̄_i ≥ 0`` of the touching fluid (Darcy 1856; Bear 1972, §5) — so a cloth held
   under deep water soaks faster than one touched by a film, and a saturated one takes
   none. What a node is owed, ``q_i Δt`` accumulated (never more than its touching
   particles hold), is paid in whole particles, nearest first: each particle's mass and
   momentum go to the node's patch — itself and its edge neighbours — in proportion to
   their free pores as far as those go, the rest staying on the node as a film (a fluid
   particle may outweigh a node's pores; the wet cloth coupling gives the nodes the
   momentum), and the particle is removed.
2. **Dripping.** A node whose drop (:attr:`PorousSheet.drip`) holds one particle's mass
   lets a particle go one spacing below it, with the node's velocity, taking that
   momentum from the node — unless fluid, a wall, a solid or cloth is already there (a
   node under water or resting on something does not drip: its drop returns to the
   pores).

Water — free (fluid particles) and held (pores and drops) — is conserved exactly.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from motes.cloth.samples import SheetSamples
from motes.particles.model import ParticleModel
from motes.porous.sheet import PorousSheet
from motes.porous.sheet_model import PorousSheetModel
from motes.sph.model import FluidModel
from motes.world.coupling import Coupling

__all__ = ["ClothWetting"]


@dataclass(kw_only=True, eq=False)
class ClothWetting(Coupling):
    """Water into and out of porous cloths.

    Parameters
    ----------
    fluid : FluidModel
    cloth : ParticleModel
        The model whose particles include the cloths' nodes.
    water : PorousSheetModel
        The cloths' sheets, in the order of ``sheets``.
    sheets : sequence of (SheetSamples, int)
        Each cloth's samples (node indices among the cloth model's particles) and the
        index of its first node there.
    reach : float or None
        Touching distance from a sample, m; None: the fluid's spacing.
    """

    fluid: FluidModel
    cloth: ParticleModel
    water: PorousSheetModel
    sheets: Sequence[tuple[SheetSamples, int]]
    reach: float | None = None
    name: str = "cloth-wetting"
    absorbed: int = field(init=False, default=0)
    dripped: int = field(init=False, default=0)
    _owed: list[NDArray[np.float64]] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if len(self.sheets) != len(self.water.sheets):
            raise ValueError(f"{len(self.sheets)} cloths for {len(self.water.sheets)} "
                             "porous sheets")
        self._owed = [np.zeros(sheet.n) for sheet in self.water.sheets]
        # The node carrying most of each sample, as a row of its sheet.
        self._carrier = [samples.nodes[np.arange(len(samples)),
                                       np.argmax(samples.weights, axis=1)] - first
                         for samples, first in self.sheets]

    @property
    def spacing(self) -> float:
        return float(self.fluid.fluid.spacing)

    def exchange(self, t: float, dt: float) -> bool:
        if dt <= 0:
            return False
        changed = False
        for k, sheet in enumerate(self.water.sheets):
            changed = self._absorb(k, sheet, dt) or changed
            changed = self._drip(sheet) or changed
        return changed

    def _touching(self, k: int) -> tuple[NDArray[np.int64], NDArray[np.int64],
                                         NDArray[np.float64]]:
        """Fluid particles within reach of cloth k, the node each touches, and how far."""
        samples, _ = self.sheets[k]
        particles = self.fluid.particles
        if particles.n == 0:
            empty = np.zeros(0, dtype=np.int64)
            return empty, empty, np.zeros(0)
        where = samples.blend(self.cloth.particles.position)
        reach = self.reach if self.reach is not None else self.spacing
        distance, nearest = cKDTree(where).query(particles.position,
                                                 distance_upper_bound=reach)
        touching = np.flatnonzero(np.isfinite(distance))
        return touching, self._carrier[k][nearest[touching]], distance[touching]

    def _absorb(self, k: int, sheet: PorousSheet, dt: float) -> bool:
        touching, node, distance = self._touching(k)
        owed = self._owed[k]
        if touching.size == 0:
            owed[...] = 0.0
            return False
        particles, drop = self.fluid.particles, self.fluid.fluid.particle_mass
        count = np.bincount(node, minlength=sheet.n)
        pressure = np.zeros(sheet.n)
        solved = getattr(self.fluid.pressure, "pressure", None)
        if solved is not None and len(solved) == particles.n:  # the last step's pressure
            pressure = np.bincount(node, weights=np.maximum(solved[touching], 0.0),
                                   minlength=sheet.n) / np.maximum(count, 1)
        m = sheet.material
        wetted = np.minimum(2.0 * sheet.area, count * self.spacing**2)
        drive = m.entry_suction * (1.0 - sheet.saturation) + pressure
        rate = (m.water_density * m.permeability / m.water_viscosity * drive * wetted
                / (0.5 * sheet.thickness))
        rate[sheet.saturation >= 1.0] = 0.0
        owed += rate * dt
        np.minimum(owed, count * drop, out=owed)  # never more than the touching water
        wanted = np.floor(owed / drop + 1e-9).astype(np.int64)
        # Nearest first: rank each node's touching particles by distance.
        order = np.lexsort((touching, distance, node))
        node_sorted = node[order]
        first = np.searchsorted(node_sorted, node_sorted, side="left")
        rank = np.arange(order.size) - first
        chosen = order[rank < wanted[node_sorted]]
        if chosen.size == 0:
            return False
        taken, into = touching[chosen], node[chosen]
        mass = particles.mass[taken]
        self._deposit(sheet, into, mass, mass[:, None] * particles.velocity[taken])
        np.subtract.at(owed, into, mass)
        np.maximum(owed, 0.0, out=owed)
        dead = np.zeros(particles.n, dtype=bool)
        dead[taken] = True
        particles.remove(dead)
        self.absorbed += int(taken.size)
        return True

    @staticmethod
    def _deposit(sheet: PorousSheet, into: NDArray[np.int64], mass: NDArray[np.float64],
                 momentum: NDArray[np.float64]) -> None:
        """Absorbed water (mass (k,), momentum (k, 3)) into the patches of nodes ``into``:
        each node and its edge neighbours take it in proportion to their free pores, as
        far as those go; the rest stays on the node as a film (a fluid particle may
        outweigh a node's pores), which the sheet's transport spreads on."""
        n = sheet.n
        total = np.bincount(into, weights=mass, minlength=n)
        carried = np.column_stack([np.bincount(into, weights=momentum[:, axis],
                                               minlength=n) for axis in range(3)])
        patch = np.column_stack([np.arange(n), sheet.neighbours])
        free = np.where(patch >= 0, np.maximum(sheet.capacity - sheet.water, 0.0)[
            np.maximum(patch, 0)], 0.0)
        room = free.sum(axis=1)
        spread = np.minimum(total, room)
        share = np.divide(free, room[:, None], out=np.zeros_like(free),
                          where=room[:, None] > 0)
        part = share * np.divide(spread, total, out=np.zeros(n), where=total > 0)[:, None]
        part[:, 0] += np.divide(total - spread, total, out=np.zeros(n), where=total > 0)
        targets = np.maximum(patch, 0).ravel()
        np.add.at(sheet.water, targets, (part * total[:, None]).ravel())
        for axis in range(3):
            np.add.at(sheet.momentum_in[:, axis], targets,
                      (part * carried[:, axis:axis + 1]).ravel())

    def _drip(self, sheet: PorousSheet) -> bool:
        drop = self.fluid.fluid.particle_mass
        ready = np.flatnonzero(sheet.drip >= drop)
        if ready.size == 0:
            return False
        g = sheet.gravity
        down = g / np.linalg.norm(g) if np.any(g) else np.zeros(3)
        particles = self.fluid.particles
        outlets = sheet.position[ready] + down * self.spacing
        dim = particles.dim
        # Under water, or against a wall, a ball or cloth: the drop goes back to the pores.
        walls = self.fluid.fluid.boundary_samples
        distance, _ = cKDTree(walls).query(outlets[:, :dim],
                                           distance_upper_bound=0.9 * self.spacing)
        blocked = np.isfinite(distance)
        if particles.n:
            distance, _ = cKDTree(particles.position).query(
                outlets[:, :dim], distance_upper_bound=self.spacing)
            blocked |= np.isfinite(distance)
        if blocked.any():
            sheet.water[ready[blocked]] += sheet.drip[ready[blocked]]
            sheet.drip[ready[blocked]] = 0.0
            ready, outlets = ready[~blocked], outlets[~blocked]
        if ready.size == 0:
            return False
        sheet.drip[ready] -= drop
        velocity = sheet.velocity[ready]
        colors = ({"color": np.full((ready.size, 3), (0.25, 0.55, 0.95))}
                  if "color" in particles.field_names else {})
        particles.add(outlets[:, :dim], velocity[:, :dim], drop, **colors)
        sheet.momentum_in[ready] -= drop * velocity
        self.dripped += int(ready.size)
        return True

    def books(self) -> dict[str, float]:
        """Particles absorbed and dripped so far."""
        return {"cloth_absorbed_particles": self.absorbed,
                "cloth_dripped_particles": self.dripped}

    def state_dict(self) -> dict[str, Any]:
        return {"absorbed": self.absorbed, "dripped": self.dripped,
                "owed": {str(k): owed.copy() for k, owed in enumerate(self._owed)}}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.absorbed, self.dripped = int(state["absorbed"]), int(state["dripped"])
        for k, owed in enumerate(self._owed):
            owed[...] = state["owed"][str(k)]
