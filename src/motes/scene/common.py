"""What every scene kind shares: the strict base table, value types, the simulation,
camera and render tables, and :class:`SceneBase`.

Every table forbids unknown keys, numbers must be finite, and ranges are checked where
the value is declared, so a scene that validates can be built.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from motes.ode.registry import METHODS

if TYPE_CHECKING:
    from motes.scene.built import BuiltScene

__all__ = [
    "BYTES_PER_PARTICLE",
    "MAX_STEPS_PER_FRAME",
    "PARTICLE_BUDGET_BYTES",
    "CameraSettings",
    "Color",
    "ItemError",
    "NonNegative",
    "Positive",
    "RenderSettings",
    "SceneBase",
    "SimulationSettings",
    "Strict",
    "Unit",
    "Vector",
    "check_budget",
    "check_steps_per_frame",
]

PARTICLE_BUDGET_BYTES = 8 * 2**30
"""Largest state a scene may ask for (8 GiB): a count above this is refused up front."""

BYTES_PER_PARTICLE = 8 * (2 * 3 + 1 + 3 + 1) + 8
"""Position, velocity, mass, colour, size (float64) and id (int64)."""


MAX_STEPS_PER_FRAME = 10_000_000
"""Most steps a frame may take: a step so small that a frame needs more is a typo (1e-10
for 1e-4), and would run for days before the first frame."""


def check_steps_per_frame(key: str, step: float, fps: float) -> None:
    """Refuse a fixed step that would take more than :data:`MAX_STEPS_PER_FRAME` a frame."""
    steps = 1.0 / (fps * step)
    if steps > MAX_STEPS_PER_FRAME:
        raise ValueError(f"{key} = {step:g} s takes {steps:.2g} steps a frame at {fps:g} fps "
                         f"(more than {MAX_STEPS_PER_FRAME:,}); raise it")


class ItemError(ValueError):
    """A cross-reference problem of one scene item, raised by a scene-level check with the
    item's key path (``("particles", 0, "counts")``) so the error names its file line."""

    def __init__(self, loc: tuple[str | int, ...], message: str) -> None:
        super().__init__(message)
        self.loc = loc


def check_budget(count: int) -> None:
    """Refuse a particle count whose state would not fit the budget."""
    if count * BYTES_PER_PARTICLE > PARTICLE_BUDGET_BYTES:
        raise ValueError(
            f"{count} particles need {count * BYTES_PER_PARTICLE / 2**30:.1f} GiB, over the "
            f"{PARTICLE_BUDGET_BYTES / 2**30:.0f} GiB budget"
        )


class Strict(BaseModel):
    """Base of every scene table: unknown keys and non-finite numbers are errors."""

    model_config = ConfigDict(
        extra="forbid", allow_inf_nan=False, frozen=True, use_attribute_docstrings=True
    )


Vector = Annotated[list[float], Field(min_length=2, max_length=3)]
"""A point or direction with one entry per axis (the scene's ``dim``)."""
Color = Annotated[list[Annotated[float, Field(ge=0.0, le=1.0)]], Field(min_length=3, max_length=3)]
"""Linear RGB in [0, 1]."""
Positive = Annotated[float, Field(gt=0.0)]
NonNegative = Annotated[float, Field(ge=0.0)]
Unit = Annotated[float, Field(ge=0.0, le=1.0)]


class SimulationSettings(Strict):
    """``[simulation]``: the integrator and the frame schedule."""

    method: str = Field("rk4", description="Integrator name: " + ", ".join(METHODS))
    dt: Positive | None = Field(None, description="Step size, s (first step for rk45/bs23).")
    rtol: Positive = Field(1e-6, description="Relative tolerance of adaptive methods.")
    atol: Positive = Field(1e-9, description="Absolute tolerance of adaptive methods.")
    fps: Annotated[float, Field(gt=0.0, le=1000.0)] = Field(30.0, description="Frames per second.")
    frames: Annotated[int, Field(ge=1, le=1_000_000)] = Field(90, description="Frames to run.")
    checkpoint_every: Annotated[int, Field(ge=1)] = Field(
        30, description="Write checkpoint.h5 every this many frames (and at the end)."
    )

    @model_validator(mode="after")
    def _method_and_step(self) -> SimulationSettings:
        if self.method not in METHODS:
            raise ValueError(f"unknown method {self.method!r}; allowed: {', '.join(METHODS)}")
        if self.dt is None and not METHODS[self.method].adaptive:
            raise ValueError(f"method {self.method!r} is fixed-step and needs dt")
        if self.dt is not None and not METHODS[self.method].adaptive:
            check_steps_per_frame("dt", self.dt, self.fps)
        return self


class CameraSettings(Strict):
    """``[render.camera]``: omitted values are framed from the scene's bounds."""

    projection: Literal["perspective", "orthographic"] | None = Field(
        None, description="Default: orthographic for 2-D scenes, perspective for 3-D."
    )
    position: Vector | None = None
    target: Vector | None = None
    up: Vector | None = None
    fov: Annotated[float, Field(gt=1.0, lt=179.0)] = Field(40.0, description="Vertical, degrees.")


class RenderSettings(Strict):
    """``[render]``: how frames look."""

    mode: Literal["shaded", "spheres", "additive", "alpha"] = "shaded"
    """shaded: surfaces where the run has them (3-D: the fluid as water, cloth as sheets,
    bodies by their meshes, the tank's floor and far walls) and lit spheres for the rest;
    spheres: every particle a lit sphere; additive: Reeves' point lights; alpha: smoke."""
    width: Annotated[int, Field(ge=16, le=8192, multiple_of=2)] = 960
    """Image width, pixels (even, for H.264)."""
    height: Annotated[int, Field(ge=16, le=8192, multiple_of=2)] = 540
    """Image height, pixels (even)."""
    background: Color = Field(default_factory=lambda: [0.05, 0.06, 0.08])
    """Linear RGB in [0, 1]."""
    color_by: str = Field("color", description="'color' or the name of a per-particle field.")
    colormap: str = "viridis"
    """Matplotlib colormap for color_by fields."""

    @field_validator("colormap")
    @classmethod
    def _known_colormap(cls, name: str) -> str:
        from matplotlib import colormaps

        if name not in colormaps:
            raise ValueError(f"unknown colormap {name!r} (see matplotlib.colormaps)")
        return name
    radius_scale: Positive = 1.0
    """Multiplies every particle's radius."""
    exposure: Positive = 1.0
    """Brightness factor before clamping."""
    tonemap: Literal["clip", "hue"] = "clip"
    """Light brighter than 1: ``clip`` each channel (overlapping colours burn to white, as
    Reeves' fire does), or ``hue``: scale the pixel by its brightest channel, so a dense
    burst keeps its colour."""
    camera: CameraSettings = CameraSettings()


class SceneBase(Strict):
    """Keys every scene has."""

    model: str = "particles"
    """Which kind of scene this is."""
    name: str = Field("scene", min_length=1, max_length=80,
                      pattern=r"^[A-Za-z0-9_][A-Za-z0-9_.-]*$")
    """Used for the default output folder motes-out/<name> (letters, digits, ``_ . -``; not
    starting with a dot, so never ``.`` or ``..``)."""
    description: str = ""
    """One line, shown by motes scenes."""
    seed: Annotated[int, Field(ge=0, lt=2**63)] = 0
    """Seed of the random generator used when particles are created."""
    render: RenderSettings = RenderSettings()

    def particle_count(self) -> int:
        """Particles the scene starts with (emitters and inflows add more later)."""
        return 0

    def build(self) -> BuiltScene:
        """The world this scene describes, ready to run (each kind builds its own)."""
        raise NotImplementedError(f"scene kind {self.model!r} has no builder")
