"""``model = "md"``: a molecular-dynamics scene in LJ reduced units (LAMMPS ``bench/in.lj``)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Literal

from pydantic import Field, model_validator

from motes.scene.common import NonNegative, Positive, SceneBase, Strict

if TYPE_CHECKING:
    from motes.scene.built import BuiltScene

__all__ = ["LatticeSettings", "MDScene", "PairPotential"]


class LatticeSettings(Strict):
    """``[lattice]``: the starting crystal."""

    kind: Literal["fcc", "bcc", "sc", "hex", "sq"] = "fcc"
    """Lattice type (hex and sq are 2-D)."""
    density: Positive = 0.8442
    """Reduced number density ρ* = N σ^d / V."""
    cells: Annotated[int, Field(ge=1, le=200)] | list[Annotated[int, Field(ge=1, le=200)]] = 20
    """Unit cells per axis (one number for all axes, or one per axis)."""


class PairPotential(Strict):
    """``[potential]``: Lennard-Jones, unshifted like LAMMPS ``lj/cut`` unless ``shift``."""

    type: Literal["lj"] = "lj"
    epsilon: Positive = 1.0
    """ε."""
    sigma: Positive = 1.0
    """σ."""
    cutoff: Positive = 2.5
    """r_c in units of length."""
    shift: bool = False
    """Shift the energy to zero at r_c."""


class MDScene(SceneBase):
    """Atoms on a lattice in a periodic box, NVE velocity Verlet, LAMMPS-style thermo output."""

    model: Literal["md"] = "md"
    dim: Literal[2, 3] = 3
    """Spatial dimension (must match the lattice)."""
    lattice: LatticeSettings = LatticeSettings()
    """The starting crystal."""
    mass: Positive = 1.0
    """Mass of every atom."""
    temperature: NonNegative = 1.44
    """Initial temperature (velocities drawn at birth, zero total momentum)."""
    potential: PairPotential = PairPotential()
    """The pair potential."""
    skin: NonNegative = 0.3
    """Verlet skin of the neighbour lists."""
    neighbor_every: Annotated[int, Field(ge=1, le=1_000_000)] = 1
    """Consider rebuilding the neighbour lists only every this many steps (LAMMPS'
    ``neigh_modify every``)."""
    neighbor_check: bool = True
    """Where a rebuild is considered, rebuild only if an atom has moved more than half the
    skin (safe); false rebuilds regardless (LAMMPS' ``check no``). The diagnostics'
    ``dangerous`` column counts the steps whose kept lists had an atom past half the skin."""
    dt: Positive = 0.005
    """Time step τ."""
    steps: Annotated[int, Field(ge=1, le=100_000_000)] = 100
    """Steps to run."""
    thermo_every: Annotated[int, Field(ge=1)] = 50
    """Write a diagnostics row (and a frame) every this many steps."""
    method: Literal["verlet", "symplectic_euler", "rk4"] = "verlet"
    """Integrator (velocity Verlet is LAMMPS' fix nve)."""
    checkpoint_every: Annotated[int, Field(ge=1)] = 20
    """Write checkpoint.h5 every this many frames (and at the end)."""

    @model_validator(mode="after")
    def _consistent(self) -> MDScene:
        lattice_dim = 2 if self.lattice.kind in ("hex", "sq") else 3
        if lattice_dim != self.dim:
            raise ValueError(f"lattice.kind {self.lattice.kind!r} is {lattice_dim}-D but dim is "
                             f"{self.dim}")
        if isinstance(self.lattice.cells, list) and len(self.lattice.cells) != self.dim:
            raise ValueError(f"lattice.cells needs {self.dim} entries")
        if self.steps % self.thermo_every:
            raise ValueError(f"steps ({self.steps}) must be a multiple of thermo_every "
                             f"({self.thermo_every})")
        return self

    def build(self) -> BuiltScene:
        from motes.scene.md.build import build_md_scene

        return build_md_scene(self)

    def particle_count(self) -> int:
        """Atoms in the lattice."""
        atoms = {"fcc": 4, "bcc": 2, "sc": 1, "hex": 2, "sq": 1}[self.lattice.kind]
        cells = self.lattice.cells
        counts = cells if isinstance(cells, list) else [cells] * self.dim
        total = atoms
        for count in counts:
            total *= count
        return total
