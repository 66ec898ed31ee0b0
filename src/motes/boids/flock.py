"""Reynolds' boids as a force: steering requests from neighbours, obstacles and goals.

Reynolds, "Flocks, Herds, and Schools: A Distributed Behavioral Model", SIGGRAPH 1987: each
boid perceives flockmates within a radius and a field of view, and asks for an
acceleration from each behaviour — collision avoidance (here: obstacles, then separation
from flockmates), velocity matching (alignment), flock centring (cohesion), then goals, a
migratory urge and wander. The requests are combined by *prioritised acceleration
allocation* (or a weighted sum) and capped at the maximum acceleration; the speed limits of
"geometric flight" are a :class:`motes.particles.projections.SpeedLimit` applied after each step.

The force is ``m a`` so the boid flies with acceleration ``a`` whatever its mass; integrate
with ``symplectic_euler`` (the steering is not smooth, so higher order buys nothing).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from motes.boids import _kernels
from motes.contact.colliders import Box, Plane, Sphere
from motes.forces.base import ForceContext
from motes.forces.pair import periodic_box, three_columns

__all__ = ["Flock", "Goal"]

GOAL_KINDS = {"seek": _kernels.GOAL_SEEK, "arrive": _kernels.GOAL_ARRIVE,
              "flee": _kernels.GOAL_FLEE}


@dataclass(frozen=True, kw_only=True)
class Goal:
    """A point the flock seeks, arrives at or flees; optionally moving on a circle.

    Parameters
    ----------
    center : sequence of float
        Position (or the centre of its orbit), m.
    kind : {"seek", "arrive", "flee"}
        Seek flies at full speed toward the nearest seek/arrive goal; arrive slows within
        ``radius``; flee pushes away within ``radius``.
    radius : float
        Slowing radius (arrive) or range (flee), m.
    strength : float
        Fraction of the maximum speed asked for, in (0, 1].
    orbit_radius, orbit_period : float
        A moving goal circles ``center`` in the x–y plane with this radius (m) and period (s).
    phase : float
        Starting angle on the orbit, degrees.
    """

    center: Sequence[float]
    kind: Literal["seek", "arrive", "flee"] = "seek"
    radius: float = 1.0
    strength: float = 1.0
    orbit_radius: float = 0.0
    orbit_period: float = 10.0
    phase: float = 0.0

    def __post_init__(self) -> None:
        if self.kind not in GOAL_KINDS:
            raise ValueError(f"goal kind must be one of {', '.join(GOAL_KINDS)}, got "
                             f"{self.kind!r}")
        if not (self.radius > 0 and self.orbit_period > 0 and 0 < self.strength <= 1):
            raise ValueError("goal radius and orbit_period must be > 0, strength in (0, 1]")

    def position(self, t: float) -> NDArray[np.float64]:
        """Where the goal is at time ``t``, shape (3,) (z = 0 for 2-D goals)."""
        point = np.zeros(3)
        point[: len(self.center)] = self.center
        angle = math.radians(self.phase) + 2.0 * math.pi * t / self.orbit_period
        point[0] += self.orbit_radius * math.cos(angle)
        point[1] += self.orbit_radius * math.sin(angle)
        return point


@dataclass(kw_only=True)
class Flock:
    """Reynolds steering for every particle of a system (a force, newtons).

    Parameters
    ----------
    radius : float
        Perception radius r, m.
    field_of_view : float
        Full angle of the perception cone around the heading, degrees (360: all round).
    separation_radius : float
        Flockmates nearer than this push the boid away, m (default ``radius / 2``).
    max_speed, max_accel : float
        ``v_max`` (m/s, scales the alignment and goal requests) and ``a_max`` (m/s²).
    avoidance, separation, alignment, cohesion, goal, migration, wander : float
        Strength of each request in [0, 1] (times ``a_max``), in priority order.
    arbitration : {"priority", "sum"}
        Prioritised acceleration allocation (Reynolds) or a weighted sum clipped to
        ``a_max``.
    lookahead : float
        Obstacles are considered ahead up to ``lookahead × speed``, m. Head-on avoidance
        of a wall needs ``lookahead > v / a_max``.
    margin : float
        Clearance kept from obstacles (a body length), m.
    obstacles : sequence of Sphere, Plane or Box
        Solid shapes to steer around (outside spheres and boxes; planes are solid behind
        their normal). A box with ``inside=True`` is the world: soft walls keep the flock in.
    goals : sequence of Goal
    migrate : sequence of float
        Direction of the migratory urge (normalised; flies at ``v_max`` along it).
    leader_weight : float
        Weight of a leader (particle field ``leader`` = 1) among a follower's flockmates;
        leaders themselves ignore alignment and cohesion.
    wander_rate : float
        Wander direction changes per second (smooth value noise, seeded per boid id).
    seed : int
        Seed of the wander noise.
    """

    radius: float = 1.0
    field_of_view: float = 270.0
    separation_radius: float | None = None
    max_speed: float = 2.0
    max_accel: float = 4.0
    avoidance: float = 1.0
    separation: float = 0.6
    alignment: float = 0.4
    cohesion: float = 0.3
    goal: float = 0.0
    migration: float = 0.0
    wander: float = 0.0
    arbitration: Literal["priority", "sum"] = "priority"
    lookahead: float = 1.0
    margin: float = 0.1
    obstacles: Sequence[Sphere | Plane | Box] = ()
    goals: Sequence[Goal] = ()
    migrate: Sequence[float] = (1.0, 0.0, 0.0)
    leader_weight: float = 1.0
    wander_rate: float = 1.0
    seed: int = 0
    _shapes: tuple[NDArray[np.float64], ...] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not (self.radius > 0 and self.max_speed > 0 and self.max_accel > 0):
            raise ValueError("flock radius, max_speed and max_accel must be > 0")
        if not 0 < self.field_of_view <= 360:
            raise ValueError(f"field_of_view must be in (0, 360] degrees, got "
                             f"{self.field_of_view}")
        if self.arbitration not in ("priority", "sum"):
            raise ValueError(f"arbitration must be 'priority' or 'sum', got "
                             f"{self.arbitration!r}")
        strengths = (self.avoidance, self.separation, self.alignment, self.cohesion,
                     self.goal, self.migration, self.wander)
        if any(not 0 <= s <= 1 for s in strengths):
            raise ValueError("flock strengths must be in [0, 1]")
        if self.lookahead < 0 or self.margin < 0 or self.leader_weight < 0:
            raise ValueError("lookahead, margin and leader_weight must be ≥ 0")
        self._shapes = self._pack_obstacles()

    def _pack_obstacles(self) -> tuple[NDArray[np.float64], ...]:
        spheres, planes, boxes, walls = [], [], [], np.zeros((0, 3))
        for shape in self.obstacles:
            if isinstance(shape, Sphere):
                if shape.inside:
                    raise ValueError("a flock obstacle sphere must be solid (inside=false)")
                spheres.append([*_pad(shape.center), shape.radius])
            elif isinstance(shape, Plane):
                normal = _pad(shape.normal)
                planes.append([*_pad(shape.point), *(normal / np.linalg.norm(normal))])
            elif isinstance(shape, Box) and shape.inside:
                walls = np.array([_pad(shape.lower), _pad(shape.upper)])
            elif isinstance(shape, Box):
                boxes.append([*_pad(shape.lower), *_pad(shape.upper)])
            else:
                raise TypeError(f"a flock cannot avoid {shape!r}")
        return (np.array(spheres, float).reshape(-1, 4), np.array(planes, float).reshape(-1, 6),
                np.array(boxes, float).reshape(-1, 6), walls)

    def _parameters(self, dim: int) -> NDArray[np.float64]:
        k = _kernels
        params = np.zeros(k.PARAMETER_COUNT)
        params[k.RADIUS] = self.radius
        params[k.COS_HALF_FOV] = math.cos(math.radians(0.5 * self.field_of_view))
        separation = self.separation_radius if self.separation_radius is not None else (
            0.5 * self.radius)
        params[k.SEPARATION_RADIUS] = separation
        params[k.MAX_SPEED], params[k.MAX_ACCEL] = self.max_speed, self.max_accel
        params[k.W_AVOID: k.W_WANDER + 1] = (self.avoidance, self.separation, self.alignment,
                                             self.cohesion, self.goal, self.migration,
                                             self.wander)
        params[k.LOOKAHEAD], params[k.MARGIN] = self.lookahead, self.margin
        params[k.LEADER_WEIGHT], params[k.WANDER_RATE] = self.leader_weight, self.wander_rate
        params[k.PRIORITY] = 1.0 if self.arbitration == "priority" else 0.0
        params[k.DIM] = dim
        migrate = _pad(self.migrate)[:3]
        migrate[dim:] = 0.0
        norm = np.linalg.norm(migrate)
        params[k.MIGRATE_X: k.MIGRATE_Z + 1] = migrate / norm if norm > 0 else migrate
        params[k.SEED] = self.seed % (2**52)
        return params

    @property
    def range(self) -> float:
        """Neighbour search radius, m."""
        return float(self.radius)

    def goal_positions(self, t: float) -> NDArray[np.float64]:
        """Goal rows ``(x, y, z, kind, radius, strength)`` at time ``t``, shape (k, 6)."""
        return np.array([[*g.position(t), GOAL_KINDS[g.kind], g.radius, g.strength]
                         for g in self.goals], dtype=np.float64).reshape(-1, 6)

    def accumulate(self, ctx: ForceContext, out: NDArray[np.float64]) -> None:
        """Add ``m a`` of every boid's steering into ``out`` (n, d), newtons."""
        if ctx.n == 0:
            return
        lists = ctx.neighbors(self.radius)
        periodic, box = periodic_box(ctx)
        position = three_columns(ctx.position)
        velocity = three_columns(ctx.velocity)
        forces = np.zeros((ctx.n, 3))
        particles = ctx.particles
        leader = (particles.field("leader") if "leader" in particles.field_names
                  else np.zeros(ctx.n))
        spheres, planes, boxes, walls = self._shapes
        _kernels.steer(position, velocity, ctx.mass, particles.id, leader, lists.starts,
                       lists.indices, periodic, box, float(ctx.t), self._parameters(ctx.dim),
                       spheres, planes, boxes, walls, self.goal_positions(ctx.t), forces)
        out += forces[:, : ctx.dim]


def _pad(values: Sequence[float]) -> NDArray[np.float64]:
    point = np.zeros(3)
    point[: len(values)] = values
    return point
