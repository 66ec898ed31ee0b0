"""Contacts of rigid bodies with fixed half-spaces (floor, tank walls) and with each other:
impulses with restitution and Coulomb friction, by sequential impulses (Guendelman,
Bridson & Fedkiw 2003, *Nonconvex rigid bodies with stacking*; Catto 2005, *Iterative
dynamics with temporal coherence*).

A body meets the world through its shape's hull points, each with a margin (a box's
corners with none, a ball's centre with its radius: :mod:`motes.rigid.shapes`). After the
step's velocity update, each hull point behind a wall or another body's surface, or that
would reach it within the step (a speculative contact: a resting point may close its gap
exactly and never passes through, so nothing has to lift it afterwards and feed it
energy), gets a normal impulse that stops it, or reverses it with restitution ``e`` when
it would leave faster than gravity adds in one step (slower contacts are resting:
``e = 0``, so a body at rest stays at rest), and a tangential impulse up to ``μ`` times the
normal one. The sweeps over all contacts run in :func:`motes.rigid._kernels.sequential_impulses`.
After the positions move, bodies still overlapping a wall or each other are pushed apart.

Two bodies in contact use the larger restitution and the geometric mean of their
frictions (as Box2D does); a wall uses its own values where it has them, else the body's.
Everything here is 3-D; 2-D bodies are embedded with z = 0 and ω along z.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motes.rigid import _kernels
from motes.rigid.shapes import Shape

__all__ = ["BodyFrames", "ContactCache", "Wall", "resolve_contacts", "separate"]

BAUMGARTE = 0.2
"""Fraction of an overlap between two bodies the contact velocity removes per step (Baumgarte
stabilisation; walls instead put a body back on them at once)."""


@dataclass(frozen=True)
class Wall:
    """A fixed half-space ``(x − point)·normal ≥ 0`` bodies stay in.

    Parameters
    ----------
    point : array_like, shape (d,)
        A point on the wall, m.
    normal : array_like, shape (d,)
        Towards the side bodies stay on (normalised here).
    restitution : float or None
        Coefficient of restitution in [0, 1] (None: the body's).
    friction : float or None
        Coulomb friction coefficient ≥ 0 (None: the body's).
    """

    point: NDArray[np.float64]
    normal: NDArray[np.float64]
    restitution: float | None = None
    friction: float | None = None

    @classmethod
    def make(cls, point: ArrayLike, normal: ArrayLike, restitution: float | None = None,
             friction: float | None = None) -> Wall:
        """A wall with its normal normalised and its parameters checked."""
        n = np.asarray(normal, dtype=np.float64)
        length = float(np.linalg.norm(n))
        if not length > 0:
            raise ValueError("a wall's normal must not be zero")
        if (restitution is not None and not 0.0 <= restitution <= 1.0) or (
                friction is not None and friction < 0):
            raise ValueError("a wall needs restitution in [0, 1] and friction ≥ 0")
        return cls(point=np.asarray(point, dtype=np.float64), normal=n / length,
                   restitution=restitution, friction=friction)


@dataclass
class BodyFrames:
    """Where every body is and how it moves, embedded in 3-D, for the contact solver.

    Attributes
    ----------
    position : ndarray, shape (k, 3)
        Centres of mass, m.
    rotation : ndarray, shape (k, 3, 3)
        Body-to-world rotations.
    velocity, omega : ndarray, shape (k, 3)
        Linear (m/s) and angular (rad/s, world frame) velocities; updated in place.
    inverse_mass : ndarray, shape (k,)
        1/kg; 0 for bodies that are not dynamic.
    inverse_inertia : ndarray, shape (k, 3, 3)
        World-frame inverse inertia, 1/(kg m²); 0 for bodies that are not dynamic.
    restitution, friction : ndarray, shape (k,)
    """

    position: NDArray[np.float64]
    rotation: NDArray[np.float64]
    velocity: NDArray[np.float64]
    omega: NDArray[np.float64]
    inverse_mass: NDArray[np.float64]
    inverse_inertia: NDArray[np.float64]
    restitution: NDArray[np.float64]
    friction: NDArray[np.float64]

    @classmethod
    def embed(cls, position: NDArray[np.float64], velocity: NDArray[np.float64],
              rotation: NDArray[np.float64], angular_velocity: NDArray[np.float64],
              inertia: list[Any], mass: NDArray[np.float64], dynamic: NDArray[np.bool_], *,
              restitution: NDArray[np.float64], friction: NDArray[np.float64]) -> BodyFrames:
        """Bodies of a 2-D or 3-D world in 3-D: positions and velocities (k, d), rotations
        (k, d, d), angular velocities (k,) in 2-D or (k, 3), body-frame inertias (floats
        in 2-D, (3, 3) in 3-D), masses (k,); bodies that are not dynamic get infinite
        mass."""
        count, dim = position.shape
        pad = 3 - dim
        turn = np.tile(np.eye(3), (count, 1, 1))
        turn[:, :dim, :dim] = rotation
        omega = np.zeros((count, 3))
        inverse_inertia = np.zeros((count, 3, 3))
        for k in range(count):
            if dim == 2:
                omega[k, 2] = angular_velocity[k]
                inverse_inertia[k, 2, 2] = 1.0 / float(inertia[k])
            else:
                omega[k] = angular_velocity[k]
                inverse_inertia[k] = turn[k] @ np.linalg.inv(inertia[k]) @ turn[k].T
        inverse_inertia[~dynamic] = 0.0
        return cls(position=np.pad(position, ((0, 0), (0, pad))), rotation=turn,
                   velocity=np.pad(velocity, ((0, 0), (0, pad))), omega=omega,
                   inverse_mass=np.where(dynamic, 1.0 / mass, 0.0),
                   inverse_inertia=inverse_inertia, restitution=restitution,
                   friction=friction)


def _embed(points: NDArray[np.float64]) -> NDArray[np.float64]:
    if points.shape[-1] == 3:
        return points
    return np.concatenate([points, np.zeros((*points.shape[:-1], 1))], axis=-1)


@dataclass
class ContactCache:
    """Each contact's accumulated impulses at the end of a step, to start the next from
    (a warm start), keyed by (body, what it touches: another body k ≥ 0 or wall −1 − w,
    hull point).

    Attributes
    ----------
    keys : ndarray, shape (c, 3), int64
    normal : ndarray, shape (c,)
        N s.
    tangent : ndarray, shape (c, 3)
        N s.
    """

    keys: NDArray[np.int64]
    normal: NDArray[np.float64]
    tangent: NDArray[np.float64]

    @classmethod
    def empty(cls) -> ContactCache:
        return cls(keys=np.zeros((0, 3), dtype=np.int64), normal=np.zeros(0),
                   tangent=np.zeros((0, 3)))


@dataclass
class _Contacts:
    """Contacts found for one step (arrays over contacts, in pieces)."""

    a: list[int] = field(default_factory=list)
    b: list[int] = field(default_factory=list)
    keys: list[NDArray[np.int64]] = field(default_factory=list)
    ra: list[NDArray[np.float64]] = field(default_factory=list)
    rb: list[NDArray[np.float64]] = field(default_factory=list)
    n: list[NDArray[np.float64]] = field(default_factory=list)
    depth: list[NDArray[np.float64]] = field(default_factory=list)
    approach: list[NDArray[np.float64]] = field(default_factory=list)
    restitution: list[NDArray[np.float64]] = field(default_factory=list)
    friction: list[NDArray[np.float64]] = field(default_factory=list)

    def add(self, a: int, b: int, tag: int, near: NDArray[np.bool_],
            ra: NDArray[np.float64], rb: NDArray[np.float64], n: NDArray[np.float64],
            depth: NDArray[np.float64], approach: NDArray[np.float64], restitution: float,
            friction: float) -> None:
        """The hull points ``near`` of body a touching b (tag: b, or −1 − w for wall w),
        with the per-point arrays over all of a's hull points."""
        points = np.flatnonzero(near)
        count = len(points)
        self.a += [a] * count
        self.b += [b] * count
        self.keys.append(np.column_stack([np.full(count, a), np.full(count, tag), points]))
        self.ra.append(ra[near])
        self.rb.append(rb[near])
        self.n.append(n[near])
        self.depth.append(depth[near])
        self.approach.append(approach[near])
        self.restitution.append(np.full(count, restitution))
        self.friction.append(np.full(count, friction))


def _hull_world(frames: BodyFrames, shapes: list[Shape | None], body: int
                ) -> tuple[NDArray[np.float64], float]:
    shape = shapes[body]
    assert shape is not None
    points, margin = shape.hull()
    return _embed(points) @ frames.rotation[body].T, margin


def _approach(frames: BodyFrames, a: int, b: int, ra: NDArray[np.float64],
              rb: NDArray[np.float64], n: NDArray[np.float64]) -> NDArray[np.float64]:
    """Normal velocity of a's points relative to b's (−1: a wall), (c,)."""
    relative = frames.velocity[a] + np.cross(frames.omega[a], ra)
    if b >= 0:
        relative = relative - frames.velocity[b] - np.cross(frames.omega[b], rb)
    return np.einsum("ij,ij->i", relative, n)


def _against_walls(frames: BodyFrames, shapes: list[Shape | None], walls: list[Wall],
                   dt: float, found: _Contacts) -> None:
    for body, shape in enumerate(shapes):
        if shape is None or frames.inverse_mass[body] == 0.0:
            continue
        arms, margin = _hull_world(frames, shapes, body)
        for index, wall in enumerate(walls):
            n = _embed(wall.normal)
            points = frames.position[body] + arms - margin * n
            depth = (points - _embed(wall.point)) @ n
            contact_arms = arms - margin * n
            normal = np.broadcast_to(n, contact_arms.shape)
            approach = _approach(frames, body, -1, contact_arms, contact_arms, normal)
            near = (depth <= 1e-12) | (depth + dt * approach < 0)
            if near.any():
                found.add(body, -1, -1 - index, near, contact_arms, contact_arms, normal,
                          depth, approach,
                          frames.restitution[body] if wall.restitution is None
                          else wall.restitution,
                          frames.friction[body] if wall.friction is None else wall.friction)


def _against(frames: BodyFrames, shapes: list[Shape | None], a: int, b: int, dt: float,
             found: _Contacts) -> None:
    """a's hull points against b's surface."""
    shape_b = shapes[b]
    assert shape_b is not None
    arms, margin = _hull_world(frames, shapes, a)
    points = frames.position[a] + arms
    local = (points - frames.position[b]) @ frames.rotation[b]
    dim = shape_b.dim
    toward = (frames.position[a] - frames.position[b]) @ frames.rotation[b]
    phi, normal_local = shape_b.distance(local[:, :dim], toward[:dim])
    n = _embed(normal_local) @ frames.rotation[b].T  # from b towards a
    depth = phi - margin
    contact = points - margin * n
    ra, rb = contact - frames.position[a], contact - frames.position[b]
    approach = _approach(frames, a, b, ra, rb, n)
    near = (depth <= 1e-12) | (depth + dt * approach < 0)
    if near.any():
        found.add(a, b, b, near, ra, rb, n, depth, approach,
                  max(frames.restitution[a], frames.restitution[b]),
                  float(np.sqrt(frames.friction[a] * frames.friction[b])))


def _pairs(frames: BodyFrames, shapes: list[Shape | None], dt: float
           ) -> list[tuple[int, int]]:
    """Body pairs whose bounding balls come within a step's travel of each other."""
    shaped = [k for k, s in enumerate(shapes) if s is not None]
    pairs = []
    for index, a in enumerate(shaped):
        for b in shaped[index + 1:]:
            if frames.inverse_mass[a] == 0.0 and frames.inverse_mass[b] == 0.0:
                continue
            sa, sb = shapes[a], shapes[b]
            assert sa is not None and sb is not None
            gap = float(np.linalg.norm(frames.position[a] - frames.position[b])) - (
                sa.reach() + sb.reach())
            speed = float(np.linalg.norm(frames.velocity[a] - frames.velocity[b])
                          + np.linalg.norm(frames.omega[a]) * sa.reach()
                          + np.linalg.norm(frames.omega[b]) * sb.reach())
            if gap < dt * speed + 1e-12:
                pairs.append((a, b))
    return pairs


def resolve_contacts(frames: BodyFrames, shapes: list[Shape | None], walls: list[Wall],
                     resting_speed: float, dt: float, cache: ContactCache | None = None,
                     iterations: int = 32) -> ContactCache:
    """Impulses at every contact, applied to ``frames.velocity`` and ``frames.omega``,
    warm-started from ``cache``; returns this step's cache."""
    found = _Contacts()
    _against_walls(frames, shapes, walls, dt, found)
    for a, b in _pairs(frames, shapes, dt):
        # Each body's hull against the other's surface; a fixed one's hull is not needed
        # (a contact needs a dynamic a).
        if frames.inverse_mass[a] > 0:
            _against(frames, shapes, a, b, dt, found)
        if frames.inverse_mass[b] > 0:
            _against(frames, shapes, b, a, dt, found)
    if not found.a:
        return ContactCache.empty()
    first, second = np.array(found.a, dtype=np.int64), np.array(found.b, dtype=np.int64)
    keys = np.concatenate(found.keys)
    ra, rb, n = (np.concatenate(x) for x in (found.ra, found.rb, found.n))
    depth, approach = np.concatenate(found.depth), np.concatenate(found.approach)
    restitution, friction = np.concatenate(found.restitution), np.concatenate(found.friction)
    # Restitution from the approach speed before any impulse; a bounce that would leave
    # slower than gravity adds in one step is a resting contact (else e applied to a speed
    # that includes this step's gravity hops for ever at e g dt / (1 − e)), which may
    # close its gap within the step, no more; two bodies that overlap move apart at a
    # fraction of the overlap a step.
    bounce = -restitution * approach > resting_speed
    closing = np.where(depth > 0, -depth,
                       np.where(second >= 0, -BAUMGARTE * depth, 0.0)) / dt
    target = np.where(bounce, -restitution * approach, closing)
    normal_total, tangent_total = np.zeros(len(first)), np.zeros((len(first), 3))
    if cache is not None and len(cache.keys):
        index = {tuple(key): k for k, key in enumerate(cache.keys.tolist())}
        for c, key in enumerate(keys.tolist()):
            k = index.get(tuple(key))
            if k is not None and not bounce[c]:
                normal_total[c], tangent_total[c] = cache.normal[k], cache.tangent[k]
    _kernels.sequential_impulses(first, second, ra, rb, n, target, friction, frames.velocity,
                                 frames.omega, frames.inverse_mass, frames.inverse_inertia,
                                 normal_total, tangent_total, iterations)
    return ContactCache(keys=keys, normal=normal_total, tangent=tangent_total)


def separate(frames: BodyFrames, shapes: list[Shape | None], walls: list[Wall]) -> None:
    """Move bodies out of the walls their hulls are behind (no sinking), in
    ``frames.position``; bodies overlapping each other are left to the contact
    velocities (:data:`BAUMGARTE`)."""
    for body, shape in enumerate(shapes):
        if shape is None or frames.inverse_mass[body] == 0.0:
            continue
        for wall in walls:
            arms, margin = _hull_world(frames, shapes, body)
            n = _embed(wall.normal)
            depth = float(((frames.position[body] + arms - _embed(wall.point)) @ n).min()
                          - margin)
            if depth < 0:
                frames.position[body] -= depth * n
