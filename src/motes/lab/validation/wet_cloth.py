"""A wet strip of cloth sags as a taut string by its weight, dry and wet.

A strip pinned at both ends under a tension T₀ and node loads P = m g (nodes d apart,
N spans) is in static balance when ``T₀ (y_{k−1} − 2 y_k + y_{k+1}) / d = P`` at every
node: a discrete parabola, ``y_k = −P d k (N − k) / (2 T₀)``, whose mid-span sag is
``P d N² / (8 T₀)`` (the shallow cable; Irvine, *Cable Structures*, 1981, ch. 1). Water
in the cloth's pores weighs on its nodes, so wet it must sag by its wet weight, and the
wet/dry sag ratio must be the weight ratio. The strip's lengthwise springs are
prestretched by 5 %, so its tension barely changes as it sags; the band, 5 % (the wet-cloth
issue's), covers that change.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar

import numpy as np
from numpy.typing import NDArray

from motes.lab.validation.case import Figure, Outcome, Series, ValidationCase

if TYPE_CHECKING:
    from motes.world import World

__all__ = ["ClothSag", "mid_sag", "node_load", "string_tension", "wet_strip"]

G = 9.81
SPACING = 0.02
"""Node spacing d, m."""
SPANS = 20
"""Spans N between the pinned ends."""
DRY_MASS = 0.0002
"""kg per node: 1 kg/m², a heavy towel."""
STIFFNESS = 2000.0
"""N/m per spring."""
PRESTRETCH = 0.05
"""The lengthwise springs' rest length is the span over 1 + this."""
THICKNESS = 0.003
"""The fabric's thickness, m."""


def string_tension() -> float:
    """T₀ of each lengthwise row of springs before it sags, N: ``k d ε / (1 + ε)``."""
    return STIFFNESS * SPACING * PRESTRETCH / (1 + PRESTRETCH)


def wet_strip(saturation: float | NDArray[np.float64], *, permeability: float = 1e-14,
              wet_stiffness: float = 1.0, pinned: bool = True, seed: int | None = None
              ) -> World:
    """A strip of :data:`SPANS` spans, two nodes wide, in the x–y plane, its end rows pinned
    (unless not ``pinned``) and its lengthwise springs at rest :data:`PRESTRETCH` shorter
    than the spans; its porous sheet at ``saturation``. A slow-wicking fabric
    (``permeability`` 1e-14 m²) keeps the water where it was put, so the loads stay
    uniform. ``seed``: random initial velocities (0.1 m/s)."""
    from motes.cloth import cloth_grid
    from motes.coupling import WetCloth, WetSheet
    from motes.forces import DampedSprings, Gravity
    from motes.particles import ParticleModel, ParticleSystem
    from motes.porous import MATERIALS, PorousSheet, PorousSheetModel
    from motes.state import FieldSpec, Particles
    from motes.world import World

    grid = cloth_grid((SPANS + 1, 2), SPACING, np.zeros(3))
    particles = Particles(3, fields={"color": FieldSpec(shape=(3,), default=0.9),
                                     "pinned": FieldSpec(default=0.0)})
    ends = np.isin(np.arange(grid.position.shape[0]) // 2, [0, SPANS])
    velocity = None
    if seed is not None:
        velocity = np.random.default_rng(seed).normal(scale=0.1, size=grid.position.shape)
    particles.add(grid.position, velocity, DRY_MASS, color=np.array([0.8, 0.3, 0.2]),
                  pinned=(ends & pinned).astype(float))
    along = grid.structural[: SPANS * 2]  # (i, j)–(i+1, j): the first of the structural set
    lengthwise = DampedSprings(pairs=along, rest_length=SPACING / (1 + PRESTRETCH),
                               stiffness=STIFFNESS, damping=0.2)
    across = DampedSprings.from_positions(grid.structural[SPANS * 2:], grid.position,
                                          stiffness=STIFFNESS, damping=0.2)
    system = ParticleSystem(particles=particles,
                            forces=[Gravity(acceleration=(0.0, 0.0, -G)), lengthwise, across])
    cloth = ParticleModel(system, "backward_euler", 1 / 60, fps=10, name="cloth")
    width, area = grid.dual_cells(SPACING)
    sheet = PorousSheet(position=grid.position, edges=grid.structural,
                        rest_length=np.full(len(grid.structural), SPACING),
                        width=width, area=area, thickness=THICKNESS,
                        material=MATERIALS["cloth"].with_(permeability=permeability),
                        gravity=np.array([0.0, 0.0, -G]), initial_saturation=saturation)
    water = PorousSheetModel([sheet])
    wet = WetSheet(first=0, dry_mass=np.full(sheet.n, DRY_MASS),
                   dry_color=np.tile([0.8, 0.3, 0.2], (sheet.n, 1)),
                   springs=[lengthwise, across], wet_stiffness=wet_stiffness)
    return World([cloth, water], [WetCloth(cloth=cloth, water=water, sheets=[wet])], fps=10)


def _heights(world: World) -> NDArray[np.float64]:
    """Each cross-row's mean height (SPANS + 1,), m."""
    z = world.model("cloth").particles.position[:, 2]  # type: ignore[attr-defined]
    return np.asarray(z.reshape(SPANS + 1, 2).mean(axis=1))


def mid_sag(world: World) -> float:
    """How far the strip's middle row hangs below the pins, m."""
    return float(-_heights(world)[SPANS // 2])


def node_load(world: World) -> float:
    """The mean weight of an interior node, N."""
    mass = world.model("cloth").particles.mass  # type: ignore[attr-defined]
    interior = ~np.isin(np.arange(mass.size) // 2, [0, SPANS])
    return float(mass[interior].mean() * G)


class ClothSag(ValidationCase):
    """The wet-cloth strip, dry and at saturation 0.8, damped to rest over 4 s."""

    name = "cloth-sag"
    title = "A pinned strip sags as a taut string by its weight, dry and wet"
    reference = "mid-span sag P d N² / (8 T₀), and the wet/dry sag ratio = their weight ratio"
    source = ("static balance of a taut string (the shallow cable; Irvine, Cable Structures "
              "(1981), ch. 1)")
    band: ClassVar[float] = 0.05
    """Relative band on each sag and on the ratio (the wet-cloth issue's 5 %)."""

    def run(self, quick: bool) -> Outcome:
        from motes.porous import MATERIALS

        tension = string_tension()
        errors, sags, loads, series = {}, {}, {}, []
        k = np.arange(SPANS + 1)
        material = MATERIALS["cloth"]
        for label, saturation in (("dry", 0.0), ("wet", 0.8)):
            world = wet_strip(saturation)
            world.run(frames=40)  # 4 s: the damped strip is at rest
            # An interior node carries a cell d × d/2 of the two-node-wide strip: its dry
            # mass and the water the fabric's pores hold there (from the material, not
            # the node masses the coupling sets).
            water = (saturation * material.porosity * THICKNESS * SPACING**2 / 2
                     * material.water_density)
            sags[label], loads[label] = mid_sag(world), (DRY_MASS + water) * G
            predicted = loads[label] * SPACING * SPANS**2 / (8 * tension)
            errors[label] = sags[label] / predicted - 1.0
            series.append(Series.of(f"motes, {label}", k * SPACING, _heights(world)))
            series.append(Series.of(f"taut string, {label}", k * SPACING,
                                    -loads[label] * SPACING * k * (SPANS - k) / (2 * tension),
                                    "points"))
        errors["wet / dry"] = (sags["wet"] / sags["dry"]) / (loads["wet"] / loads["dry"]) - 1.0
        worst = max(abs(e) for e in errors.values())
        return Outcome(
            measured=worst, expected=0.0, tolerance=f"each within {self.band:.0%}",
            passed=worst <= self.band,
            summary=", ".join(f"{name} {e:+.1%}" for name, e in errors.items()),
            rows=[(name, f"{e:+.2%}") for name, e in errors.items()],
            figure=Figure("along the strip (m)", "height (m)", series))
