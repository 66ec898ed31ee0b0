"""Two-way coupling of porous bodies and an SPH fluid: absorption, transport, dripping.

A world coupling (:class:`motes.world.Coupling`): in its exchange phase, after the fluid
and the porous model stepped to t, for each body:

1. **Absorption.** A fluid particle within ``reach`` of a surface sample whose saturation
   is S is drawn in with chance ``1 − exp(−r (1 − S) Δt)`` (r the material's absorption
   rate): in proportion to the free pore space, never at a saturated face, and only
   while the body as a whole has room for it (its free pore space less the water it
   already buffers: a full sponge under water takes no more). Its whole mass joins the
   sample's water (beyond that sample's room it is buffered and pushes on into the
   body), so the books balance exactly; the particle is removed.
2. **Transport** inside the body for Δt (:meth:`PorousBody.transport`).
3. **Dripping.** A seepage-face sample whose drop holds one fluid particle's mass lets
   a particle go half a spacing below its face, at rest — unless fluid, a wall or another
   body already fills that spot (a face under water or on the floor does not drip; the
   drop's water returns to the pores).

To the fluid the body is a boundary: its samples are the last boundary samples of the
:class:`~motes.sph.SPHFluid` (lattice volumes, like the tank's walls), body after body,
moved with a moving body by the boundary coupling (:class:`motes.coupling.SolidBoundary`);
its drops leave with the velocity of the sample they form under. The momentum of what
comes in and goes out is booked on the body (:meth:`PorousBody.add_inflow`), for a body
that is a rigid body to take (:class:`motes.coupling.Soaking`). Total water — free
(fluid particles), pore, buffered and dripping — is conserved to round-off.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from motes.porous.body import PorousBody
from motes.porous.faces import face_normals
from motes.porous.model import PorousModel
from motes.sph.fluid import SPHFluid
from motes.state import Particles
from motes.world.coupling import Coupling

__all__ = ["Wetting", "column_pressure"]


def column_pressure(position: NDArray[np.float64], mass: NDArray[np.float64],
                    points: NDArray[np.float64], gravity: NDArray[np.float64],
                    spacing: float, density: float) -> NDArray[np.float64]:
    """The hydrostatic pressure at ``points`` (m, dim) of the fluid above them, Pa, (m,).

    The fluid particles (``position`` (n, dim), ``mass`` (n,)) are binned in columns one
    ``spacing`` wide across gravity (which must lie along the last axis); the pressure at
    a point is ``|g|`` times the mass above it in its column over the column's area
    (``ρ0 |g| h`` for a column of water h deep, gaps in it not counted). Quasi-static: a
    splash's dynamic pressure is not in it.
    """
    dim = position.shape[1]
    g = float(np.linalg.norm(gravity))
    if g == 0 or np.count_nonzero(gravity[:-1]) or len(position) == 0:
        return np.zeros(len(points))
    up = -np.sign(gravity[-1])
    cells = np.floor(np.concatenate([position, points])[:, :-1] / spacing).astype(np.int64)
    _, column = np.unique(cells, axis=0, return_inverse=True)
    column = column.reshape(-1)
    mine, theirs = column[: len(position)], column[len(position):]
    height = up * position[:, -1]
    order = np.lexsort((height, mine))  # by column, then upwards
    mine, height, above = mine[order], height[order], np.cumsum(mass[order][::-1])[::-1]
    above = np.append(above, 0.0)  # mass at or above each sorted particle, and none
    # The first particle of the point's column higher than the point.
    key = mine * 4.0 * (np.abs(height).max() + 1.0)
    first = np.searchsorted(key + height, theirs * 4.0 * (np.abs(height).max() + 1.0)
                            + up * points[:, -1], side="right")
    last = np.searchsorted(mine, theirs, side="right")
    held = above[first] - above[last]
    return np.asarray(g * held / spacing ** (dim - 1))


@dataclass(kw_only=True, eq=False)
class Wetting(Coupling):
    """Couples porous bodies to an SPH fluid: water in, through and out of the pores.

    Parameters
    ----------
    fluid : SPHFluid
        The fluid (its spacing, particle mass and solver memory).
    particles : Particles
        The fluid's particles.
    porous : PorousModel
        The bodies.
    seed : int
        Seed of the absorption draws.
    reach : float or None
        Absorption distance from a surface sample's centre, m; None takes the fluid's
        spacing plus half the body's (a particle resting on the face).
    first : int or None
        Index of the first body's first sample among the fluid's boundary samples (the
        bodies' samples follow one another there, in body order); None: they are the
        last ones.
    """

    fluid: SPHFluid
    particles: Particles
    porous: PorousModel
    seed: int = 0
    reach: float | None = None
    first: int | None = None
    name: str = "wetting"
    absorbed: int = field(init=False, default=0)
    dripped: int = field(init=False, default=0)
    _time: float = field(init=False, default=0.0)

    def __post_init__(self) -> None:
        self.bodies: Sequence[PorousBody] = self.porous.bodies
        self._rng = np.random.default_rng(self.seed)
        self._surfaces = [np.flatnonzero(body.surface) for body in self.bodies]
        # Trees in each body's own frame (its rest placement): a moving body is queried
        # at x − displacement and never rebuilt.
        self._trees = [cKDTree(body.rest_position[index])
                       for body, index in zip(self.bodies, self._surfaces, strict=True)]
        self._solids = [cKDTree(body.rest_position) for body in self.bodies]
        samples = self.fluid.boundary_samples
        held = sum(body.n for body in self.bodies)
        first = len(samples) - held if self.first is None else self.first
        self._starts = list(first + np.cumsum([0, *[b.n for b in self.bodies[:-1]]]))
        for body, start in zip(self.bodies, self._starts, strict=True):
            if first < 0 or first + held > len(samples) or not np.allclose(
                    samples[start:start + body.n], body.position):
                raise ValueError("the porous bodies' samples must follow one another "
                                 "among the fluid's boundary samples, in order")
        # Walls and static bodies, which never move (the rigid bodies' samples, after the
        # porous bodies', move).
        still = np.ones(len(samples), dtype=bool)
        for body, start in zip(self.bodies, self._starts, strict=True):
            still[start:start + body.n] = not body.moving
        still[self._starts[-1] + self.bodies[-1].n:] = False
        walls = samples[still]
        self._walls = cKDTree(walls if len(walls) else np.full((1, self.fluid.dim), 1e30))
        self._after = self._starts[-1] + self.bodies[-1].n  # rigid bodies' and cloth's
        for body, start in zip(self.bodies, self._starts, strict=True):
            if body.pressure_faces and not body.moving:
                others = still.copy()
                others[start:start + body.n] = False
                body.closed[...] = self._against(body, samples[others])

    def _against(self, body: PorousBody, solids: NDArray[np.float64]) -> NDArray[np.bool_]:
        """Open faces of a static body that lie against a wall or another solid (a
        solid sample within a fluid spacing of the point half a spacing beyond the face):
        no water crosses them, (n, 2·dim)."""
        closed = np.zeros(body.faces.shape, dtype=bool)
        if len(solids) == 0:
            return closed
        normals = face_normals(body.dim) @ body.rotation.T
        beyond = (body.position[:, None, :] + (0.5 * body.spacing + 0.5 * self.fluid.spacing)
                  * normals[None, :, :])
        distance, _ = cKDTree(solids).query(beyond.reshape(-1, body.dim),
                                            distance_upper_bound=self.fluid.spacing)
        return np.asarray(np.isfinite(distance).reshape(closed.shape) & (body.faces < 0))

    def _near(self, k: int, points: NDArray[np.float64], reach: float, surface: bool
              ) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
        """Distance to and index of body k's nearest (surface) sample within ``reach`` of
        each point (inf where none): in the body's rest frame for a rigid lattice, among
        its samples where they are for a deforming one."""
        body = self.bodies[k]
        if body.deforming:
            index = self._surfaces[k] if surface else slice(None)
            return cKDTree(body.position[index]).query(points, distance_upper_bound=reach)
        tree = self._trees[k] if surface else self._solids[k]
        return tree.query(body.to_rest(points), distance_upper_bound=reach)

    def _outlet_offsets(self, body: PorousBody, index: NDArray[np.int64]
                        ) -> NDArray[np.float64]:
        """Where the drops of samples ``index`` are let go, from their centres, (m, dim):
        a fluid spacing beyond the face they seep from — below a bottom face (along
        gravity), or out of a side face turned with the body."""
        faces = body.seepage
        way = faces.outlet[index] @ body.rotation.T
        g = body.gravity
        if np.any(g):
            way[faces.bottom[index]] = g / np.linalg.norm(g)
        return np.asarray(way * (0.5 * body.spacing + self.fluid.spacing))

    def _reach(self, body: PorousBody) -> float:
        return self.reach if self.reach is not None else (
            self.fluid.spacing + 0.5 * body.spacing)

    def exchange(self, t: float, dt: float) -> bool:
        # The interval from the coupling's own clock: what a resumed run measures too.
        dt, self._time = t - self._time, t
        if dt <= 0:
            return False
        particles = self.particles
        changed = False
        for k, body in enumerate(self.bodies):
            if body.pressure_faces:
                touching = self._press(k, body, particles)
                body.transport(dt)
                changed = self._take(k, body, particles, touching) or changed
            else:
                changed = self._absorb(k, body, particles, dt) or changed
                body.transport(dt)
            changed = self._drip(k, body, particles) or changed
        return changed

    def _press(self, k: int, body: PorousBody, particles: Particles
               ) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """Put the touching fluid's pressure on body k's open faces: each touching
        particle presses on the open face of its nearest surface sample that faces it,
        at the hydrostatic pressure of the water above that face
        (:func:`column_pressure`; the SPH solvers' own pressure is low in the layer next
        to a boundary). Returns the touching particles and their samples."""
        body.wet_pressure[...] = np.nan
        none = np.zeros(0, dtype=np.int64)
        if particles.n == 0:
            return none, none
        distance, nearest = self._near(k, particles.position, self._reach(body), True)
        touching = np.flatnonzero(np.isfinite(distance))
        if touching.size == 0:
            return none, none
        sample = self._surfaces[k][nearest[touching]]
        toward = (particles.position[touching] - body.position[sample]) @ body.rotation
        columns, normals = 2 * body.dim, face_normals(body.dim)
        score = toward @ normals.T  # how far each face (in the rest frame) faces it
        score[body.faces[sample] >= 0] = -np.inf  # only open faces take pressure
        face = np.argmax(score, axis=1)
        key = sample * columns + face
        faces = body.position[sample] + 0.5 * body.spacing * (normals[face] @ body.rotation.T)
        pressure = column_pressure(particles.position, particles.mass, faces, body.gravity,
                                   self.fluid.spacing, self.fluid.rest_density)
        count = np.bincount(key, minlength=body.n * columns)
        total = np.bincount(key, weights=pressure, minlength=body.n * columns)
        pressed = count > 0
        flat = body.wet_pressure.reshape(-1)
        flat[pressed] = total[pressed] / count[pressed]
        return touching, sample

    def _take(self, k: int, body: PorousBody, particles: Particles,
              found: tuple[NDArray[np.int64], NDArray[np.int64]]) -> bool:
        """Deliver the water body k's faces let in as whole touching particles: each sample
        takes as many of the particles pressing on it as its booked intake pays for
        (their mass and momentum join it; the rest of the intake waits, up to two
        particles' worth)."""
        touching, sample = found
        drop = self.fluid.particle_mass
        np.minimum(body.intake, 2 * drop, out=body.intake)
        if touching.size == 0:
            return False
        order = np.argsort(sample, kind="stable")
        touching, sample = touching[order], sample[order]
        first = np.searchsorted(sample, sample, side="left")
        rank = np.arange(sample.size) - first
        paid = rank < np.floor(body.intake[sample] / drop)
        if not paid.any():
            return False
        taken, into = touching[paid], sample[paid]
        mass = particles.mass[taken].copy()
        np.subtract.at(body.intake, into, mass)
        np.maximum(body.intake, 0.0, out=body.intake)
        body.receive(into, mass)
        body.add_inflow(mass, particles.velocity[taken], particles.position[taken])
        dead = np.zeros(particles.n, dtype=bool)
        dead[taken] = True
        particles.remove(dead)
        self.absorbed += int(taken.size)
        return True

    def _absorb(self, k: int, body: PorousBody, particles: Particles, dt: float) -> bool:
        if particles.n == 0 or body.material.absorption_rate == 0:
            return False
        distance, nearest = self._near(k, particles.position, self._reach(body), True)
        touching = np.flatnonzero(np.isfinite(distance))
        if touching.size == 0:
            return False
        sample = self._surfaces[k][nearest[touching]]
        free = 1.0 - body.saturation[sample]
        chance = 1.0 - np.exp(-body.material.absorption_rate * free * dt)
        drawn = self._rng.random(touching.size) < chance
        # As many as the body has room for, in particle order.
        room = float((body.capacity - body.water).sum() - body.buffer.sum() - body.drip.sum())
        drawn[drawn] = np.cumsum(particles.mass[touching[drawn]]) <= room
        if not drawn.any():
            return False
        taken = touching[drawn]
        body.receive(sample[drawn], particles.mass[taken].copy())
        # The water's momentum goes in with it (kept by a carried body's rigid body).
        body.add_inflow(particles.mass[taken], particles.velocity[taken],
                        particles.position[taken])
        dead = np.zeros(particles.n, dtype=bool)
        dead[taken] = True
        particles.remove(dead)
        self.absorbed += int(drawn.sum())
        return True

    def _drip(self, k: int, body: PorousBody, particles: Particles) -> bool:
        drop = self.fluid.particle_mass
        ready = np.flatnonzero(body.drip >= drop)
        if ready.size == 0:
            return False
        # A face under water, or resting on a wall or another body, does not drip: its
        # drop goes back into the pores.
        offsets = self._outlet_offsets(body, ready)
        outlets = body.position[ready] + offsets
        distance, _ = self._walls.query(outlets,
                                        distance_upper_bound=self.fluid.spacing)
        blocked = np.isfinite(distance)
        for j, other in enumerate(self.bodies):
            if other.moving:  # not in the walls' tree
                distance, _ = self._near(j, outlets, self.fluid.spacing, False)
                blocked |= np.isfinite(distance)
        moving = self.fluid.boundary_samples[self._after:]
        if len(moving):  # inside a rigid body (a plate it rests on) or through a cloth
            distance, _ = cKDTree(moving).query(outlets, distance_upper_bound=self.fluid.spacing)
            blocked |= np.isfinite(distance)
        if particles.n:
            # Under pressure drops stream: the one before need only have moved half a
            # spacing on (elsewhere a drop waits for room, and a face under water holds).
            gap = self.fluid.spacing * (0.5 if body.pressure_faces else 1.0)
            distance, _ = cKDTree(particles.position).query(outlets, distance_upper_bound=gap)
            blocked |= np.isfinite(distance)
        if blocked.any():
            body.receive(ready[blocked], body.drip[ready[blocked]].copy())
            body.drip[ready[blocked]] = 0.0
            ready, offsets = ready[~blocked], offsets[~blocked]
        if ready.size == 0:
            return False
        body.drip[ready] -= drop
        colors = ({"color": np.full((ready.size, 3), (0.25, 0.55, 0.95))}
                  if "color" in particles.field_names else {})
        # A drop leaves with the velocity of the sample it forms under (v + ω × r of a
        # carried body), and takes that momentum from the body's books.
        velocity, where = body.velocity[ready], body.position[ready] + offsets
        if body.pressure_faces:  # pushed out at the flux's speed
            way = offsets / np.linalg.norm(offsets, axis=1, keepdims=True)
            velocity = velocity + way * body.outflow_speed[ready, None]
        particles.add(where, velocity, drop, **colors)
        body.add_inflow(np.full(ready.size, -drop), velocity, where)
        self.dripped += int(ready.size)
        return True

    def water(self) -> dict[str, float]:
        """The water books, kg (kg/m in 2-D): free, absorbed, buffered and total."""
        free = float(self.particles.mass.sum())
        held = self.porous.water()
        absorbed, buffered = held["absorbed_water"], held["buffered_water"]
        return {"free_water": free, "absorbed_water": absorbed, "buffered_water": buffered,
                "total_water": free + absorbed + buffered}

    def books(self) -> dict[str, float]:
        """Fluid particles absorbed and dripped so far, and the water books."""
        return {"absorbed_particles": self.absorbed, "dripped_particles": self.dripped,
                **self.water()}

    def state_dict(self) -> dict[str, Any]:
        return {"time": self._time, "absorbed": self.absorbed, "dripped": self.dripped,
                "rng": self._rng.bit_generator.state}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self._time = float(state["time"])
        self.absorbed, self.dripped = int(state["absorbed"]), int(state["dripped"])
        self._rng.bit_generator.state = state["rng"]
