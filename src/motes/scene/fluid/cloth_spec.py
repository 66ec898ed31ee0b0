"""``[[cloth]]`` in ``model = "fluid"`` scenes: cloth the water pushes, and that soaks."""

from __future__ import annotations

import itertools
import math
from typing import Annotated, ClassVar, Literal

from pydantic import Field

from motes.scene.common import Color, NonNegative, Positive, Strict, Unit, Vector

__all__ = ["MAX_SAMPLES", "ClothPorousSpec", "ClothSpec"]

MAX_SAMPLES = 2_000_000
"""The most boundary samples one cloth may bring (memory: ~100 bytes each)."""


class ClothPorousSpec(Strict):
    """``[cloth.porous]``: the cloth soaks up water where it touches the fluid, carries it
    along itself (capillary suction, gravity along the cloth) and drips it from its lowest
    saturated points; each node weighs its dry mass plus its water."""

    material: Literal["sponge", "cloth", "sand", "brick"] = "cloth"
    """Material preset (motes.porous.MATERIALS); the keys below override it."""
    thickness: Positive = 0.002
    """h, m: the pores' depth (a terry towel ~3 mm, a shirt ~0.5 mm)."""
    saturation: Unit = 0.0
    """Saturation at the start."""
    porosity: Annotated[float, Field(gt=0.0, lt=1.0)] | None = None
    """φ, pore volume fraction."""
    permeability: Positive | None = None
    """K, m²."""
    suction: NonNegative | None = None
    """Capillary entry suction p_e, Pa (default: Leverett's γ cos θ √(φ/K))."""
    wet_stiffness: Annotated[float, Field(gt=0.0, le=1.0)] = 1.0
    """Stiffness of the springs when saturated over when dry (1: water does not weaken
    the cloth)."""
    darkening: Annotated[float, Field(ge=0.0, lt=1.0)] = 0.55
    """The fraction the colour darkens by when saturated."""


class ClothSpec(Strict):
    """``[[cloth]]``: a sheet of nodes joined by structural, shear and bend springs (3-D),
    integrated by backward Euler and two-way coupled to the fluid through samples
    spread over its cells (the water pushes it, it pushes the water); optionally
    pinned (on a moving rail with ``motion``) and porous. Its nodes are the model
    ``cloth`` in run.h5 (with ``saturation`` and ``water`` under ``cloth_water`` when
    porous)."""

    vector_fields: ClassVar[tuple[str, ...]] = ("center",)
    counts: Annotated[list[Annotated[int, Field(ge=2, le=400)]], Field(min_length=2,
                                                                        max_length=2)]
    """Nodes along the sheet's two sides."""
    spacing: Positive
    """Rest distance between neighbouring nodes, m."""
    center: Vector
    """Centre of the sheet."""
    vertical: bool = False
    """Hang in the x–z plane (last row on top) instead of lying in the x–y plane."""
    areal_density: Positive = 0.3
    """Dry mass per area, kg/m² (a towel 0.3–0.6)."""
    stiffness: Positive = 1e3
    """Structural springs, N/m."""
    shear_stiffness: NonNegative = 100.0
    """Diagonal springs, N/m (0: none)."""
    bend_stiffness: NonNegative = 1.0
    """Springs across two nodes, N/m (0: none)."""
    damping: NonNegative = 0.05
    """Damping of every spring, kg/s."""
    pins: list[Annotated[list[int], Field(min_length=2, max_length=2)]] = Field(
        default_factory=list)
    """Nodes ``[i, j]`` held (negative counts from the far edge)."""
    motion: list[tuple[float, list[float]]] | None = None
    """The pins' rail: keyframes ``[t, [dx, dy, dz]]`` (s, m) of their offset from where
    they start, linear between keys (held still when omitted)."""
    color: Color = Field(default_factory=lambda: [0.85, 0.82, 0.75])
    friction: NonNegative = 0.6
    """Coulomb friction of the nodes against the tank and solid spheres."""
    porous: ClothPorousSpec | None = None
    """Soaks water (omit: a cloth that only feels the water)."""

    def node_count(self) -> int:
        return self.counts[0] * self.counts[1]

    def samples_per_cell(self, fluid_spacing: float) -> int:
        """Samples along each side of a cell: the fluid sees the cloth a spacing apart."""
        ratio = self.spacing / fluid_spacing
        return max(1, math.ceil(ratio - 1e-9)) if ratio < 1e6 else 10**6

    def check(self, fluid_spacing: float) -> None:
        """Rules on the cloth alone (``ValueError`` with the key's path inside it)."""
        nx, ny = self.counts
        samples = (nx - 1) * (ny - 1) * self.samples_per_cell(fluid_spacing) ** 2
        if samples > MAX_SAMPLES:
            raise ValueError(f"spacing: {self.spacing:g} m cells seen by a fluid of spacing "
                             f"{fluid_spacing:g} m need {samples:.3g} samples (at most "
                             f"{MAX_SAMPLES:,}): refine the cloth or coarsen the fluid")
        for k, (i, j) in enumerate(self.pins):
            if not (-nx <= i < nx and -ny <= j < ny):
                raise ValueError(f"pins[{k}] = [{i}, {j}] is not a node of a {nx} × {ny} "
                                 "sheet")
        if self.motion is not None:
            if not self.pins:
                raise ValueError("motion moves the pins: give pins")
            if not self.motion or any(len(offset) != 3 for _, offset in self.motion):
                raise ValueError("motion needs keys [t, [dx, dy, dz]]")
            if any(b[0] <= a[0] for a, b in itertools.pairwise(self.motion)):
                raise ValueError("motion times must increase strictly")
