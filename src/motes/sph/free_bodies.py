"""Free rigid bodies moved inside a pressure solve (strong coupling).

A weakly coupled body (Akinci et al. 2012) feels the pressure after the fluid has solved
for it, with the body's velocity held fixed; the fluid it displaces then acts as an
added mass the body never saw. Once that added mass exceeds the body's own — a heavy
body on the film of fluid under it, a light one in a narrow gap — the exchange is
unstable (Causin, Gerbeau & Nobile 2005, *Added-mass effect in the design of
partitioned algorithms for fluid-structure problems*). Gissler et al. 2019 (*Interlinked
SPH pressure solvers for strong fluid-rigid coupling*, ACM TOG 38(1)) let the body move
with the pressure being solved for. :class:`BodyResponse` does that for the DFSPH solves:
every pressure change δk the solver applies to the fluid also gives the samples of free
bodies the equal and opposite impulse, each body the sum of them, and its samples the
velocity of the body's new motion — which the solver's next residual then sees. The
forces the bodies are handed after the step are the same pair forces as before, so fluid
and bodies still keep their momentum to round-off.

Symbols: ``J_ib = (2 δk_i / Δt) m_i V_b ∇W_ib`` the impulse on sample b from particle i
(the reaction to ``Δv_i = −(1/Δt) V_b 2 δk_i ∇W_ib``, DFSPH's mirrored boundary
pressure); ``Δv_B = Σ J / M_B``, ``Δω_B = I_B⁻¹ Σ r × J``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from motes.sph.neighbourhood import Neighbourhood

__all__ = ["BodyResponse"]


class BodyResponse:
    """The free bodies of one fluid step and their samples' velocities through its solves.

    Parameters
    ----------
    hood : Neighbourhood
        The step's neighbourhood; its ``free_bodies`` must be set.

    Attributes
    ----------
    velocity : ndarray, shape (m, 3)
        Every boundary sample's velocity as the solver should see it now, m/s: the
        published ones, and for free bodies' samples their bodies' motion so far.
    linear, angular : ndarray, shape (B, 3)
        The change of each body's velocity and angular velocity so far (all of it: the
        fluid's pressure and :meth:`accelerate`), m/s and rad/s.
    """

    def __init__(self, hood: Neighbourhood) -> None:
        bodies = hood.free_bodies
        assert bodies is not None
        n, count = hood.n, len(bodies.inverse_mass)
        self.bodies, self.count = bodies, count
        body_of = np.full(len(hood.boundary_volume), -1)
        body_of[bodies.sample] = bodies.owner
        # The listed pairs (particle i, sample b) where b belongs to a free body.
        touching = np.flatnonzero(hood.indices >= n)
        sample = hood.indices[touching] - n
        keep = body_of[sample] >= 0
        pair, sample = touching[keep], sample[keep]
        particle = np.searchsorted(hood.starts, pair, side="right") - 1  # the CSR row
        self._particle = particle
        self._body = body_of[sample]
        self._weight = (hood.mass[particle] * hood.boundary_volume[sample])[:, None] * (
            hood.gradients[pair])
        self._arm = hood.position[n + sample] - bodies.centre[self._body]
        self._sample_arm = hood.position[n + bodies.sample] - bodies.centre[bodies.owner]
        self.velocity = hood.boundary_velocity.copy()
        self.linear, self.angular = np.zeros((count, 3)), np.zeros((count, 3))

    def accelerate(self, dt: float) -> None:
        """Move the free bodies' samples on by what everything but the fluid does in ``dt``
        (their bodies' ``acceleration``)."""
        self.velocity[self.bodies.sample] += dt * self.bodies.acceleration[self.bodies.owner]
        self.linear += dt * self.bodies.acceleration

    def push(self, change: NDArray[np.float64], dt: float) -> None:
        """The bodies' answer to the pressure change ``change`` (δk per particle, the solve's
        units) applied to the fluid by ``−(1/Δt) Σ_b V_b 2 δk_i ∇W_ib``."""
        if not len(self._particle):
            return
        impulse = (2.0 / dt) * change[self._particle, None] * self._weight
        self._move(self._body, self._arm, impulse)

    def kick(self, impulse: NDArray[np.float64]) -> None:
        """The bodies' answer to impulses (m, 3), N s, on the boundary samples (those on
        free bodies count)."""
        sample = self.bodies.sample
        self._move(self.bodies.owner, self._sample_arm, impulse[sample])

    def _move(self, body: NDArray[np.int64], arm: NDArray[np.float64],
              impulse: NDArray[np.float64]) -> None:
        """Give each body the impulses (k, 3) at lever arms (k, 3) of its own (``body``)."""
        torque = np.cross(arm, impulse)
        linear = np.empty((self.count, 3))
        angular = np.empty((self.count, 3))
        for axis in range(3):  # bincount sums in a fixed order: the same on any thread count
            linear[:, axis] = np.bincount(body, impulse[:, axis], self.count)
            angular[:, axis] = np.bincount(body, torque[:, axis], self.count)
        dv = linear * self.bodies.inverse_mass[:, None]
        dw = np.einsum("bij,bj->bi", self.bodies.inverse_inertia, angular)
        self.linear += dv
        self.angular += dw
        owner = self.bodies.owner
        self.velocity[self.bodies.sample] += dv[owner] + np.cross(dw[owner], self._sample_arm)
