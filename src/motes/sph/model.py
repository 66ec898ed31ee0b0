"""FluidModel: SPH fluid particles, stepped by :class:`SPHStepper`, as a world model."""

from __future__ import annotations

from motes.particles.model import ParticleModel
from motes.particles.system import ParticleSystem
from motes.sph.fluid import SPHFluid
from motes.sph.stepper import SPHStepper

__all__ = ["FluidModel"]


class FluidModel(ParticleModel):
    """A particle system of fluid particles advanced by SPH steps (an adaptive step: the
    CFL rule's proposal is its :meth:`stable_dt`).

    Parameters
    ----------
    system : ParticleSystem
        The fluid particles with their external forces, colliders and operators
        (nozzles, drains).
    stepper : SPHStepper
    dt : float
        First step, s.
    fps : float
    name : str
    """

    def __init__(self, system: ParticleSystem, stepper: SPHStepper, dt: float, *,
                 fps: float = 30.0, name: str = "fluid") -> None:
        super().__init__(system, stepper, dt, fps=fps, name=name)
        self.fluid: SPHFluid = stepper.fluid
        self.pressure = stepper.pressure

    def diagnostics(self, t: float) -> dict[str, float | int]:
        """Density errors, fluid volume and the pressure solver's last iterations."""
        summary = self.fluid.state_summary()
        return {"mean_density_error": summary["mean_density_error"],
                "max_density_error": summary["max_density_error"],
                "volume": summary["volume"],
                "iterations": self.pressure.summary().get("density_iterations", 0)}
