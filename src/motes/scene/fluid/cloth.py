"""The cloth of ``model = "fluid"`` scenes: one particle model of every ``[[cloth]]``'s
nodes, the samples the fluid sees of them, and the water of the porous ones."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from motes.cloth import ClothGrid, SheetSamples, cloth_grid, grid_samples
from motes.contact.colliders import Box, Sphere
from motes.coupling import WetSheet
from motes.forces import AppliedLoads, DampedSprings, Gravity
from motes.geometry.keyframes import Keyframes
from motes.particles import ParticleModel, ParticleSystem
from motes.particles.pins import MovingPins
from motes.porous import MATERIALS, PorousSheet, PorousSheetModel
from motes.scene.fluid.cloth_spec import ClothSpec
from motes.scene.fluid.schema import FluidScene
from motes.sph.boundary import boundary_volumes
from motes.state import FieldSpec, Particles

__all__ = ["CLOTH_STEP", "SceneCloth", "cloth_columns", "cloth_volumes", "scene_cloth"]

CLOTH_STEP = 1.0 / 60.0
"""The cloth's own step, s: the world steps at the fluid's step when that is shorter."""


@dataclass(frozen=True)
class SceneCloth:
    """Every cloth of a scene as one model, the fluid's samples of them, and the water of
    the porous ones.

    Attributes
    ----------
    model : ParticleModel
        ``cloth``: the nodes of every sheet, sheet after sheet.
    loads : AppliedLoads
        The fluid's forces on the nodes (set by the cloth–fluid coupling).
    samples : list of SheetSamples
        Each sheet's samples, carried by node indices of ``model``.
    firsts : list of int
        Each sheet's first node in ``model``.
    widths : list of float
        Each sheet's shorter side, m.
    water : PorousSheetModel or None
        ``cloth_water``: the porous sheets' water, in sheet order.
    porous : list of int
        Which sheets are porous (index into ``samples``), in ``water``'s order.
    wet : list of WetSheet
        How each porous sheet's water shows on its nodes.
    """

    model: ParticleModel
    loads: AppliedLoads
    samples: list[SheetSamples]
    firsts: list[int]
    widths: list[float]
    water: PorousSheetModel | None
    porous: list[int]
    wet: list[WetSheet]

    def placed(self) -> list[NDArray[np.float64]]:
        """Each sheet's samples where the nodes are, (s_k, 3)."""
        position = self.model.particles.position
        return [samples.blend(position) for samples in self.samples]

    def keep(self, points: NDArray[np.float64], spacing: float) -> NDArray[np.bool_]:
        """Which fluid points lie a spacing or more from every sheet's samples (fluid
        overlapping a cloth at the start would be thrown off at the first step)."""
        keep = np.ones(len(points), dtype=bool)
        for placed in self.placed():
            near, _ = cKDTree(placed).query(points, distance_upper_bound=spacing)
            keep &= ~np.isfinite(near)
        return keep


def _colliders(scene: FluidScene, friction: float) -> list[Box | Sphere]:
    """The tank (its samples lie beyond its inner faces) and the solid spheres, which the
    nodes stay a fluid spacing off (their samples lie on the surface: a cloth lying on
    them would trap fluid between two boundaries)."""
    gap = scene.fluid.spacing
    found: list[Box | Sphere] = []
    if scene.container is not None:
        upper = list(scene.container.upper)
        if scene.container.open_top:
            upper[-1] = 1e30
        found.append(Box(lower=scene.container.lower, upper=upper, restitution=0.0,
                         friction=friction))
    found += [Sphere(center=s.center, radius=s.radius + gap, restitution=0.0,
                     friction=friction) for s in scene.spheres if s.motion is None]
    return found


def _sheet(spec: ClothSpec, grid: ClothGrid, gravity: NDArray[np.float64]) -> PorousSheet:
    """The porous sheet on a cloth's grid: water flows along its structural springs."""
    assert spec.porous is not None
    porous = spec.porous
    changes = {name: getattr(porous, name) for name in ("porosity", "permeability", "suction")
               if getattr(porous, name) is not None}
    width, area = grid.dual_cells(spec.spacing)
    return PorousSheet(position=grid.position, edges=grid.structural,
                       rest_length=np.full(len(grid.structural), spec.spacing),
                       width=width, area=area, thickness=porous.thickness,
                       material=MATERIALS[porous.material].with_(**changes),
                       gravity=gravity, initial_saturation=porous.saturation)


def scene_cloth(scene: FluidScene, gravity: NDArray[np.float64]) -> SceneCloth | None:
    """The scene's ``[[cloth]]`` as one model (None when it has none)."""
    specs: list[ClothSpec] = scene.cloth
    if not specs:
        return None
    count = sum(spec.node_count() for spec in specs)
    particles = Particles(3, capacity=count, fields={
        "color": FieldSpec(shape=(3,), default=0.8), "radius": FieldSpec(default=0.01),
        "pinned": FieldSpec(default=0.0), "added_mass": FieldSpec(default=0.0),
        "added_axis": FieldSpec(shape=(3,), default=0.0)})
    springs: list[DampedSprings] = []
    pins: list[MovingPins] = []
    samples, firsts, sheets, porous, wet = [], [], [], [], []
    widths: list[float] = []
    fluid_spacing = scene.fluid.spacing
    for k, spec in enumerate(specs):
        grid = cloth_grid((spec.counts[0], spec.counts[1]), spec.spacing,
                          np.array(spec.center), vertical=spec.vertical)
        first = particles.n
        _, area = grid.dual_cells(spec.spacing)
        pinned = np.zeros(len(area))
        for i, j in spec.pins:
            pinned[grid.index(i, j)] = 1.0
        particles.add(grid.position, None, spec.areal_density * area,
                      color=np.array(spec.color), radius=0.6 * spec.spacing, pinned=pinned)
        sets = []
        for pairs, stiffness in ((grid.structural, spec.stiffness),
                                 (grid.shear, spec.shear_stiffness),
                                 (grid.bend, spec.bend_stiffness)):
            if stiffness > 0 and len(pairs):
                sets.append(DampedSprings.from_positions(
                    pairs + first, particles.position, stiffness=stiffness,
                    damping=spec.damping))
        springs += sets
        if spec.motion is not None:
            held = np.flatnonzero(pinned) + first
            pins.append(MovingPins(held, particles.position[held].copy(),
                                   Keyframes(spec.motion)))
        cells = grid_samples((spec.counts[0], spec.counts[1]), spec.spacing,
                             spec.samples_per_cell(fluid_spacing))
        samples.append(SheetSamples(nodes=cells.nodes + first, weights=cells.weights,
                                    area=cells.area))
        firsts.append(first)
        widths.append(spec.spacing * (min(spec.counts) - 1))
        if spec.porous is not None:
            porous.append(k)
            sheets.append(_sheet(spec, grid, gravity))
            wet.append(WetSheet(first=first, dry_mass=spec.areal_density * area,
                                dry_color=np.tile(spec.color, (len(area), 1)),
                                darkening=spec.porous.darkening, springs=sets,
                                wet_stiffness=spec.porous.wet_stiffness))
    loads = AppliedLoads(count=count, dim=3)
    system = ParticleSystem(
        particles=particles, forces=[Gravity(acceleration=tuple(gravity)), *springs, loads],
        colliders=_colliders(scene, max(spec.friction for spec in specs)),
        projections=pins)
    model = ParticleModel(system, "backward_euler", CLOTH_STEP, fps=scene.simulation.fps,
                          name="cloth")
    water = PorousSheetModel(sheets) if sheets else None
    return SceneCloth(model=model, loads=loads, samples=samples, firsts=firsts,
                      widths=widths, water=water, porous=porous, wet=wet)


def cloth_columns(cloth: SceneCloth) -> dict[str, float]:
    """``diagnostics.csv`` columns of the cloth: its mass (dry plus water, kg), and for
    porous cloth the water it holds and drips (kg) and its mean saturation."""
    particles = cloth.model.particles
    values = {"cloth_mass": float(particles.mass.sum())}
    if cloth.water is not None:
        sheets = cloth.water.sheets
        values["cloth_water"] = sum(s.total_water() for s in sheets)
        values["cloth_saturation"] = float(np.mean(np.concatenate(
            [s.saturation for s in sheets])))
    return values


def cloth_volumes(cloth: SceneCloth, support: float) -> list[NDArray[np.float64]]:
    """Akinci et al. 2012's volumes of each sheet's samples at the start, ``1 / Σ W``
    over the sheet's own samples (the cloth stretches little, so they are kept)."""
    return [boundary_volumes(placed, support, 3) for placed in cloth.placed()]
