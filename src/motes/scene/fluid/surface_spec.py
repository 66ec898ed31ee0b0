"""``[surface]`` in ``model = "fluid"`` scenes: mesh the fluid's surface while it runs."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from motes.scene.common import Strict

__all__ = ["SurfaceSpec"]


class SurfaceSpec(Strict):
    """``[surface]``: every frame's fluid surface is written to ``OUT/surface/NNNNNN.ply``
    as the run goes (as ``motes mesh`` would write it afterwards: the same meshes, byte for
    byte, on a resume too); movies and USD exports then read them instead of meshing again.
    3-D only."""

    kernel: Literal["anisotropic", "isotropic"] = "anisotropic"
    """Yu & Turk's anisotropic kernels, or splashsurf's spheres (docs/surface.md)."""
    resolution: Annotated[float, Field(ge=0.1, le=4.0)] = 0.75
    """Marching-cubes cell in particle radii (smaller is finer)."""
