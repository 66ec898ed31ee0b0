"""Fused explicit Runge–Kutta steps for particle systems whose forces are all pointwise.

Every stage of every particle runs in one compiled loop while the particle is in cache
(:mod:`motes.particles.fused_source`, built by :func:`motes.particles.fused_modules.fused_kernel`);
the result equals the stage-by-stage step to round-off.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from numpy.typing import NDArray

from motes.forces.base import Force
from motes.forces.pointwise import PointwiseForce, pack_parameters
from motes.ode.tableau import ButcherTableau
from motes.particles.fused_modules import fused_kernel

if TYPE_CHECKING:
    from motes.particles.system import ParticleSystem

__all__ = ["PointwisePlan", "explicit_rk_step", "pointwise_plan"]

PointwisePlan = tuple[tuple[Any, ...], NDArray[np.float64], NDArray[np.int64]]
"""Kernels, packed parameters and offsets of a system whose forces are all pointwise."""


def pointwise_plan(forces: Sequence[Force]) -> PointwisePlan | None:
    """The fused kernels' plan when every force is pointwise, else None."""
    if not all(isinstance(force, PointwiseForce) for force in forces):
        return None
    pointwise = cast(list[PointwiseForce], list(forces))
    params, offsets = pack_parameters(pointwise)
    # Read the kernel off the class: a Numba dispatcher read through an instance binds to
    # it like a method, and a new object each time defeats the kernel cache.
    kernels = tuple(type(f).pointwise_kernel for f in pointwise)
    return kernels, params, offsets


def explicit_rk_step(
    system: ParticleSystem,
    tableau: ButcherTableau,
    t: float,
    y: NDArray[np.float64],
    dt: float,
    out: NDArray[np.float64],
) -> NDArray[np.float64] | None:
    """Take a whole explicit Runge–Kutta step in one fused kernel, if possible.

    Possible when every force is pointwise (:mod:`motes.forces.pointwise`): then
    ``y + dt Σ b_i k_i`` is written and the array holding it returned; otherwise nothing
    is done and None returned, and the stepper evaluates stage by stage. Where ``y`` is
    the particles' own state the result overwrites it: a chunk of particles reads only
    its own part of ``y``, all its stages before its one write, so doing the step in place
    is the same arithmetic — and saves writing the step to ``out`` and copying it back,
    a third of the memory traffic of a 10⁶-particle step.
    """
    if system.fused_plan is None or system.pinned is not None or system.constraints is not None:
        return None
    kernels, params, offsets = system.fused_plan
    kernel = fused_kernel(tableau, kernels, system.particles.dim)
    target = y if system.particles.holds_state(y) else out
    kernel(y, system.particles.n, t, dt, system.particles.mass, params, offsets, target)
    return target
