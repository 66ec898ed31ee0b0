"""Forces: unary fields, n-ary springs, user callables; one protocol for all."""

from motes.forces.applied import AppliedLoads
from motes.forces.base import ConservativeForce, Force, ForceContext
from motes.forces.fields import (
    Attractor,
    Buoyancy,
    CurlNoise,
    Gravity,
    LinearDrag,
    Vortex,
    Wind,
)
from motes.forces.pair import LennardJones, SoftRepulsion
from motes.forces.springs import DampedSprings
from motes.forces.user import CallableForce

__all__ = [
    "AppliedLoads",
    "Attractor",
    "Buoyancy",
    "CallableForce",
    "ConservativeForce",
    "CurlNoise",
    "DampedSprings",
    "Force",
    "ForceContext",
    "Gravity",
    "LennardJones",
    "LinearDrag",
    "SoftRepulsion",
    "Vortex",
    "Wind",
]
