"""One SPH time step, written out (after SPlisHSPlasH's step sequence), with the CFL rule.

Per step, from positions x and velocities v at time t:

1. neighbour search and densities at x (fluid and boundary samples);
2. the pressure solver's divergence solve on v (DFSPH; nothing for WCSPH);
3. non-pressure accelerations: the system's forces (gravity, wind, any motes force) and
   the fluid's viscosity;
4. ``v* = v + Δt a``;
5. the pressure solver's density solve on v* (WCSPH: ``v* += Δt a_p`` from the Tait
   equation; DFSPH: the constant-density solve);
6. ``x' = x + Δt v̂*`` (v̂ the XSPH-smoothed velocity, or v* itself), ``v' = v*``;
7. the next step from the CFL rule ``Δt = λ · spacing / max|v'|`` (Koschier et al. 2019,
   λ = 0.4), clamped to ``[min_step, max_step]``, to the solver's own limit, to the
   explicit viscosity's (:meth:`SPHFluid.viscous_step_limit`) and to ``growth ×`` the
   last step.

The stepper is ``adaptive`` in the driver's sense: every step is accepted and proposes
the next step size, and frame times are still hit exactly.
"""

from __future__ import annotations

import math
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from motes.ode.base import OdeSystem, StepInfo, Stepper
from motes.particles.system import ParticleSystem
from motes.sph import _kernels
from motes.sph.fluid import SPHFluid
from motes.sph.pressure import WCSPH, PressureSolver

__all__ = ["SPHStepper"]


class SPHStepper(Stepper):
    """Advance a :class:`~motes.particles.system.ParticleSystem` of fluid particles by SPH steps.

    The stepper owns the pressure solver; the fluid holds the data and hands the solver
    its :class:`~motes.sph.neighbourhood.Neighbourhood` each step.

    Parameters
    ----------
    fluid : SPHFluid
    pressure : PressureSolver
        :class:`~motes.sph.pressure.WCSPH` (default) or :class:`~motes.sph.pressure.DFSPH`.
    courant : float
        λ of the CFL rule.
    min_step, max_step : float
        Bounds of the step size, s.
    growth : float
        Largest factor by which one step may exceed the last. Starting small and growing
        gives the pressure solve steps in which to build a tall column's hydrostatic
        pressure (a/80 dam break: Jacobi cannot do it in one 2 ms step of 100 iterations).
    """

    name: ClassVar[str] = "sph"
    order: ClassVar[int] = 1
    adaptive: ClassVar[bool] = True

    def __init__(self, fluid: SPHFluid, pressure: PressureSolver | None = None,
                 courant: float = 0.4, min_step: float = 1e-6, max_step: float = 5e-3,
                 growth: float = 1.25) -> None:
        if not (courant > 0 and 0 < min_step <= max_step and growth >= 1):
            raise ValueError("need courant > 0, 0 < min_step ≤ max_step and growth ≥ 1")
        self.pressure = pressure if pressure is not None else WCSPH()
        self.fluid, self.courant, self.growth = fluid, courant, growth
        self.min_step, self.max_step = min_step, max_step
        self._out: NDArray[np.float64] | None = None
        self._derivative: NDArray[np.float64] | None = None

    def step(self, system: OdeSystem, t: float, y: NDArray[np.float64], dt: float
             ) -> tuple[NDArray[np.float64], StepInfo]:
        if not isinstance(system, ParticleSystem):
            raise TypeError("the SPH stepper advances a ParticleSystem of fluid particles")
        fluid, particles = self.fluid, system.particles
        n, dim = particles.n, particles.dim
        size = n * dim
        if self._out is None or self._out.shape != y.shape:
            self._out, self._derivative = np.empty_like(y), np.empty_like(y)
        out, derivative = self._out, self._derivative
        assert derivative is not None
        position = y[:size].reshape(n, dim)
        hood = fluid.update(position, particles.mass, particles.id)
        velocity = np.zeros((n, 3))
        velocity[:, :dim] = y[size:].reshape(n, dim)
        self.pressure.divergence_solve(hood, velocity, dt)
        # The system's forces see the divergence-free velocities, as the fluid's own do.
        out[:size] = y[:size]
        out[size:] = velocity[:, :dim].reshape(-1)
        system.derivative(t, out, derivative)
        acceleration = np.zeros((n, 3))
        acceleration[:, :dim] = derivative[size:].reshape(n, dim)
        fluid.nonpressure_accelerations(velocity, acceleration)
        velocity += dt * acceleration
        self.pressure.density_solve(hood, velocity, dt)
        moving = fluid.smoothed(velocity)
        out[:size] = (position + dt * moving[:, :dim]).reshape(-1)
        out[size:] = velocity[:, :dim].reshape(-1)
        speed = _kernels.max_speed(velocity)
        return out, StepInfo(accepted=True, nfev=1, dt_next=self.next_step(speed, dt))

    def next_step(self, max_speed: float, last: float = math.inf) -> float:
        """The CFL step for the fastest particle speed, within the bounds, s."""
        limit = self.courant * self.fluid.spacing / max_speed if max_speed > 0 else math.inf
        limit = min(limit, self.pressure.max_step(self.fluid.spacing),
                    self.fluid.viscous_step_limit(), self.max_step, self.growth * last)
        return max(self.min_step, limit)

    def reset(self) -> None:
        # A collider nudged a few particles: the solver's warm start is still the best
        # guess there is (its arrays are re-sized whenever the particle count changes).
        pass

    def get_state(self) -> dict[str, Any]:
        return {"pressure": self.pressure.get_state()}

    def set_state(self, state: dict[str, Any]) -> None:
        self.pressure.set_state(state.get("pressure", {}))
