"""Contacts of rigid bodies with fixed half-spaces (floor, tank walls): impulses with
restitution and Coulomb friction, by sequential impulses (Guendelman, Bridson & Fedkiw
2003, *Nonconvex rigid bodies with stacking*; Catto 2005, *Iterative dynamics with
temporal coherence*).

Each body is represented against walls by hull points in its own frame (a box's
corners, a sphere's surface samples). After the step's velocity update, every hull point
on or behind a wall that moves into it receives a normal impulse that stops it, or
reverses it with restitution ``e`` when it would leave faster than gravity adds in one
step (slower contacts are resting: ``e = 0``, so a body at rest stays at rest), and a
tangential impulse up to ``μ`` times the normal one. The iterations sweep all contacts a
few times. After the positions move, a body still behind a wall is put back onto it
(no sinking).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["Wall", "resolve_contacts", "separate"]


@dataclass(frozen=True)
class Wall:
    """A fixed half-space ``(x − point)·normal ≥ 0`` bodies stay in.

    Parameters
    ----------
    point : array_like, shape (d,)
        A point on the wall, m.
    normal : array_like, shape (d,)
        Towards the side bodies stay on (normalised here).
    restitution : float
        Coefficient of restitution in [0, 1].
    friction : float
        Coulomb friction coefficient ≥ 0.
    """

    point: NDArray[np.float64]
    normal: NDArray[np.float64]
    restitution: float = 0.0
    friction: float = 0.0

    @classmethod
    def make(cls, point: ArrayLike, normal: ArrayLike, restitution: float = 0.0,
             friction: float = 0.0) -> Wall:
        """A wall with its normal normalised and its parameters checked."""
        n = np.asarray(normal, dtype=np.float64)
        length = float(np.linalg.norm(n))
        if not length > 0:
            raise ValueError("a wall's normal must not be zero")
        if not 0.0 <= restitution <= 1.0 or friction < 0:
            raise ValueError("a wall needs restitution in [0, 1] and friction ≥ 0")
        return cls(point=np.asarray(point, dtype=np.float64), normal=n / length,
                   restitution=restitution, friction=friction)


def _cross(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64] | float:
    if a.shape[-1] == 2:
        return float(a[0] * b[1] - a[1] * b[0])
    return np.cross(a, b)


def _spin_velocity(omega: NDArray[np.float64] | float, r: NDArray[np.float64]
                   ) -> NDArray[np.float64]:
    if r.shape[-1] == 2:
        return float(omega) * np.array([-r[1], r[0]])
    return np.cross(omega, r)


def resolve_contacts(position: NDArray[np.float64], velocity: NDArray[np.float64],
                     omega: NDArray[np.float64] | float, rotation: NDArray[np.float64],
                     hull: NDArray[np.float64], inverse_mass: float,
                     inverse_inertia: NDArray[np.float64] | float, walls: list[Wall],
                     resting_speed: float, dt: float, iterations: int = 32
                     ) -> tuple[NDArray[np.float64], NDArray[np.float64] | float]:
    """Velocities of one body after the impulses of its contacts, ``(v, ω)``.

    ``hull`` (h, d) in the body frame; ``inverse_inertia`` in the world frame (3, 3), or a
    scalar in 2-D. A point counts as in contact when it would reach the wall within the
    step (a speculative contact, Catto): a resting one may then close the gap exactly,
    ``v_n ≥ −depth/dt``, and never passes through the wall, so no separation afterwards
    has to lift it (which would feed it energy: a box would hop on the floor forever).
    """
    v = velocity.copy()
    w: NDArray[np.float64] | float = (omega.copy() if isinstance(omega, np.ndarray)
                                       else float(omega))
    arms = hull @ rotation.T
    points = position + arms
    for wall in walls:
        n = wall.normal
        depth = (points - wall.point) @ n
        approach_all = np.array([float((v + _spin_velocity(w, arm)) @ n) for arm in arms])
        touching = np.flatnonzero((depth <= 1e-12) | (depth + dt * approach_all < 0))
        if touching.size == 0:
            continue
        # Restitution from the approach speed before any impulse; a bounce that would
        # leave slower than gravity adds in one step is a resting contact (else e
        # applied to a speed that includes this step's gravity hops for ever at
        # e g dt / (1 − e)).
        approach = approach_all[touching]
        bounce = [wall.restitution if -wall.restitution * a > resting_speed else 0.0
                  for a in approach]
        gap = np.maximum(depth[touching], 0.0) / dt
        normal_total = np.zeros(touching.size)
        tangent_total = np.zeros((touching.size, n.shape[0]))
        for _ in range(iterations):
            for index, c in enumerate(touching):
                r = arms[c]
                relative = v + _spin_velocity(w, r)
                # A bounce leaves at e times the approach; a resting contact may close the
                # gap to the wall within the step, no more.
                target = (-bounce[index] * float(approach[index]) if bounce[index] > 0
                          else -float(gap[index]))
                vn = float(relative @ n)
                rn = _cross(r, n)
                effective = inverse_mass + float(np.dot(rn, inverse_inertia @ rn)
                                                 if isinstance(rn, np.ndarray)
                                                 else rn * float(inverse_inertia) * rn)
                impulse = (target - vn) / effective
                # Accumulated normal impulses stay ≥ 0: contacts push, never pull.
                new_total = max(normal_total[index] + impulse, 0.0)
                impulse, normal_total[index] = new_total - normal_total[index], new_total
                v, w = _apply(v, w, r, impulse * n, inverse_mass, inverse_inertia)
                if wall.friction > 0:
                    relative = v + _spin_velocity(w, r)
                    slip = relative - float(relative @ n) * n
                    speed = float(np.linalg.norm(slip))
                    if speed > 0:
                        t = slip / speed
                        rt = _cross(r, t)
                        effective_t = inverse_mass + float(
                            np.dot(rt, inverse_inertia @ rt) if isinstance(rt, np.ndarray)
                            else rt * float(inverse_inertia) * rt)
                        # Coulomb: the accumulated friction impulse stays within μ times
                        # the accumulated normal impulse.
                        wanted = tangent_total[index] - (speed / effective_t) * t
                        size = float(np.linalg.norm(wanted))
                        limit = wall.friction * normal_total[index]
                        if size > limit:
                            wanted = wanted * (limit / size)
                        change = wanted - tangent_total[index]
                        tangent_total[index] = wanted
                        v, w = _apply(v, w, r, change, inverse_mass, inverse_inertia)
    return v, w


def _apply(v: NDArray[np.float64], w: NDArray[np.float64] | float, r: NDArray[np.float64],
           impulse: NDArray[np.float64], inverse_mass: float,
           inverse_inertia: NDArray[np.float64] | float
           ) -> tuple[NDArray[np.float64], NDArray[np.float64] | float]:
    v = v + inverse_mass * impulse
    turn = _cross(r, impulse)
    if isinstance(turn, np.ndarray):
        return v, np.asarray(w) + inverse_inertia @ turn
    return v, float(w) + float(inverse_inertia) * turn


def separate(position: NDArray[np.float64], rotation: NDArray[np.float64],
             hull: NDArray[np.float64], walls: list[Wall]) -> NDArray[np.float64]:
    """The centre of mass moved out of every wall its hull is behind (no sinking)."""
    x = position.copy()
    for wall in walls:
        depth = float(((x + hull @ rotation.T - wall.point) @ wall.normal).min())
        if depth < 0:
            x = x - depth * wall.normal
    return x
