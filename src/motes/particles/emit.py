"""Reeves emitters: particles born at a rate from a generation shape (Reeves 1983).

Per Reeves' model each emitter has a generation count (mean + variation, here per second,
optionally changing linearly in time), a generation shape, an ejection direction with a
cone angle, and initial attributes each given as a mean and a variation. Every random
number is drawn when a particle is born, from the emitter's own seeded generator, so a
run is reproducible and resumable from the generator's state (Reeves §3's rule).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motes.geometry.keyframes import Keyframes
from motes.geometry.mesh import TriangleMesh
from motes.particles.operators import Operator, StepContext
from motes.state import Particles

__all__ = ["LIFE_FIELDS", "Emitter", "sample_cone", "sample_shape"]

LIFE_FIELDS = ("age", "lifetime", "tint", "color", "alpha", "alpha_birth", "radius",
               "radius_birth", "generation")
"""Per-particle fields emitters fill (``tint``, ``*_birth``: values at birth, before ramps)."""

SHAPES = ("point", "sphere", "ball", "disc", "box", "line", "mesh", "particles")


def _unit(vector: NDArray[np.float64]) -> NDArray[np.float64]:
    return vector / np.linalg.norm(vector)


def sample_cone(axis: NDArray[np.float64], angle: float, count: int,
                rng: np.random.Generator) -> NDArray[np.float64]:
    """Unit vectors uniform over the spherical cap (3-D) or arc (2-D) of half-angle ``angle``.

    Parameters
    ----------
    axis : ndarray, shape (d,)
        Cone axis (normalised here).
    angle : float
        Half-angle, radians, in [0, π].
    """
    axis = _unit(np.asarray(axis, dtype=np.float64))
    if axis.shape[0] == 2:
        theta = np.arctan2(axis[1], axis[0]) + rng.uniform(-angle, angle, count)
        return np.column_stack([np.cos(theta), np.sin(theta)])
    # Uniform on the cap: cos θ uniform in [cos angle, 1].
    return _cones_about(np.broadcast_to(axis, (count, 3)), angle, rng)


def _cones_about(axes: NDArray[np.float64], angle: float,
                 rng: np.random.Generator) -> NDArray[np.float64]:
    """One direction uniform on the cap of half-angle ``angle`` about each row of ``axes``."""
    count = axes.shape[0]
    cos_theta = np.asarray(rng.uniform(np.cos(angle), 1.0, count))
    sin_theta = np.sqrt(np.maximum(0.0, 1.0 - cos_theta**2))
    phi = np.asarray(rng.uniform(0.0, 2.0 * np.pi, count))
    helper = np.where(np.abs(axes[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    u = np.cross(axes, helper)
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    v = np.cross(axes, u)
    return np.asarray(cos_theta[:, None] * axes + sin_theta[:, None] * (
        np.cos(phi)[:, None] * u + np.sin(phi)[:, None] * v))


def sample_shape(shape: str, center: NDArray[np.float64], size: NDArray[np.float64],
                 normal: NDArray[np.float64], count: int,
                 rng: np.random.Generator) -> NDArray[np.float64]:
    """Birth positions, shape (count, d), uniform over a generation shape.

    ``point``: the centre. ``sphere``: the surface of radius ``size[0]``. ``ball``: its
    volume. ``disc``: radius ``size[0]`` perpendicular to ``normal`` (a segment in 2-D).
    ``box``: half-extents ``size``. ``line``: from ``center − size`` to ``center + size``.
    """
    dim = center.shape[0]
    if shape == "point":
        return np.broadcast_to(center, (count, dim)).copy()
    if shape in ("sphere", "ball"):
        direction = rng.normal(size=(count, dim))
        direction /= np.linalg.norm(direction, axis=1, keepdims=True)
        radius = np.full(count, size[0]) if shape == "sphere" else (
            size[0] * rng.uniform(0.0, 1.0, count) ** (1.0 / dim))
        return center + radius[:, None] * direction
    if shape == "disc":
        n = _unit(normal)
        if dim == 2:
            tangent = np.array([-n[1], n[0]])
            return center + rng.uniform(-size[0], size[0], (count, 1)) * tangent
        helper = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
        u = _unit(np.cross(n, helper))
        v = np.cross(n, u)
        r = size[0] * np.sqrt(rng.uniform(0.0, 1.0, count))
        phi = rng.uniform(0.0, 2.0 * np.pi, count)
        return center + (r * np.cos(phi))[:, None] * u + (r * np.sin(phi))[:, None] * v
    if shape == "box":
        return center + rng.uniform(-1.0, 1.0, (count, dim)) * size[:dim]
    if shape == "line":
        return center + rng.uniform(-1.0, 1.0, (count, 1)) * size[:dim]
    raise ValueError(f"unknown generation shape {shape!r}; choose one of {', '.join(SHAPES)}")


@dataclass(kw_only=True)
class Emitter(Operator):
    """A source of particles.

    Parameters
    ----------
    rate : float
        Mean particles per second (Reeves' MeanParts, per second instead of per frame).
    rate_variation : float
        Reeves' VarParts per second: each step's count is ``(rate + U(−1,1)·variation)·dt``
        (fractions carried over), for ``distribution="uniform"``.
    rate_change : float
        DeltaMeanParts per second: the mean rate grows by this much every second.
    distribution : {"uniform", "poisson"}
        Reeves' uniform variation, or Poisson-distributed counts with the mean rate.
    start, stop : float
        Emission interval, s.
    shape, center, size, normal
        Generation shape (see :func:`sample_shape`).
    direction : sequence of float
        Ejection axis; ``cone`` is the half-angle in degrees around it.
    speed, speed_variation : float
        Initial speed mean and maximum variation, m/s (uniform, as Reeves' Rand()).
    lifetime, lifetime_variation : float
        s.
    radius, radius_variation : float
        Drawn size, m.
    color, color_variation : sequence of float
        Mean RGB and maximum per-channel variation.
    palette : sequence of RGB, optional
        Colours each particle picks one of at random (uniformly) instead of ``color``;
        ``color_variation`` then varies about the pick.
    alpha, alpha_variation : float
        Opacity (alpha mode) or intensity factor (additive mode).
    mass : float
    velocity : sequence of float
        The emitter's own velocity; ``inherit`` is the fraction particles take of it.
    shape="particles"
        Particles emitting particles: births happen at live first-generation particles
        (``generation == 0``, e.g. firework shells), ``rate`` per source particle per second,
        with ``inherit`` × the source's velocity; they get ``generation = 2`` (trails do not
        burst).
    path : sequence of (float, sequence of float), optional
        Keyframes ``(time, position)``: the emitter's centre moves along them (linear
        interpolation, held at the ends) and its velocity is the path's slope, which
        particles inherit a fraction ``inherit`` of.
    mesh : TriangleMesh, optional
        Surface for ``shape="mesh"`` (positions uniform by area, offset by ``center``);
        with ``along_normal`` the ejection axis is each point's face normal.
    seed : int
        Seed of this emitter's generator.
    """

    rate: float
    center: Sequence[float]
    rate_variation: float = 0.0
    rate_change: float = 0.0
    distribution: str = "uniform"
    start: float = 0.0
    stop: float = float("inf")
    shape: str = "point"
    size: Sequence[float] = (0.0,)
    normal: Sequence[float] | None = None
    direction: Sequence[float] | None = None
    cone: float = 0.0
    speed: float = 1.0
    speed_variation: float = 0.0
    lifetime: float = 1.0
    lifetime_variation: float = 0.0
    radius: float = 0.01
    radius_variation: float = 0.0
    color: Sequence[float] = (1.0, 1.0, 1.0)
    color_variation: Sequence[float] = (0.0, 0.0, 0.0)
    palette: Sequence[Sequence[float]] = ()
    alpha: float = 1.0
    alpha_variation: float = 0.0
    mass: float = 1.0
    velocity: Sequence[float] | None = None
    inherit: float = 0.0
    path: Sequence[tuple[float, Sequence[float]]] | None = None
    mesh: TriangleMesh | None = None
    along_normal: bool = False
    seed: int = 0
    _rng: np.random.Generator = field(init=False, repr=False)
    _carry: float = field(init=False, repr=False, default=0.0)
    _keyframes: Keyframes | None = field(init=False, repr=False, default=None)

    def __post_init__(self) -> None:
        if self.rate < 0 or self.rate_variation < 0:
            raise ValueError("emitter rate and rate_variation must be ≥ 0")
        if self.distribution not in ("uniform", "poisson"):
            raise ValueError(f"emitter distribution must be uniform or poisson, got "
                             f"{self.distribution!r}")
        if not 0.0 <= self.cone <= 180.0:
            raise ValueError(f"emitter cone must be within [0, 180] degrees, got {self.cone}")
        if self.lifetime <= 0 or not 0 <= self.lifetime_variation < self.lifetime:
            raise ValueError("emitter lifetime must be > 0 and exceed its variation")
        if self.shape == "mesh" and self.mesh is None:
            raise ValueError("shape 'mesh' needs a mesh")
        palette = np.asarray(self.palette, dtype=np.float64)
        if len(palette) and (palette.ndim != 2 or palette.shape[1] != 3
                             or not np.isfinite(palette).all() or (palette < 0).any()):
            raise ValueError("an emitter palette is a list of RGB colours, each ≥ 0")
        if self.path is not None and (len(self.path) < 2 or any(
                b[0] <= a[0] for a, b in zip(self.path, self.path[1:], strict=False))):
            raise ValueError("an emitter path needs two or more keyframes in increasing time")
        if self.path is not None:
            self._keyframes = Keyframes(self.path)
        if self.shape not in SHAPES:
            raise ValueError(f"unknown generation shape {self.shape!r}; choose one of "
                             f"{', '.join(SHAPES)}")
        self._rng = np.random.default_rng(self.seed)

    def place(self, t: float) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
        """Centre and velocity of the emitter at time ``t`` (velocity None when fixed)."""
        if self._keyframes is None:
            velocity = None if self.velocity is None else np.asarray(self.velocity, float)
            return np.asarray(self.center, dtype=np.float64), velocity
        return self._keyframes.at(t), self._keyframes.velocity(t)

    def mean_rate(self, t: float) -> float:
        """Mean particles per second at time ``t`` (0 outside [start, stop))."""
        if not self.start <= t < self.stop:
            return 0.0
        return max(0.0, self.rate + self.rate_change * (t - self.start))

    def count(self, t: float, dt: float, sources: int = 1) -> int:
        """How many particles are born in the step ``(t, t + dt]`` (from ``sources`` sources)."""
        mean = self.mean_rate(t) * dt * sources
        if mean == 0.0:
            return 0
        if self.distribution == "poisson":
            return int(self._rng.poisson(mean))
        wanted = self._carry + mean + self._rng.uniform(-1.0, 1.0) * self.rate_variation * dt
        count = max(0, int(np.floor(wanted)))
        self._carry = wanted - count if wanted > 0 else 0.0
        return count

    def _spread(self, mean: float, variation: float, count: int) -> NDArray[np.float64]:
        return np.asarray(mean + self._rng.uniform(-1.0, 1.0, count) * variation)

    def emit(self, particles: Particles, t: float, dt: float) -> int:
        """Add this step's particles; return how many were born.

        Births are spread uniformly over the step: a particle born a time ``τ`` before
        ``t + dt`` starts with age ``τ`` and has already moved ``v τ``, so streams are smooth
        whatever the step.
        """
        source_rows = None
        if self.shape == "particles":
            source_rows = np.flatnonzero(particles.field("generation") == 0)
            count = self.count(t, dt, sources=source_rows.shape[0]) if source_rows.size else 0
        else:
            count = self.count(t, dt)
        if count == 0:
            return 0
        dim = particles.dim
        rng = self._rng
        center, own_velocity = self.place(t + dt)
        axis = np.asarray(self.direction if self.direction is not None
                          else ([0.0, 1.0] if dim == 2 else [0.0, 0.0, 1.0]), dtype=np.float64)
        normal = np.asarray(self.normal, dtype=np.float64) if self.normal is not None else axis
        size = np.broadcast_to(np.asarray(self.size, dtype=np.float64), (dim,))
        parent_velocity = None
        if source_rows is not None:
            picked = rng.choice(source_rows, count)
            position = particles.position[picked].copy()
            parent_velocity = particles.velocity[picked].copy()
        elif self.shape == "mesh" and self.mesh is not None:
            if dim != 3:
                raise ValueError("mesh emitters need a 3-D scene")
            points, normals = self.mesh.sample(count, rng)
            position = center + points
        else:
            position = sample_shape(self.shape, center, size, normal, count, rng)
        if self.shape == "mesh" and self.along_normal:
            directions = _cones_about(normals, np.radians(self.cone), rng)
        else:
            directions = sample_cone(axis, np.radians(self.cone), count, rng)
        velocity = directions * self._spread(self.speed, self.speed_variation, count)[:, None]
        if parent_velocity is not None:
            velocity += self.inherit * parent_velocity
        elif own_velocity is not None and self.inherit:
            velocity += self.inherit * own_velocity
        age = rng.uniform(0.0, dt, count)
        lifetime = self._spread(self.lifetime, self.lifetime_variation, count)
        # A palette draws one index per particle first; without one the stream is as it was.
        base = (np.asarray(self.palette, dtype=np.float64)[rng.integers(len(self.palette),
                                                                         size=count)]
                if len(self.palette) else np.asarray(self.color))
        tint = np.clip(base + rng.uniform(-1.0, 1.0, (count, 3))
                       * np.asarray(self.color_variation), 0.0, None)
        radius = np.maximum(self._spread(self.radius, self.radius_variation, count), 0.0)
        alpha = np.clip(self._spread(self.alpha, self.alpha_variation, count), 0.0, 1.0)
        particles.add(position + velocity * age[:, None], velocity, self.mass, age=age,
                      lifetime=lifetime, tint=tint, color=tint, radius=radius, radius_birth=radius,
                      alpha=alpha, alpha_birth=alpha,
                      generation=2.0 if source_rows is not None else 0.0)
        return count

    def apply(self, particles: Particles, step: StepContext) -> bool:
        """Give birth to the particles of the step that just ended (Reeves' generation)."""
        return self.emit(particles, step.t - step.dt, step.dt) > 0

    def get_state(self) -> dict[str, Any]:
        """Generator state and the fractional carry, for checkpoints."""
        return {"rng": self._rng.bit_generator.state, "carry": self._carry}

    def set_state(self, state: dict[str, Any]) -> None:
        """Restore :meth:`get_state`."""
        self._rng.bit_generator.state = state["rng"]
        self._carry = float(state["carry"])
