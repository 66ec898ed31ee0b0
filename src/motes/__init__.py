"""motes: physically-based particle animation.

The public names resolve lazily, so ``import motes`` (and ``motes --help``) stays fast
and Numba compiles nothing until a feature is used.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

_EXPORTS: dict[str, str] = {
    "integrate": "motes.ode",
    "OdeResult": "motes.ode",
    "METHODS": "motes.ode",
    "get_stepper": "motes.ode",
    "ButcherTableau": "motes.ode",
    "NonFiniteStateError": "motes.ode",
    "Particles": "motes.state",
    "ParticleSystem": "motes.particles.system",
    "Simulation": "motes.world.simulation",
    "World": "motes.world",
    "Model": "motes.world",
    "Coupling": "motes.world",
    "ParticleModel": "motes.particles",
    "Gravity": "motes.forces",
    "LinearDrag": "motes.forces",
    "DampedSprings": "motes.forces",
    "CallableForce": "motes.forces",
    "Plane": "motes.contact.colliders",
    "Sphere": "motes.contact.colliders",
    "Box": "motes.contact.colliders",
    "sweep": "motes.sweeps",
    "run": "motes.app.notebook",
    "open": "motes.app.notebook",
    "Run": "motes.app.notebook",
    "start": "motes.app.notebook",
}

__all__ = [
    "METHODS",
    "Box",
    "ButcherTableau",
    "CallableForce",
    "Coupling",
    "DampedSprings",
    "Gravity",
    "LinearDrag",
    "Model",
    "NonFiniteStateError",
    "OdeResult",
    "ParticleModel",
    "ParticleSystem",
    "Particles",
    "Plane",
    "Run",
    "Simulation",
    "Sphere",
    "World",
    "__version__",
    "get_stepper",
    "integrate",
    "open",
    "run",
    "start",
    "sweep",
]

if TYPE_CHECKING:
    from motes.app.notebook import Run, open, run, start
    from motes.contact.colliders import Box, Plane, Sphere
    from motes.forces import CallableForce, DampedSprings, Gravity, LinearDrag
    from motes.ode import (
        METHODS,
        ButcherTableau,
        NonFiniteStateError,
        OdeResult,
        get_stepper,
        integrate,
    )
    from motes.particles import ParticleModel, ParticleSystem
    from motes.state import Particles
    from motes.sweeps import sweep
    from motes.world import Coupling, Model, World
    from motes.world.simulation import Simulation


def __getattr__(name: str) -> Any:
    try:
        module = _EXPORTS[name]
    except KeyError:
        raise AttributeError(f"module 'motes' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value
