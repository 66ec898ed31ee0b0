"""Soft porous bodies: a squeezable sponge whose pores follow its shape.

A world coupling joining a deforming porous body of a
:class:`~motes.porous.PorousModel` (its water) to the nodes of a
:class:`~motes.particles.ParticleModel` (a lattice of damped springs, one node per sample).
In its publish phase, before every step and at every frame's end:

1. **The pores are where the nodes are, as big as the lattice lets them be.** The samples
   move to the nodes (their velocity the nodes'); each sample's volume ratio J (current
   over rest volume of the lattice cells it is a corner of:
   :func:`motes.porous.lattice.volume_ratio`) sets its pores to ``V (J − 1 + φ)`` (the
   skeleton keeps its volume; or ``φ J V``, ``pores = "proportional"``), so squeezing a
   sample buffers the water its pores lose room for, which the skeleton's squeeze drives
   out through the open faces
   (:meth:`motes.porous.PorousBody.deform`). Released, the pores open again and fill only
   from water that touches the body.
2. **Mass follows the water.** Each node weighs its dry skeleton ``ρ_s V`` plus its
   sample's pore, buffered and dripping water, so node mass minus dry mass is the water
   held, to round-off.

Water is incompressible and so is the skeleton: squeezing a saturated sponge from volume
V₀ to V releases ``ρ_w (V₀ − V)`` of water — ``(1 − f)/φ`` of its pore water at
``f = V/V₀`` (Lenaerts et al. 2008 emit water "when compressed"; here the amount is the
volume lost). The spring lattice holds its cells the right way out down to about two
thirds of their volume; pressed further it may fold, which stops the run with the reason
(:class:`~motes.ode.driver.NonFiniteStateError`). What absorbed water brings and drops
take of momentum is not yet handed to the nodes (a rigid sponge's is:
:class:`motes.coupling.Soaking`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from motes.ode.driver import NonFiniteStateError
from motes.particles.model import ParticleModel
from motes.porous.lattice import cell_volumes, lattice_cells, volume_ratio
from motes.porous.model import PorousModel
from motes.world.coupling import Coupling

__all__ = ["Squeezing"]


class Squeezing(Coupling):
    """Carries a deforming porous body on a lattice of nodes, its pores their volume.

    Parameters
    ----------
    porous : PorousModel
    body : int
        The deforming body (index into ``porous.bodies``).
    nodes : ParticleModel
        Its nodes, one per sample, in sample order (particles ``0 … n − 1``).
    name : str
        The body's name (diagnostics columns ``<name>_mass``, ``<name>_volume``).
    pores : {"skeleton", "proportional"}
        How the pores follow a sample's volume J V: ``skeleton`` — the skeleton keeps its
        volume ``(1 − φ) V`` and the pores take the rest, ``V (J − 1 + φ)`` (a squeeze to
        f gives up ``(1 − f)/φ`` of the pore water); ``proportional`` — the pores keep
        their share, ``φ J V`` (the skeleton shrinks with them: ``(1 − f)``; the model of
        "letting φ drop with compression" in the literature's simplest form).
    """

    def __init__(self, porous: PorousModel, body: int, nodes: ParticleModel, *,
                 name: str, pores: str = "skeleton") -> None:
        if pores not in ("skeleton", "proportional"):
            raise ValueError(f"pores must be 'skeleton' or 'proportional', got {pores!r}")
        self.porous, self.index, self.nodes, self.name = porous, int(body), nodes, name
        self.pores = pores
        sponge = porous.bodies[self.index]
        if not sponge.deforming:
            raise ValueError(f"porous body {body} must be deforming to be squeezed")
        if nodes.particles.n != sponge.n:
            raise ValueError(f"{name}: {nodes.particles.n} nodes for {sponge.n} samples")
        self.cells = lattice_cells(sponge.rest_position, sponge.spacing)
        self.rest_volume = cell_volumes(sponge.rest_position, self.cells)
        self.dry_mass = np.full(sponge.n, sponge.material.solid_density * sponge.volume)

    def volume_ratio(self, volume: NDArray[np.float64] | None = None) -> NDArray[np.float64]:
        """Each sample's J now, (n,) (from the cells' ``volume`` when already measured)."""
        particles = self.nodes.particles
        if volume is None:
            volume = cell_volumes(particles.position, self.cells)
        return volume_ratio(volume, self.cells, self.rest_volume, particles.n)

    def publish(self, t: float) -> None:
        sponge = self.porous.bodies[self.index]
        particles = self.nodes.particles
        volume = cell_volumes(particles.position, self.cells)
        # A spring lattice pressed to about half its height can fold (a cell turns
        # inside out); its pores would then be meaningless, so stop with the reason.
        if np.any(volume <= 0):
            raise NonFiniteStateError(
                f"soft body {self.name} folded at t = {t:.4g} s (a lattice cell turned "
                "inside out): squeeze it less, or stiffen its springs")
        ratio, phi = self.volume_ratio(volume), sponge.material.porosity
        pores = ratio - 1.0 + phi if self.pores == "skeleton" else phi * ratio
        sponge.deform(particles.position, particles.velocity, pores * sponge.volume)
        sponge.take_inflow()  # not handed on yet (see the module's note)
        particles.mass[...] = self.dry_mass + sponge.water + sponge.buffer + sponge.drip

    def columns(self) -> dict[str, float]:
        """``<name>_mass`` (skeleton plus water, kg) and ``<name>_volume`` (``Σ J_i V``,
        m³; m² and kg/m in 2-D)."""
        sponge = self.porous.bodies[self.index]
        return {f"{self.name}_mass": float(self.nodes.particles.mass.sum()),
                f"{self.name}_volume": float(self.volume_ratio().sum() * sponge.volume)}
