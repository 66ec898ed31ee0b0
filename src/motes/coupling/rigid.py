"""Two-way coupling of rigid bodies and an SPH fluid (Akinci et al. 2012, *Versatile
rigid-fluid coupling for incompressible SPH*).

The bodies' boundary samples are moved with them before every fluid step (by the
:class:`~motes.coupling.SolidBoundary` coupling), so the fluid is pushed by them and its
density and divergence terms see their velocities; right after the fluid step this
coupling hands the bodies the pressure and friction forces the fluid put on each of their
samples — pair by pair minus what the samples did to the fluid, so the two are equal and
opposite and fluid plus bodies keep their momentum — as loads at the samples (force and
torque) for the step the bodies take next. Before every fluid step it also tells the fluid
which samples belong to free bodies and how those move under an impulse
(:class:`~motes.geometry.FreeBodies`), so a solver that couples strongly (DFSPH) moves the
bodies with the pressure it solves for (Gissler et al. 2019).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from motes.geometry.samples import FreeBodies
from motes.rigid.bodies import RigidBodies
from motes.sph.model import FluidModel
from motes.world.coupling import Coupling

__all__ = ["RigidFluid"]


class RigidFluid(Coupling):
    """Pressure and viscous forces of an SPH fluid on rigid bodies.

    Parameters
    ----------
    fluid : FluidModel
    bodies : RigidBodies
    starts : sequence of int
        Index of each body's first sample among the fluid's boundary samples.
    sizes : sequence of int, optional
        How many samples each body has there (default: its own samples; a porous body
        that is a rigid body is seen through the porous body's samples instead).
    """

    name = "rigid-fluid"

    def __init__(self, fluid: FluidModel, bodies: RigidBodies, starts: Sequence[int],
                 sizes: Sequence[int] | None = None) -> None:
        if sizes is None:
            sizes = [len(rest) for rest in bodies.samples]
        if len(starts) != bodies.count() or len(sizes) != bodies.count():
            raise ValueError("every body needs boundary samples and a start among the "
                             "fluid's")
        self.fluid, self.bodies = fluid, bodies
        self.runs = [(int(start), int(size)) for start, size in zip(starts, sizes,
                                                                    strict=True)]
        self.impulse = np.zeros(bodies.dim)

    def publish(self, t: float) -> None:
        self.fluid.fluid.free_bodies = self.free_bodies(t)

    def free_bodies(self, t: float) -> FreeBodies | None:
        """The bodies moving by themselves at ``t`` and their samples among the fluid's."""
        bodies, dim = self.bodies, self.bodies.dim
        free = [int(k) for k in np.flatnonzero(bodies.free(t))]
        if not free:
            return None
        sample = [np.arange(self.runs[k][0], self.runs[k][0] + self.runs[k][1]) for k in free]
        centre = np.zeros((len(free), 3))
        centre[:, :dim] = bodies.position[free]
        inverse_inertia = np.zeros((len(free), 3, 3))
        acceleration = np.zeros((len(free), 3))
        acceleration[:, :dim] = bodies.gravity
        for row, k in enumerate(free):
            if dim == 2:
                inverse_inertia[row, 2, 2] = 1.0 / float(bodies.world_inertia(k))
            else:
                inverse_inertia[row] = np.linalg.inv(bodies.world_inertia(k))
        return FreeBodies(sample=np.concatenate(sample),
                          owner=np.repeat(np.arange(len(free)), [len(s) for s in sample]),
                          centre=centre, inverse_mass=1.0 / bodies.mass_of[free],
                          inverse_inertia=inverse_inertia, acceleration=acceleration)

    def after(self, model: Any, t: float, dt: float) -> None:
        if model is not self.fluid:
            return
        hood = self.fluid.fluid.neighbourhood
        if hood is None:
            return
        forces = (self.fluid.pressure.boundary_forces(hood)
                  + self.fluid.fluid.viscous_boundary_forces())
        dim, n = self.bodies.dim, hood.n
        owner, force, point = [], [], []
        for body, (start, size) in enumerate(self.runs):
            owner.append(np.full(size, body))
            force.append(forces[start:start + size, :dim])
            point.append(hood.position[n + start:n + start + size, :dim])
        total = np.concatenate(force)
        self.bodies.add_loads(np.concatenate(owner), total, np.concatenate(point))
        self.impulse += dt * total.sum(axis=0)

    def books(self) -> dict[str, float]:
        """Momentum handed from the fluid to the bodies so far, per axis, kg m/s."""
        return {f"impulse_{'xyz'[k]}": float(v) for k, v in enumerate(self.impulse)}

    def state_dict(self) -> dict[str, Any]:
        return {"impulse": self.impulse.copy()}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.impulse = np.asarray(state["impulse"], dtype=np.float64).copy()
