"""What fills a region of a fluid scene: a box, or a closed triangle mesh."""

from __future__ import annotations

from typing import ClassVar

from pydantic import Field

from motes.scene.common import Positive, Strict, Vector

__all__ = ["BoxOrMesh"]


class BoxOrMesh(Strict):
    """A box (``lower``, ``upper``) or a closed mesh (``mesh``, ``scale``, ``offset``): one
    of them (the scene checks which)."""

    vector_fields: ClassVar[tuple[str, ...]] = ("lower", "upper", "velocity")
    lower: Vector | None = None
    """Lower corner of a box, m."""
    upper: Vector | None = None
    """Upper corner of a box, m."""
    mesh: str | None = None
    """A closed OBJ or PLY mesh instead of a box (relative paths: from the scene file)."""
    scale: Positive = 1.0
    """Mesh scale factor."""
    offset: list[float] = Field(default_factory=lambda: [0.0, 0.0, 0.0])
    """Mesh translation, m."""
