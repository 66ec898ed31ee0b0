"""Forces: unary fields, n-ary springs, user callables; one protocol for all."""

from motes.forces.base import ConservativeForce, Force, ForceContext
from motes.forces.fields import Buoyancy, CurlNoise, Gravity, LinearDrag
from motes.forces.pair import LennardJones, SoftRepulsion
from motes.forces.springs import DampedSprings
from motes.forces.user import CallableForce

__all__ = [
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
]
