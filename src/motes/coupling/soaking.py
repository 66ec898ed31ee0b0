"""Porous bodies that are rigid bodies: a sponge that floats, soaks, grows heavy and settles.

A world coupling joining porous bodies of a :class:`~motes.porous.PorousModel` (their
water) to rigid bodies of a :class:`~motes.rigid.RigidBodies` (their motion), pair by
pair. In its publish phase, before every step and at every frame's end:

1. **Mass follows the water.** Each lattice cell i of side d (volume V = d^dim) at rest
   offset r_i from the shape's centre weighs ``m_i = ρ_s V + w_i``: the dry skeleton (ρ_s
   the material's bulk dry density) plus the pore, buffered and dripping water w_i it
   holds. The body's mass is ``M = Σ m_i``, its centre of mass ``c = Σ m_i r_i / M`` and
   its inertia about c that of the cubes, ``Σ m_i (|r_i − c|² E − (r_i − c)(r_i − c)ᵀ) +
   M d²/6 E`` (2-D: the polar ``Σ m_i |r_i − c|² + M d²/6``). Body mass minus dry mass
   is the water held, to round-off, in every frame.
2. **Momentum comes and goes with the water.** The momentum that absorbed particles
   brought and drops took (booked on the porous body by the wetting coupling:
   :meth:`PorousBody.add_inflow`) is handed to the rigid body with its new mass
   (:meth:`RigidBodies.reshape`), so fluid plus body keep their linear and angular
   momentum across absorption and dripping.
3. **The pores go where the body is.** The porous body is placed in the rigid body's
   frame, each sample moving at ``v + ω × r`` (the fluid's boundary and the drops use it).

The fluid's pressure on the porous samples reaches the rigid body through
:class:`~motes.coupling.RigidFluid` (the samples are the porous body's, seen as frozen
fluid of its lattice).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motes.porous.body import PorousBody
from motes.porous.model import PorousModel
from motes.rigid.bodies import RigidBodies
from motes.rigid.mass import MassProperties
from motes.world.coupling import Coupling

__all__ = ["Soaking", "lattice_properties"]


def lattice_properties(offset: NDArray[np.float64], cell_mass: NDArray[np.float64],
                       spacing: float) -> MassProperties:
    """Mass properties of lattice cubes (squares in 2-D).

    Parameters
    ----------
    offset : ndarray, shape (n, d)
        Cell centres, m.
    cell_mass : ndarray, shape (n,)
        Each cell's mass, kg (kg/m in 2-D).
    spacing : float
        The cells' side d, m.

    Returns
    -------
    MassProperties
        Mass, centre of mass (in the frame of ``offset``), inertia about it (a cube's
        own ``m d²/6`` about each axis added), volume ``n d^d``.
    """
    n, dim = offset.shape
    total = float(cell_mass.sum())
    center = cell_mass @ offset / total
    arm = offset - center
    own = total * spacing * spacing / 6.0
    volume = n * spacing**dim
    if dim == 2:
        inertia: Any = float(cell_mass @ np.einsum("ij,ij->i", arm, arm)) + own
    else:
        second = np.einsum("i,ij,ik->jk", cell_mass, arm, arm)
        inertia = (np.trace(second) + own) * np.eye(3) - second
    return MassProperties(mass=total, center=center, inertia=inertia, volume=volume)


class Soaking(Coupling):
    """Carries porous bodies with rigid bodies, whose mass is theirs plus the water held.

    Parameters
    ----------
    porous : PorousModel
    bodies : RigidBodies
    pairs : sequence of (int, int)
        (porous body, rigid body) indices; each porous body must be ``carried`` and its
        rigid body dynamic.
    """

    name = "soaking"

    def __init__(self, porous: PorousModel, bodies: RigidBodies,
                 pairs: Sequence[tuple[int, int]]) -> None:
        self.porous, self.bodies = porous, bodies
        self.pairs = [(int(j), int(k)) for j, k in pairs]
        if not self.pairs:
            raise ValueError("soaking needs at least one (porous body, rigid body) pair")
        self._centres, self._dry = [], []
        for j, k in self.pairs:
            body = porous.bodies[j]
            if not body.carried or not bodies.dynamic[k]:
                raise ValueError(f"porous body {j} must be carried and rigid body "
                                 f"{bodies.names[k]} dynamic")
            rest = body.rest_position
            self._centres.append(0.5 * (rest.min(axis=0) + rest.max(axis=0)))
            self._dry.append(body.material.solid_density * body.volume)

    def properties(self, pair: int) -> MassProperties:
        """Mass properties of a pair's body now: skeleton plus held water, in the frame of
        the lattice's centre."""
        j, _ = self.pairs[pair]
        body = self.porous.bodies[j]
        held = body.water + body.buffer + body.drip
        return lattice_properties(body.rest_position - self._centres[pair],
                                  self._dry[pair] + held, body.spacing)

    def dry_mass(self, pair: int) -> float:
        """The pair's skeleton alone, kg (kg/m in 2-D)."""
        return self._dry[pair] * self.porous.bodies[self.pairs[pair][0]].n

    def publish(self, t: float) -> None:
        for pair, (j, k) in enumerate(self.pairs):
            body = self.porous.bodies[j]
            properties = self.properties(pair)
            linear, angular = body.take_inflow()
            # Unchanged mass and no inflow: leave the body's velocity exactly as it is
            # (p / m' would round it), so publishing twice at one time, or after a
            # resume, changes nothing.
            if (properties.mass != self.bodies.mass_of[k]
                    or not np.array_equal(properties.center, -self.bodies.offset[k])
                    or np.any(linear) or np.any(angular)):
                self.bodies.reshape(k, properties, impulse=linear, angular_impulse=angular)
            self._place(body, pair, k)

    def _place(self, body: PorousBody, pair: int, k: int) -> None:
        """The porous body in rigid body k's frame, its samples moving with it."""
        bodies = self.bodies
        rotation, x = bodies.rotation(k), bodies.position[k]
        # The lattice's centre sits at the shape's centre, x + R·offset.
        shift = x + rotation @ bodies.offset[k] - rotation @ self._centres[pair]
        body.place(rotation, shift)
        arm = body.position - x  # the samples' velocities, v + ω × r, from where they are
        omega = bodies.angular_velocity[k]
        spin = (omega * np.column_stack([-arm[:, 1], arm[:, 0]]) if bodies.dim == 2
                else np.cross(omega, arm))
        body.velocity[...] = bodies.velocity[k] + spin

    def books(self) -> dict[str, float]:
        """Each carried body's water held: its mass less its skeleton's, kg."""
        return {f"{self.bodies.names[k]}_water": float(self.bodies.mass_of[k])
                - self.dry_mass(pair) for pair, (_, k) in enumerate(self.pairs)}
