"""Simulation: a world of one particle model (the single-model API, as before the world).

``Simulation(system=..., method="rk4", dt=..., fps=...)`` builds a :class:`~motes.world.World`
whose only model is a :class:`~motes.particles.ParticleModel` called ``particles``, and
keeps the single-model attributes (``system``, ``stepper``, ``steps``, ``rejected``,
``nfev``) on it.
"""

from __future__ import annotations

from collections.abc import Sequence

from motes.ode.base import Stepper
from motes.particles.model import ParticleModel
from motes.particles.system import ParticleSystem
from motes.world.world import Observer, World, WorldError

__all__ = ["Observer", "Simulation", "SimulationError"]

SimulationError = WorldError
"""The old name of :class:`motes.world.WorldError`."""


class Simulation(World):
    """Advance one particle system frame by frame.

    Parameters
    ----------
    system : ParticleSystem
    method : str or Stepper
        Integrator name (see :data:`motes.ode.METHODS`) or instance.
    dt : float, optional
        Fixed step size in s; for adaptive methods (``rk45``, ``bs23``) the first step,
        guessed when omitted. Fixed steps are shortened evenly so that every frame time
        is hit exactly.
    rtol, atol : float
        Tolerances of adaptive methods.
    fps : float
        Frames per second of the output.
    observers : sequence of Observer
        Called at frame 0 and after every frame.
    """

    def __init__(self, *, system: ParticleSystem, method: str | Stepper = "rk4",
                 dt: float | None = None, rtol: float = 1e-6, atol: float = 1e-9,
                 fps: float = 30.0, observers: Sequence[Observer] = ()) -> None:
        if not fps > 0:
            raise ValueError(f"fps must be > 0, got {fps}")
        model = ParticleModel(system, method, dt, rtol=rtol, atol=atol, fps=fps)
        super().__init__([model], fps=fps, observers=observers)
        self.particle_model = model

    @property
    def system(self) -> ParticleSystem:
        """The particle system."""
        return self.particle_model.system

    @property
    def stepper(self) -> Stepper:
        """The integrator instance."""
        return self.particle_model.stepper

    @property
    def rejected(self) -> int:
        """Rejected steps so far."""
        return self.particle_model.rejected

    @property
    def nfev(self) -> int:
        """Derivative evaluations so far."""
        return self.particle_model.nfev
