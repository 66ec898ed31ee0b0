"""Two-way coupling of cloth and an SPH fluid: the water pushes the cloth, the cloth the
water (Akinci et al. 2012, *Versatile rigid-fluid coupling for incompressible SPH*, on
samples carried by a deforming sheet).

Each cloth is seen by the fluid as boundary samples spread over its cells, carried by
its nodes (:class:`motes.cloth.SheetSamples`). Before every fluid step (publish) the
samples are placed and moved where the nodes put them, ``x_s = Σ_k N_k x_k`` and ``v_s
= Σ_k N_k v_k``, so the fluid's density and divergence see the cloth's motion; right
after the fluid step (after) the pressure force the fluid put on each sample — minus what
the sample did to the fluid, pair by pair — goes, along the sheet's normal, to the
nodes as ``f_k = Σ_s N_k f_s``, the loads the cloth's implicit step takes as external
forces (:class:`motes.forces.AppliedLoads`); the impulse the cloth took is booked. A
real sheet is pushed along its normal only: the in-plane part of the samples' forces
(the fluid pushing on the rim of the slab below, like the slab's buoyancy) is not
handed on, so the cloth's impulse equals the fluid's loss along the normals only.

**The slab a sheet of samples takes from the fluid.** The fluid keeps its particles about
a spacing d off a layer of samples, on both faces: a cloth under water sits in a slab
of thickness d (to the particles' own half-spacings) that holds no fluid, and the
fluid's pressure round that slab buoys it up by ``ρ0 g V`` — for a towel of 0.4 kg/m² in
water of spacing 1.5 cm, 37 times its weight (a real towel displaces its 3 mm). So each
sample, standing for an area ``A_s`` of the sheet, also carries the weight of the water
its slab holds, ``ρ0 χ_s d A_s g``, ``χ_s`` its share under water on both faces (only
fluid all round buoys the slab; water lying on a sheet presses it down and no more):
the smaller of the fluid's kernel sums ``Σ_f V_f W(x_s − x_f)`` from either face, over
that of fluid resting a spacing off one face of a plane, at most 1. The slab's buoyancy
and this weight cancel in still water, and the sheet feels the water's motion: the
pressure differences across it.

**The water a sheet drags along.** A towel is some forty times lighter than the layer of
water on either face of it, and a partitioned coupling that hands such a light solid the
fluid's force of the last step is unstable (the added-mass instability of explicit
fluid–structure coupling: Causin, Gerbeau & Nobile 2005). A plate of width b moving
normal to itself carries the added mass ``ρ π b / 4`` per area of the water around it
(potential flow past a flat plate: Newman, *Marine Hydrodynamics*, 1977, §4.13), so each
node's implicit step counts, beside its mass, ``ρ0 ω_s (π b / 4) A_s`` of its samples
along its normal (ω_s the mean of the two faces' shares: half for water on one face; b
the sheet's shorter side; the ``added_mass`` and ``added_axis`` fields, which the forces
do not see). Statics are unchanged (a towel hangs and sags as it
would), motion along the sheet is not slowed, and the fluid's own inertia — which the
pressure solve already has — is counted a second time for the sheet's normal motion:
it answers a push more slowly than it should, and fluid plus cloth do not keep their
momentum exactly while the sheet accelerates.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motes.cloth.samples import SheetSamples
from motes.forces.applied import AppliedLoads
from motes.particles.model import ParticleModel
from motes.sph.kernels import KERNELS
from motes.sph.model import FluidModel
from motes.sph.neighbourhood import Neighbourhood
from motes.world.coupling import Coupling

__all__ = ["ClothFluid", "immersed_fill"]


def immersed_fill(spacing: float) -> float:
    """``Σ d³ W(x)`` over a lattice of spacing d resting a spacing or more off both faces
    of a plane through the origin (cubic spline of support 2d): the fluid's kernel sum
    at a sample of a fully immersed sheet."""
    reach = np.arange(-2, 3) * spacing
    x, y, z = np.meshgrid(reach, reach, reach, indexing="ij")
    off = np.abs(z) >= spacing - 1e-12
    r = np.sqrt(x[off] ** 2 + y[off] ** 2 + z[off] ** 2)
    return float(np.sum(spacing**3 * KERNELS["cubic"].value(r, 2.0 * spacing, 3)))


class ClothFluid(Coupling):
    """Pressure forces between an SPH fluid and the cloths of a particle model.

    Parameters
    ----------
    fluid : FluidModel
    cloth : ParticleModel
        The model whose particles include the cloths' nodes.
    loads : AppliedLoads
        One of the cloth system's forces: where the fluid's forces go.
    sheets : sequence of (SheetSamples, int, float)
        For each cloth: its samples (node indices among the cloth model's particles), the
        index of its first sample among the fluid's boundary samples, and its shorter
        side b, m (for the water it drags along).
    """

    name = "cloth-fluid"

    def __init__(self, fluid: FluidModel, cloth: ParticleModel, loads: AppliedLoads,
                 sheets: Sequence[tuple[SheetSamples, int, float]]) -> None:
        self.fluid, self.cloth, self.loads = fluid, cloth, loads
        self.sheets = [(samples, int(start), float(width)) for samples, start, width in sheets]
        total = len(self.fluid.fluid.boundary_samples)
        for samples, start, _ in self.sheets:
            if start < 0 or start + len(samples) > total:
                raise ValueError(f"cloth samples {start}–{start + len(samples) - 1} are not "
                                 f"among the fluid's {total} boundary samples")
        self.impulse = np.zeros(3)
        sph = self.fluid.fluid
        self._full = immersed_fill(sph.spacing)
        self._gravity = np.zeros(3)
        gravity = [f for f in self.fluid.system.forces if hasattr(f, "acceleration")]
        if gravity:
            self._gravity[: sph.dim] = np.asarray(gravity[0].acceleration)

    def _immersed(self, hood: Neighbourhood, owner: NDArray[np.int64], start: int,
                  normal: NDArray[np.float64]
                  ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The fluid round samples ``start …`` (normals (s, 3)) in the last step: χ, the
        share of them under water on both faces (what buoys a slab), and the share wetted
        on either, each in [0, 1], (s,). ``owner`` is the fluid particle of each of the
        neighbourhood's listed pairs."""
        n, count = hood.n, normal.shape[0]
        other = hood.indices[: owner.size]
        mine = (other >= n + start) & (other < n + start + count)
        i, b = owner[mine], other[mine] - n - start
        offset = hood.position[i] - hood.position[b + n + start]
        weight = (hood.mass[i] / hood.density[i]
                  * KERNELS["cubic"].value(np.linalg.norm(offset, axis=1), hood.support, 3))
        above = np.einsum("pd,pd->p", offset, normal[b]) > 0
        # Each face's fill against half of a fully immersed sample's.
        faces = [np.bincount(b[side], weights=weight[side], minlength=count)
                 / (0.5 * self._full) for side in (above, ~above)]
        both = np.minimum(np.minimum(faces[0], faces[1]), 1.0)
        either = np.minimum(0.5 * (faces[0] + faces[1]), 1.0)
        return np.asarray(both), np.asarray(either)

    def publish(self, t: float) -> None:
        particles, fluid = self.cloth.particles, self.fluid.fluid
        for samples, start, _ in self.sheets:
            fluid.move_boundary(start, samples.blend(particles.position),
                                samples.blend(particles.velocity))

    def after(self, model: Any, t: float, dt: float) -> None:
        if model is not self.fluid:
            return
        hood = self.fluid.fluid.neighbourhood
        if hood is None:
            return
        forces = self.fluid.pressure.boundary_forces(hood)
        count = self.cloth.particles.n
        total = np.zeros((count, 3))
        rest, spacing = self.fluid.fluid.rest_density, self.fluid.fluid.spacing
        axis = np.zeros((count, 3))
        position = self.cloth.particles.position
        owner = np.repeat(np.arange(hood.n), np.diff(hood.starts[: hood.n + 1]))
        for samples, start, width in self.sheets:
            normal = samples.normals(position)
            immersed, wetted = self._immersed(hood, owner, start, normal)
            slab = rest * spacing * samples.area * immersed
            # Pressure pushes a thin sheet along its normal: the in-plane part is the
            # slab's, as is the buoyancy its weight cancels.
            push = np.einsum("sd,sd->s", forces[start:start + len(samples)], normal)
            push += slab * (normal @ self._gravity)
            total += samples.spread(push[:, None] * normal, count)
            # Water on one face only drags half as much as on both.
            drag = rest * wetted * (np.pi * width / 4.0) * samples.area
            # Each node's share of the water its samples drag, along their normals.
            axis += samples.spread(drag[:, None] * normal, count)
        particles = self.cloth.particles
        if "added_mass" in particles.field_names:
            # The node's added mass is that vector's length along its direction: normals
            # that cancel (a fold) drag less.
            length = np.linalg.norm(axis, axis=1)
            particles.field("added_axis")[:count] = axis / np.maximum(length, 1e-300)[:, None]
            particles.field("added_mass")[:count] = length
        self.loads.force[:count] = total
        self.impulse += dt * total.sum(axis=0)

    def books(self) -> dict[str, float]:
        """Momentum handed from the fluid to the cloths so far, per axis, kg m/s."""
        return {f"cloth_impulse_{'xyz'[k]}": float(v) for k, v in enumerate(self.impulse)}

    def state_dict(self) -> dict[str, Any]:
        return {"impulse": self.impulse.copy()}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        # The loads and added mass are set again after the next fluid step, before the
        # cloth reads them.
        self.impulse = np.asarray(state["impulse"], dtype=np.float64).copy()
