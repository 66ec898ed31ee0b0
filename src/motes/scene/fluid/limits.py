"""What a fluid scene would cost, checked before any work: particles against the memory
budget, steps against the frame's step limit, and blocks that overlap."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

from motes.scene.common import ItemError, check_budget, check_steps_per_frame

if TYPE_CHECKING:
    from motes.scene.fluid.schema import FluidBlockSpec, FluidScene

__all__ = ["box_count", "check_cost", "check_overlaps"]


def box_count(blocks: Sequence[FluidBlockSpec], spacing: float) -> int:
    """Fluid particles of the box blocks (the length of their lattices,
    :func:`motes.sph.fluid_block`), counted without allocating them."""

    def cells(lo: float, hi: float) -> int:
        count = (hi - 1e-9 * spacing - lo - 0.5 * spacing) / spacing
        return 10**18 if not count < 1e18 else max(0, math.ceil(count))  # inf, nan too

    return sum(math.prod(cells(lo, hi) for lo, hi in zip(b.lower, b.upper, strict=True))
               for b in blocks if b.lower is not None and b.upper is not None)


def check_overlaps(blocks: Sequence[FluidBlockSpec], spacing: float) -> None:
    """Refuse box blocks that overlap by more than half a spacing on every axis: their
    particles would sit on top of each other (each step then took seconds)."""
    boxed = [(k, b) for k, b in enumerate(blocks) if b.lower is not None and b.upper is not None]
    for i, (a, one) in enumerate(boxed):
        for b, other in boxed[i + 1:]:
            assert one.lower and one.upper and other.lower and other.upper
            overlap = [min(h1, h2) - max(l1, l2) for l1, h1, l2, h2 in zip(
                one.lower, one.upper, other.lower, other.upper, strict=True)]
            if min(overlap) > 0.5 * spacing:
                raise ItemError(("blocks", b), f"overlaps blocks[{a}] (by "
                                f"{', '.join(f'{v:.3g}' for v in overlap)} m): their "
                                "particles would sit on top of each other; make them "
                                "touch, or one block")


def check_cost(scene: FluidScene) -> None:
    """Refuse a largest step that needs more steps a frame than the limit, and a fluid
    whose particles and tank-wall samples (two layers) exceed the memory budget."""
    run, spacing = scene.simulation, scene.fluid.spacing
    try:
        check_steps_per_frame("max_step", run.max_step, run.fps)
    except ValueError as error:
        raise ItemError(("simulation", "max_step"), str(error)) from None
    walls = 0.0
    if scene.container is not None:
        extent = [(hi - lo) / spacing for lo, hi in zip(scene.container.lower,
                                                        scene.container.upper, strict=True)]
        walls = 2 * 2 * sum(math.prod(extent[:axis] + extent[axis + 1:])
                            for axis in range(scene.dim))
        walls = walls if walls < 1e18 else 1e18  # inf and nan too
    try:
        check_budget(int(min(box_count(scene.blocks, spacing) + walls, 2**62)))
    except ValueError as error:
        raise ItemError(("fluid", "spacing"), f"{error} (fluid and tank walls at spacing "
                                              f"{spacing:g} m)") from None
