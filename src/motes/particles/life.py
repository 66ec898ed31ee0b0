"""Particle life between steps: ageing, death and attribute ramps over normalised age."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motes.particles._kernels import age_and_ramp, piecewise_linear
from motes.particles.operators import Operator, StepContext
from motes.state import Particles

__all__ = ["Burst", "Curve", "Life"]

_NO_TOUCH = np.zeros(0, dtype=np.bool_)
_NO_VALUES = np.zeros(0)
_NO_CURVE = (np.zeros(1), np.ones((1, 1)))
"""Stand-ins the life kernel takes for a missing contact mask, field or curve (unread)."""


@dataclass(frozen=True, kw_only=True)
class Curve:
    """A piecewise-linear function of normalised age ``a = age / lifetime`` in [0, 1].

    Parameters
    ----------
    stops : sequence of (float, value)
        ``(a, value)`` pairs with increasing ``a``; ``value`` is a number or an RGB triple.
    """

    stops: Sequence[tuple[float, float | Sequence[float]]]
    _at: NDArray[np.float64] = field(init=False, repr=False)
    _values: NDArray[np.float64] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        at = np.array([s[0] for s in self.stops], dtype=np.float64)
        values = np.array([np.atleast_1d(s[1]) for s in self.stops], dtype=np.float64)
        if at.size < 1 or np.any(np.diff(at) <= 0) or at[0] < 0 or at[-1] > 1:
            raise ValueError("curve stops need increasing positions within [0, 1]")
        object.__setattr__(self, "_at", at)
        object.__setattr__(self, "_values", values)

    def __call__(self, a: NDArray[np.float64]) -> NDArray[np.float64]:
        """Values at normalised ages ``a`` (n,): shape (n,) or (n, 3)."""
        x = np.ascontiguousarray(a, dtype=np.float64)
        out = np.empty((x.shape[0], self._values.shape[1]))
        piecewise_linear(x, self._at, self._values, out)
        return out[:, 0] if out.shape[1] == 1 else out

    def table(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The stops' positions (k,) and values (k, columns), as the compiled life pass
        takes them."""
        return self._at, self._values


def _stops(curve: Curve | None) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """A curve's stop positions and values for the life kernel (a stand-in when None)."""
    return _NO_CURVE if curve is None else curve.table()


@dataclass(kw_only=True)
class Burst:
    """``on_death`` spawning: a dying first-generation particle bursts into sparks.

    Sparks start where the parent died, with ``inherit`` × its velocity plus a random
    direction (uniform on the sphere) times a speed, and take its birth colour: a firework
    shell bursting into sparks (Reeves' hierarchy, one level deep).

    Parameters
    ----------
    count : int
        Sparks per burst.
    speed, speed_variation : float
        m/s.
    lifetime, lifetime_variation : float
        s.
    radius : float
        m.
    inherit : float
        Fraction of the parent's velocity.
    brightness : float
        Spark colour = parent colour × brightness.
    seed : int
    """

    count: int
    speed: float
    speed_variation: float = 0.0
    lifetime: float = 1.0
    lifetime_variation: float = 0.0
    radius: float = 0.01
    inherit: float = 1.0
    brightness: float = 1.0
    seed: int = 0
    _rng: np.random.Generator = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if self.count < 1 or self.lifetime <= 0 or not 0 <= self.lifetime_variation < self.lifetime:
            raise ValueError("a burst needs count ≥ 1 and 0 ≤ lifetime_variation < lifetime")
        self._rng = np.random.default_rng(self.seed)

    def spawn(self, particles: Particles, position: NDArray[np.float64],
              velocity: NDArray[np.float64], tint: NDArray[np.float64],
              mass: NDArray[np.float64]) -> int:
        """Add ``count`` sparks for each parent row; return how many were added."""
        parents = position.shape[0]
        if parents == 0:
            return 0
        rng, k, dim = self._rng, self.count, particles.dim
        direction = rng.normal(size=(parents * k, dim))
        direction /= np.linalg.norm(direction, axis=1, keepdims=True)
        speed = self.speed + rng.uniform(-1.0, 1.0, parents * k) * self.speed_variation
        lifetime = self.lifetime + rng.uniform(-1.0, 1.0, parents * k) * self.lifetime_variation
        color = np.repeat(tint * self.brightness, k, axis=0)
        particles.add(np.repeat(position, k, axis=0),
                      np.repeat(velocity * self.inherit, k, axis=0) + direction * speed[:, None],
                      np.repeat(mass, k), age=0.0, lifetime=lifetime, tint=color, color=color,
                      radius=self.radius, radius_birth=self.radius, alpha=1.0, alpha_birth=1.0,
                      generation=1.0)
        return parents * k

    def get_state(self) -> dict[str, Any]:
        """Generator state, for checkpoints."""
        return {"rng": self._rng.bit_generator.state}

    def set_state(self, state: dict[str, Any]) -> None:
        """Restore :meth:`get_state`."""
        self._rng.bit_generator.state = state["rng"]


@dataclass(kw_only=True)
class Life(Operator):
    """Ages particles, kills them, and applies ramps (Reeves' extinction and dynamics).

    Death: when age exceeds lifetime, when the ``alpha × brightness`` intensity drops below
    ``min_intensity``, or when outside the box ``region`` (lower, upper).

    Parameters
    ----------
    color : Curve, optional
        RGB multiplier of the birth ``tint`` over normalised age.
    size : Curve, optional
        Multiplier of the birth radius.
    alpha : Curve, optional
        Multiplier of the birth alpha.
    burst : Burst, optional
        Sparks spawned where first-generation particles die.
    kill_on_contact : sequence of Collider
        Particles that reached one of these colliders during the step die: rain on the
        ground, sparks on a wall (see :meth:`touching`).
    """

    color: Curve | None = None
    size: Curve | None = None
    alpha: Curve | None = None
    min_intensity: float = 0.0
    region: tuple[Sequence[float], Sequence[float]] | None = None
    burst: Burst | None = None
    kill_on_contact: Sequence[Any] = ()
    deaths: int = 0
    _touching: NDArray[np.bool_] | None = field(default=None, init=False, repr=False)

    def touching(self, particles: Particles) -> NDArray[np.bool_] | None:
        """Particles at or inside a ``kill_on_contact`` collider; call before colliders act."""
        if not self.kill_on_contact or particles.n == 0:
            return None
        hit = np.zeros(particles.n, dtype=bool)
        for collider in self.kill_on_contact:
            hit |= collider.distance(particles.position) <= 0.0
        return hit

    def sensor(self) -> ContactSensor:
        """The operator that marks particles at a deadly collider: runs before colliders."""
        return ContactSensor(self)

    def apply(self, particles: Particles, step: StepContext) -> bool:
        """Advance ages by ``step.dt``, remove the dead, update ramped fields. True if any
        died. Particles that met a deadly collider this step (marked by :meth:`sensor`
        before the colliders acted) die too."""
        touching, self._touching = self._touching, None
        if particles.n == 0:
            return False
        lower, upper = (_NO_VALUES, _NO_VALUES) if self.region is None else (
            np.asarray(v, dtype=np.float64) for v in self.region)
        field = particles.field
        # Birth values exist only where their ramp is set.
        alpha_birth = field("alpha_birth") if self.alpha is not None else _NO_VALUES
        radius_birth, radius = ((field("radius_birth"), field("radius"))
                                if self.size is not None else (_NO_VALUES, _NO_VALUES))
        dead = np.empty(particles.n, dtype=np.bool_)
        died = age_and_ramp(
            step.dt, field("age"), field("lifetime"), particles.position, lower, upper,
            self.region is not None, _NO_TOUCH if touching is None else touching,
            touching is not None, field("tint"), *_stops(self.color), self.color is not None,
            field("color"), alpha_birth, *_stops(self.alpha), self.alpha is not None,
            field("alpha"), self.min_intensity, radius_birth, *_stops(self.size),
            self.size is not None, radius, dead)
        parents = None
        if self.burst is not None and died:
            first = dead & (field("generation") == 0)
            parents = (particles.position[first].copy(), particles.velocity[first].copy(),
                       field("tint")[first].copy(), particles.mass[first].copy())
        removed = particles.remove(dead) if died else 0
        self.deaths += removed
        if parents is not None and self.burst is not None:
            self.burst.spawn(particles, *parents)
        return removed > 0

    def get_state(self) -> dict[str, Any]:
        """Deaths so far and the burst's generator, for checkpoints."""
        return {"deaths": self.deaths,
                "burst": None if self.burst is None else self.burst.get_state()}

    def set_state(self, state: dict[str, Any]) -> None:
        """Restore :meth:`get_state`."""
        self.deaths = int(state.get("deaths", 0))
        if self.burst is not None and state.get("burst") is not None:
            self.burst.set_state(state["burst"])


class ContactSensor(Operator):
    """Marks, before the colliders move them, the particles at a ``kill_on_contact``
    collider, for the :class:`Life` operator that runs after them."""

    def __init__(self, life: Life) -> None:
        self.life = life

    def apply(self, particles: Particles, step: StepContext) -> bool:
        self.life._touching = self.life.touching(particles)
        return False
