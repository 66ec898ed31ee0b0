"""Solid bodies as world models: dynamic rigid bodies and kinematic (keyframed) obstacles."""

from motes.rigid.bodies import RigidBodies
from motes.rigid.kinematic import KinematicObstacles
from motes.rigid.mass import MassProperties

__all__ = ["KinematicObstacles", "MassProperties", "RigidBodies"]
