"""RigidBodies: dynamic rigid bodies as a world model (Baraff, *Physically Based Modeling:
Rigid Body Simulation*, SIGGRAPH course notes).

State per body: centre of mass x, orientation (a unit quaternion q = (w, x, y, z) in 3-D,
an angle θ in 2-D), linear velocity v and angular velocity ω (world frame). Loads come from
gravity and from couplings (:meth:`RigidBodies.add_loads`: forces at points, e.g. a fluid's
pressure on boundary samples), summed into a force and a torque about the centre of mass
and cleared after each step.

One step of symplectic Euler: ``v ← v + h (g + F/m)``, then ω from the body-frame Euler
equation ``I ω̇ + ω × I ω = τ`` taken implicitly with one Newton step (the gyroscopic term
explicit gains energy and blows up a fast-spinning asymmetric body; Catto 2015, *Numerical
methods*, GDC), then ``x ← x + h v`` and ``q ← exp(h ω/2) ⊗ q`` (renormalised).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motes.geometry.samples import BoundarySamples
from motes.rigid.body import Body
from motes.rigid.contact import BodyFrames, ContactCache, Wall, resolve_contacts, separate
from motes.rigid.mass import MassProperties
from motes.rigid.rotation import (
    implicit_spin,
    multiply,
    quaternion_matrix,
    rotation_quaternion,
)
from motes.rigid.shapes import Shape, Shifted
from motes.world.model import Model

__all__ = ["RigidBodies"]


class RigidBodies(Model):
    """Rigid bodies in 2-D or 3-D, with contacts among them and with walls.

    Parameters
    ----------
    bodies : sequence of Body
        What each body is (:class:`motes.rigid.Body`).
    position : array_like, shape (k, d)
        Centres of mass, m.
    orientation : array_like, optional
        3-D: unit quaternions (k, 4) as (w, x, y, z); 2-D: angles (k,), rad. Default: none.
    velocity : array_like, shape (k, d), optional
        m/s.
    angular_velocity : array_like, optional
        3-D: (k, 3) in the world frame, rad/s; 2-D: (k,).
    gravity : array_like, shape (d,)
        m/s².
    max_step : float
        The largest step the bodies take (their :meth:`stable_dt`), s.
    samples : sequence of array_like, shape (m_k, d), optional
        Boundary samples of each body in its own frame (about its centre of mass), m: what
        a fluid sees of it (:meth:`boundary_samples`).
    sample_volume : sequence of array_like, shape (m_k,), optional
        Their Akinci volumes Ψ, m^d (constant: the body is rigid; samples of other solids
        within reach are not counted).
    sample_spacing : float, optional
        The samples' spacing, m: :meth:`stable_dt` keeps them within 0.4 of it a step.
    walls : sequence of Wall
        Fixed half-spaces the bodies stay in (floor, tank walls; :mod:`motes.rigid.contact`).
    name : str
    """

    def __init__(self, bodies: Sequence[Body], position: ArrayLike, *,
                 orientation: ArrayLike | None = None, velocity: ArrayLike | None = None,
                 angular_velocity: ArrayLike | None = None, gravity: ArrayLike | None = None,
                 max_step: float = 1e-3, samples: Sequence[ArrayLike] | None = None,
                 sample_volume: Sequence[ArrayLike] | None = None,
                 sample_spacing: float | None = None, walls: Sequence[Wall] = (),
                 name: str = "bodies") -> None:
        self.name, self.bodies = name, list(bodies)
        self.properties = [body.properties for body in self.bodies]
        self.position = np.array(position, dtype=np.float64, ndmin=2)
        count, self.dim = self.position.shape
        if self.dim not in (2, 3) or count != len(self.bodies) or count == 0:
            raise ValueError("rigid bodies need positions (k, 2) or (k, 3), one per body")
        if not max_step > 0:
            raise ValueError(f"max_step must be > 0, got {max_step}")
        self.names = [body.name or f"body{k}" for k, body in enumerate(self.bodies)]
        if len(set(self.names)) != count:
            raise ValueError(f"rigid bodies need distinct names, got {self.names}")
        for body in self.bodies:
            if body.shape is not None and body.shape.dim != self.dim:
                raise ValueError(f"body {body.name}: a {body.shape.dim}-D shape in a "
                                 f"{self.dim}-D world")
        self.max_step = max_step
        self.mass_of = np.array([p.mass for p in self.properties])
        self.dynamic = np.array([body.dynamic for body in self.bodies])
        self.release = np.array([body.release for body in self.bodies])
        self.velocity = (np.zeros_like(self.position) if velocity is None
                         else np.array(velocity, dtype=np.float64).reshape(count, self.dim))
        spin_shape: tuple[int, ...] = (count, 3) if self.dim == 3 else (count,)
        self.angular_velocity = (np.zeros(spin_shape) if angular_velocity is None else
                                 np.array(angular_velocity, dtype=np.float64).reshape(spin_shape))
        if self.dim == 3:
            self.orientation = (np.tile([1.0, 0.0, 0.0, 0.0], (count, 1)) if orientation is None
                                else np.array(orientation, dtype=np.float64).reshape(count, 4))
            self.orientation /= np.linalg.norm(self.orientation, axis=1, keepdims=True)
        else:
            self.orientation = (np.zeros(count) if orientation is None
                                else np.array(orientation, dtype=np.float64).reshape(count))
        # Keyframed bodies: their paths are offsets from where they are placed.
        self.placed = self.position.copy()
        for k, body in enumerate(self.bodies):
            if body.path is not None:
                self.position[k] = self.placed[k] + body.path.at(0.0)
                self.velocity[k] = body.path.velocity(0.0)
        self.gravity = (np.zeros(self.dim) if gravity is None
                        else np.asarray(gravity, dtype=np.float64).reshape(self.dim))
        self.force = np.zeros_like(self.position)
        self.torque = np.zeros(spin_shape)
        self.t = 0.0
        self.samples = [np.asarray(s, dtype=np.float64).reshape(-1, self.dim)
                        for s in (samples or [])]
        if self.samples and len(self.samples) != count:
            raise ValueError("give boundary samples for every body or for none")
        volumes = sample_volume if sample_volume is not None else [
            np.zeros(len(s)) for s in self.samples]
        self.sample_volume = np.concatenate(
            [np.asarray(v, dtype=np.float64).reshape(-1) for v in volumes] or [np.zeros(0)])
        self.owner = np.concatenate([np.full(len(s), k) for k, s in enumerate(self.samples)]
                                    or [np.zeros(0, dtype=np.int64)])
        self.sample_spacing = sample_spacing
        self.walls = list(walls)
        # Where each body's shape sits from its centre of mass (body frame): zero until
        # :meth:`reshape` moves the centre of mass of a body whose mass changes.
        self.offset = np.zeros((count, self.dim))
        self._rest_samples = [s.copy() for s in self.samples]
        self.shapes: list[Shape | None] = [body.shape for body in self.bodies]
        self.contacts = ContactCache.empty()

    def reshape(self, body: int, properties: MassProperties, *,
                impulse: ArrayLike | None = None,
                angular_impulse: ArrayLike | float = 0.0) -> None:
        """New mass properties for a dynamic body whose mass changes (a sponge taking up
        water), and an impulse; its momentum is kept.

        Parameters
        ----------
        body : int
        properties : MassProperties
            Mass, inertia about the new centre of mass, and that centre in the frame of
            the body's shape (about the shape's own centre), m. The pose moves to the new
            centre of mass; the shape and samples stay where they are in the world.
        impulse : array_like, shape (d,), optional
            Momentum handed to the body, kg m/s.
        angular_impulse : float or array_like, shape (3,)
            Angular momentum about the origin handed to it, kg m²/s.

        Notes
        -----
        With p = m v + J and L = x × m v + I ω + J_L (about the origin) before, the body
        after has ``v' = p / m'`` and ``ω' = I'⁻¹ (L − x' × p)``: momentum and angular
        momentum are those of before plus the impulses, to round-off.
        """
        if not self.dynamic[body]:
            raise ValueError(f"body {self.names[body]} is not dynamic: its mass is fixed")
        linear = self.mass_of[body] * self.velocity[body] + (
            0.0 if impulse is None else np.asarray(impulse, dtype=np.float64))
        angular = self._angular_momentum(body) + np.asarray(angular_impulse, dtype=np.float64)
        center = np.asarray(properties.center, dtype=np.float64).reshape(self.dim)
        self.position[body] += self.rotation(body) @ (center + self.offset[body])
        self._set_mass(body, properties, -center)
        self.velocity[body] = linear / properties.mass
        x = self.position[body]
        if self.dim == 2:
            orbital = x[0] * linear[1] - x[1] * linear[0]
            self.angular_velocity[body] = (angular - orbital) / float(properties.inertia)
        else:
            self.angular_velocity[body] = np.linalg.solve(self.world_inertia(body),
                                                          angular - np.cross(x, linear))

    def rotation(self, body: int) -> NDArray[np.float64]:
        """Body-to-world rotation of one body, (d, d)."""
        if self.dim == 2:
            c, s = np.cos(self.orientation[body]), np.sin(self.orientation[body])
            return np.array([[c, -s], [s, c]])
        return quaternion_matrix(self.orientation[body])

    def world_inertia(self, body: int) -> NDArray[np.float64] | float:
        """``R I_body Rᵀ`` (3-D) or the polar moment (2-D)."""
        inertia = self.properties[body].inertia
        if self.dim == 2:
            return float(inertia)
        rotation = self.rotation(body)
        return np.asarray(rotation @ inertia @ rotation.T)

    def add_loads(self, body: NDArray[np.int64], force: NDArray[np.float64],
                  point: NDArray[np.float64]) -> None:
        """Add forces (n, d), N, acting at world points (n, d) on bodies ``body`` (n,)."""
        np.add.at(self.force, body, force)
        arm = point - self.position[body]
        if self.dim == 2:
            np.add.at(self.torque, body, arm[:, 0] * force[:, 1] - arm[:, 1] * force[:, 0])
        else:
            np.add.at(self.torque, body, np.cross(arm, force))

    def boundary_samples(self) -> BoundarySamples:
        """Every body's samples at its current pose: ``x + R s`` moving at ``v + ω × R s``."""
        positions, velocities = [], []
        for k, rest in enumerate(self.samples):
            arm = rest @ self.rotation(k).T
            positions.append(self.position[k] + arm)
            if self.dim == 2:
                spin = self.angular_velocity[k] * np.column_stack([-arm[:, 1], arm[:, 0]])
            else:
                spin = np.cross(self.angular_velocity[k], arm)
            velocities.append(self.velocity[k] + spin)
        empty = np.zeros((0, self.dim))
        return BoundarySamples(position=np.concatenate(positions or [empty]),
                               velocity=np.concatenate(velocities or [empty]),
                               volume=self.sample_volume, owner=self.owner)

    def stable_dt(self) -> float:
        """``max_step``, and with samples the step that moves none of them more than 0.4 of
        their spacing (the fluid's CFL rule, applied to the solid)."""
        if not self.samples or self.sample_spacing is None:
            return self.max_step
        speed = float(np.abs(self.boundary_samples().velocity).max(initial=0.0)) * np.sqrt(
            self.dim)
        return min(self.max_step, 0.4 * self.sample_spacing / speed) if speed > 0 else (
            self.max_step)

    def free(self, t: float) -> NDArray[np.bool_]:
        """Which bodies move by themselves from time ``t``: dynamic ones, once let go."""
        return np.asarray(self.dynamic & (self.release <= t + 1e-12 * max(1.0, abs(t))))

    def step(self, t: float, dt: float) -> None:
        moving = self.free(t)
        held = self.dynamic & ~moving
        self.velocity[held] = 0.0  # held where placed: whatever it was handed is lost
        self.angular_velocity[held] = 0.0
        self.velocity[moving] += dt * (self.gravity + self.force[moving]
                                       / self.mass_of[moving, None])
        for k, body in enumerate(self.bodies):
            if body.path is not None:  # the velocity that carries it along its path
                self.velocity[k] = (self.placed[k] + body.path.at(t + dt)
                                    - self.position[k]) / dt
        for k, props in enumerate(self.properties):
            if not moving[k]:
                continue
            if self.dim == 2:
                self.angular_velocity[k] += dt * self.torque[k] / float(props.inertia)
                continue
            self.angular_velocity[k] = implicit_spin(
                quaternion_matrix(self.orientation[k]), np.asarray(props.inertia),
                self.angular_velocity[k], self.torque[k], dt)
        contacts = any(shape is not None for shape in self.shapes) and (
            self.walls or self.count() > 1)
        if contacts:
            frames = self._frames(moving)
            self.contacts = resolve_contacts(frames, self.shapes, self.walls,
                                             float(np.linalg.norm(self.gravity)) * dt, dt,
                                             self.contacts)
            self._take(frames)
        self.position += dt * self.velocity
        if self.dim == 2:
            self.orientation += dt * self.angular_velocity
        else:
            for k in range(self.count()):
                turned = multiply(rotation_quaternion(dt * self.angular_velocity[k]),
                                  self.orientation[k])
                self.orientation[k] = turned / np.linalg.norm(turned)
        for k, body in enumerate(self.bodies):
            if body.path is not None:  # exactly on its path, moving as the path does now
                self.position[k] = self.placed[k] + body.path.at(t + dt)
                self.velocity[k] = body.path.velocity(t + dt)
        if contacts:
            frames = self._frames(moving)
            separate(frames, self.shapes, self.walls)
            self.position[...] = frames.position[:, :self.dim]
        self.force.fill(0.0)
        self.torque.fill(0.0)
        self.t = t + dt
        self.steps += 1

    def _frames(self, moving: NDArray[np.bool_]) -> BodyFrames:
        """The bodies embedded in 3-D for the contact solver (``moving``: which are pushed)."""
        return BodyFrames.embed(
            self.position, self.velocity, np.array([self.rotation(k) for k in range(self.count())]),
            self.angular_velocity, [p.inertia for p in self.properties], self.mass_of,
            moving, restitution=np.array([b.restitution for b in self.bodies]),
            friction=np.array([b.friction for b in self.bodies]))

    def _take(self, frames: BodyFrames) -> None:
        """The velocities the contact solver left in ``frames``."""
        self.velocity[...] = frames.velocity[:, :self.dim]
        self.angular_velocity[...] = (frames.omega[:, 2] if self.dim == 2 else frames.omega)

    def state_dict(self) -> dict[str, Any]:
        return {"time": self.t, "steps": self.steps, "position": self.position.copy(),
                "orientation": self.orientation.copy(), "velocity": self.velocity.copy(),
                "angular_velocity": self.angular_velocity.copy(),
                "mass": self.mass_of.copy(), "offset": self.offset.copy(),
                "inertia": np.array([p.inertia for p in self.properties]),
                "contacts": {"keys": self.contacts.keys.copy(),
                             "normal": self.contacts.normal.copy(),
                             "tangent": self.contacts.tangent.copy()}}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.t, self.steps = float(state["time"]), int(state["steps"])
        for key in ("position", "orientation", "velocity", "angular_velocity"):
            getattr(self, key)[...] = np.asarray(state[key], dtype=np.float64)
        if "mass" in state:  # reshaped bodies (checkpoints before reshaping had none)
            self._restore_shapes(np.asarray(state["mass"], dtype=np.float64),
                                 np.asarray(state["offset"], dtype=np.float64),
                                 np.asarray(state["inertia"], dtype=np.float64))
        cache = state["contacts"]
        self.contacts = ContactCache(
            keys=np.asarray(cache["keys"], dtype=np.int64).reshape(-1, 3),
            normal=np.asarray(cache["normal"], dtype=np.float64).reshape(-1),
            tangent=np.asarray(cache["tangent"], dtype=np.float64).reshape(-1, 3))

    def _set_mass(self, k: int, properties: MassProperties,
                  offset: NDArray[np.float64]) -> None:
        """Body k's mass properties, and its shape and samples at ``offset`` from its
        centre of mass."""
        self.properties[k], self.mass_of[k], self.offset[k] = properties, properties.mass, offset
        base = self.bodies[k].shape
        self.shapes[k] = None if base is None else Shifted(base, tuple(map(float, offset)))
        if self.samples:
            self.samples[k] = self._rest_samples[k] + offset

    def _restore_shapes(self, masses: NDArray[np.float64], offsets: NDArray[np.float64],
                        inertias: NDArray[np.float64]) -> None:
        """Mass properties and shape offsets as a checkpoint has them."""
        for k in range(self.count()):
            if np.array_equal(offsets[k], self.offset[k]) and masses[k] == self.mass_of[k]:
                continue
            self._set_mass(k, MassProperties(
                mass=float(masses[k]), center=-offsets[k], volume=self.properties[k].volume,
                inertia=float(inertias[k]) if self.dim == 2 else inertias[k].copy()),
                offsets[k].copy())

    def count(self) -> int:
        return len(self.properties)

    def frame_arrays(self) -> dict[str, NDArray[Any]]:
        """All bodies together: ``pose`` (k, 3) in 2-D (x, y, θ) or (k, 7) in 3-D (x, y, z,
        qw, qx, qy, qz), ``velocity`` (k, 3 | 6: linear then angular), and the centres of
        mass as ``position``."""
        spin = self.angular_velocity.reshape(self.count(), -1)
        return {"position": self.position.copy(),
                "pose": np.hstack([self.position,
                                   self.orientation.reshape(self.count(), -1)]),
                "velocity": np.hstack([self.velocity, spin])}

    def frame_groups(self) -> dict[str, dict[str, NDArray[Any]]]:
        """One group per body, by its name: its ``pose`` and ``velocity`` (one row of
        :meth:`frame_arrays`), and its samples where they are now (``position``, with
        ``color`` and ``radius`` for drawing)."""
        whole = self.frame_arrays()
        samples = self.boundary_samples().position
        radius = 0.5 * (self.sample_spacing or 0.01)
        groups = {}
        for k, name in enumerate(self.names):
            mine = samples[self.owner == k] if self.samples else self.position[k:k + 1]
            groups[name] = {"position": mine,
                            "color": np.tile(self.bodies[k].color, (len(mine), 1)),
                            "radius": np.full(len(mine), radius),
                            "pose": whole["pose"][k], "velocity": whole["velocity"][k]}
        return groups

    def mass(self) -> float:
        return float(self.mass_of.sum())

    def momentum(self) -> NDArray[np.float64]:
        return np.asarray(self.mass_of @ self.velocity)

    def _angular_momentum(self, k: int) -> Any:
        """``x × m v + I ω`` of body k about the origin (a scalar in 2-D)."""
        x, p = self.position[k], self.mass_of[k] * self.velocity[k]
        spin = self.world_inertia(k) @ self.angular_velocity[k] if self.dim == 3 else (
            self.world_inertia(k) * self.angular_velocity[k])
        orbital = np.cross(x, p) if self.dim == 3 else x[0] * p[1] - x[1] * p[0]
        return orbital + spin

    def angular_momentum(self) -> NDArray[np.float64] | float:
        """``Σ x × m v + I ω`` about the origin, kg m²/s (a scalar in 2-D)."""
        total: Any = 0.0 if self.dim == 2 else np.zeros(3)
        for k in range(self.count()):
            total = total + self._angular_momentum(k)
        return total

    def kinetic_energy(self) -> float:
        energy = 0.5 * float(np.sum(self.mass_of * np.einsum("ij,ij->i", self.velocity,
                                                               self.velocity)))
        for k in range(self.count()):
            omega = self.angular_velocity[k]
            inertia = self.world_inertia(k)
            energy += 0.5 * float(omega @ inertia @ omega if self.dim == 3
                                  else inertia * omega * omega)
        return energy

    def potential_energy(self, t: float = 0.0) -> float:
        return -float(np.sum(self.mass_of * (self.position @ self.gravity)))

    def diagnostics(self, t: float) -> dict[str, float | int]:
        """Each body's mass and the height of its centre of mass (``<name>_mass``,
        ``<name>_height``)."""
        row: dict[str, float | int] = {}
        for k, name in enumerate(self.names):
            row[f"{name}_mass"] = float(self.mass_of[k])
            row[f"{name}_height"] = float(self.position[k, -1])
        return row
