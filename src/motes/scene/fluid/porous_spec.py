"""``[[porous]]`` of ``model = "fluid"`` scenes: porous solids, rigid or soft."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Annotated, Literal

from pydantic import Field

from motes.scene.common import NonNegative, Positive, Strict, Unit, Vector
from motes.scene.fluid.body_spec import BodySpec
from motes.scene.fluid.shape_spec import BoxOrMesh

__all__ = ["FACES", "PorousSpec", "SoftSpec", "check_porous", "porous_name"]

FACES = ("-x", "+x", "-y", "+y", "-z", "+z")
"""A lattice body's faces, in the column order of :func:`motes.porous.faces.lattice_faces`."""

Face = Literal["-x", "+x", "-y", "+y", "-z", "+z"]


class SoftSpec(Strict):
    """``[porous.soft]``: the body is soft — its samples are the nodes of a lattice of
    damped springs (axis neighbours and cell diagonals, a sample spacing apart), stepped
    by backward Euler, whose pores follow each sample's volume: squeezed, it pushes its
    water out (drops leave from its open side and bottom faces); let go, it has room
    again, which only water it touches fills. Its nodes are ``models/<name>/`` in run.h5
    and ``<name>_mass``, ``<name>_volume`` are columns of diagnostics.csv."""

    stiffness: Positive
    """k of each spring, N/m (the lattice's Young's modulus is about k / spacing)."""
    damping: NonNegative = 0.0
    """Damping of each spring, kg/s."""
    fixed: list[Face] = Field(default_factory=list)
    """Faces whose samples are held where they start (glued to a plate)."""
    moved: list[Face] = Field(default_factory=list)
    """Faces whose samples move with the body ``moved_by`` (pressed by a plate)."""
    moved_by: str | None = None
    """A ``[[bodies]]`` entry that is not dynamic and has a ``motion``: the ``moved``
    faces follow its keyframes."""
    pores: Literal["skeleton", "proportional"] = "skeleton"
    """How the pores follow the volume: ``skeleton`` — the skeleton keeps its volume, so
    squeezing to a fraction f of the volume gives up ρ_w (V₀ − V), (1 − f)/φ of the pore
    water; ``proportional`` — the pores keep their share φ of the volume, (1 − f)."""
    squeeze_modulus: Positive | None = None
    """E_s, Pa: the pressure at which the skeleton squeezes water its shrunken pores have
    no room for, per unit of that water's volume over a sample's (default: stiffness /
    spacing, the lattice's modulus)."""


class PorousSpec(BoxOrMesh):
    """``[[porous]]``: a porous solid — a box, or a closed triangle mesh (3-D) — that soaks
    up, carries and drips the water: static, moved along ``motion``, or ``dynamic`` (a
    box only: a rigid body whose mass is its dry mass plus the water it holds, so it
    floats, soaks, grows heavy and settles lower; its pose and velocity are the group
    ``models/<name>/`` in run.h5, its mass and height ``<name>_mass`` and
    ``<name>_height`` in diagnostics.csv)."""

    material: Literal["sponge", "cloth", "sand", "brick"] = "sponge"
    """Material preset (motes.porous.MATERIALS); the keys below override it."""
    spacing: Positive | None = None
    """Sample spacing, m (default: the fluid's)."""
    saturation: Unit = 0.0
    """Saturation at the start."""
    porosity: Annotated[float, Field(gt=0.0, lt=1.0)] | None = None
    """φ, pore volume fraction."""
    permeability: Positive | None = None
    """K, m²."""
    suction: NonNegative | None = None
    """Capillary entry suction p_e, Pa (default: Leverett's γ cos θ √(φ/K))."""
    intake: Literal["rate", "darcy"] = "rate"
    """How the touching fluid gets in: ``rate`` — drawn at the material's absorption rate
    in proportion to the free pore space; ``darcy`` — pushed across the open faces by
    Darcy's law, by the fluid's pressure and the pores' suction, and through the saturated
    part at once (so a block under deep water soaks faster, and a saturated wall passes
    water under a head); its dry faces seep by Darcy too."""
    absorption_rate: NonNegative | None = None
    """Chance per second that a touching fluid particle is drawn into a dry face."""
    front: Literal["down", "up"] = "down"
    """Which way the wet front of ``wet_front`` in diagnostics.csv travels: down from a
    wetted top (its lowest wet sample) or up from a wetted base (its highest)."""
    motion: list[tuple[float, list[float]]] | None = None
    """A kinematic body: keyframes ``[t, [dx, dy(, dz)]]`` (s, m) of its translation from
    where it is placed, linear between keys and held before the first and after the
    last (static when omitted). The fluid is pushed and dragged by it."""
    dynamic: bool = False
    """A free rigid body (a box) moved by gravity, the water and contacts, heavier by the
    water it holds."""
    density: Positive | None = None
    """The dry solid's bulk density (skeleton mass over total volume), kg/m³ (default:
    the material's)."""
    name: Annotated[str, Field(pattern=r"^[A-Za-z_][A-Za-z0-9_]{0,63}$")] | None = None
    """A dynamic or soft body's name in run.h5 and diagnostics.csv (default
    ``sponge<k>``)."""
    velocity: Vector | None = None
    """A dynamic body's velocity at the start, m/s."""
    friction: NonNegative = 0.5
    """A dynamic body's Coulomb friction against walls and bodies."""
    soft: SoftSpec | None = None
    """A soft body instead of a rigid one: a squeezable sponge (``[porous.soft]``)."""


def porous_name(spec: PorousSpec, index: int) -> str:
    """A dynamic or soft porous body's name (``sponge<index>`` unless named)."""
    return spec.name or f"sponge{index}"


def check_porous(porous: Sequence[PorousSpec], bodies: Sequence[BodySpec], dim: int) -> None:
    """What a ``[[porous]]`` entry must agree with (raises ValueError naming the entry)."""
    for k, spec in enumerate(porous):
        where = f"porous[{k}]"
        if spec.dynamic and (spec.mesh is not None or spec.motion is not None):
            raise ValueError(f"{where}: a dynamic porous body is a box, and moves by "
                             "itself (no mesh, no motion)")
        named = spec.dynamic or spec.soft is not None
        if not named and spec.name is not None:
            raise ValueError(f"{where}: name is for dynamic = true or a soft body")
        if not spec.dynamic and spec.velocity is not None:
            raise ValueError(f"{where}: velocity is for dynamic = true")
        soft = spec.soft
        if soft is None:
            continue
        if spec.dynamic or spec.motion is not None:
            raise ValueError(f"{where}.soft: a soft body is moved by its springs and "
                             "plates, not dynamic = true or a motion")
        if bool(soft.moved) != (soft.moved_by is not None):
            raise ValueError(f"{where}.soft: moved and moved_by go together")
        if set(soft.fixed) & set(soft.moved):
            raise ValueError(f"{where}.soft: a face is fixed or moved, not both")
        flat = [face for face in (*soft.fixed, *soft.moved) if FACES.index(face) >= 2 * dim]
        if flat:
            raise ValueError(f"{where}.soft: face {flat[0]} does not exist in {dim}-D")
        if soft.moved_by is not None:
            plate = next((b for b in bodies if b.name == soft.moved_by), None)
            if plate is None or plate.dynamic or plate.motion is None:
                raise ValueError(f"{where}.soft.moved_by: {soft.moved_by!r} is not a "
                                 "[[bodies]] entry with dynamic = false and a motion")
