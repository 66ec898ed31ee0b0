"""PorousModel: porous bodies (static, kinematic or carried) and the water in them, as a
world model.

The water's exchange with a fluid (absorption, transport, dripping) is the wetting
coupling's (:class:`motes.coupling.Wetting`); a body that is also a rigid body is carried
by the soaking coupling (:class:`motes.coupling.Soaking`). The model moves its kinematic
bodies and reports what they hold.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motes.geometry.samples import BoundarySamples
from motes.porous.body import PorousBody
from motes.world.model import Model

__all__ = ["PorousModel", "sample_arrays"]


def sample_arrays(bodies: Sequence[PorousBody]) -> dict[str, NDArray[Any]]:
    """The bodies' samples for ``run.h5``, all bodies together.

    ``color`` is the albedo darkened by saturation (``c_dry (1 − a S)``: a water film
    lowers diffuse reflectance), ``gloss`` the highlight strength rising from matte when
    dry to wet sheen (``0.05 + 0.6 S``), ``body`` the index of each sample's body.
    """
    saturation = np.concatenate([b.saturation for b in bodies])
    dry = np.concatenate([np.tile(b.material.dry_color, (b.n, 1)) for b in bodies])
    darkening = np.concatenate([np.full(b.n, b.material.wet_darkening) for b in bodies])
    return {
        "position": np.concatenate([b.position for b in bodies]),
        "saturation": saturation,
        "water": np.concatenate([b.water for b in bodies]),
        "buffer": np.concatenate([b.buffer for b in bodies]),
        "color": dry * (1.0 - darkening * saturation)[:, None],
        "gloss": 0.05 + 0.6 * saturation,
        "radius": np.concatenate([np.full(b.n, 0.5 * b.spacing) for b in bodies]),
        "body": np.concatenate([np.full(b.n, k) for k, b in enumerate(bodies)]),
    }


class PorousModel(Model):
    """Porous bodies; a kinematic one follows its path as the world steps.

    Parameters
    ----------
    bodies : sequence of PorousBody
    name : str
    """

    def __init__(self, bodies: Sequence[PorousBody], *, name: str = "porous") -> None:
        if not bodies:
            raise ValueError("a porous model needs at least one body")
        self.bodies, self.name = list(bodies), name
        self.dim = self.bodies[0].dim
        self.t = 0.0

    def step(self, t: float, dt: float) -> None:
        """Kinematic bodies to where their paths have them at ``t + dt``."""
        self.t = t + dt
        for body in self.bodies:
            body.move_to(self.t)
        self.steps += 1

    def boundary_samples(self) -> BoundarySamples:
        """Every body's samples now, in body order (lattice volumes: to a fluid a porous
        body is frozen fluid of its own lattice, as the tank's walls are)."""
        bodies = self.bodies
        return BoundarySamples(
            position=np.concatenate([b.position for b in bodies]),
            velocity=np.concatenate([b.velocity for b in bodies]),
            volume=np.concatenate([np.full(b.n, b.volume) for b in bodies]),
            owner=np.concatenate([np.full(b.n, k) for k, b in enumerate(bodies)]),
            moving=any(b.moving for b in bodies))

    def water(self) -> dict[str, float]:
        """Pore water and buffered (and dripping) water of every body, kg (kg/m in 2-D)."""
        return {"absorbed_water": sum(float(b.water.sum()) for b in self.bodies),
                "buffered_water": sum(float(b.buffer.sum() + b.drip.sum())
                                      for b in self.bodies)}

    def mass(self) -> float:
        """The water the bodies hold, kg (a carried body's dry mass is its rigid body's)."""
        return sum(b.total_water() for b in self.bodies)

    def state_dict(self) -> dict[str, Any]:
        return {"time": self.t, "steps": self.steps,
                "bodies": {str(k): body.get_state() for k, body in enumerate(self.bodies)}}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.t, self.steps = float(state["time"]), int(state.get("steps", 0))
        for k, body in enumerate(self.bodies):
            body.set_state(state["bodies"][str(k)])
            body.move_to(self.t)

    def count(self) -> int:
        return sum(b.n for b in self.bodies)

    def frame_arrays(self) -> dict[str, NDArray[Any]]:
        return sample_arrays(self.bodies)
