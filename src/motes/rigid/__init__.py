"""Solid bodies as world models: dynamic rigid bodies (with keyframed and fixed ones among
them) and kinematic (keyframed) obstacles."""

from motes.rigid.bodies import RigidBodies
from motes.rigid.body import Body
from motes.rigid.contact import Wall
from motes.rigid.kinematic import KinematicObstacles
from motes.rigid.mass import MassProperties
from motes.rigid.shapes import SHAPES, Ball, Box, Cylinder, MeshShape, Shape

__all__ = ["SHAPES", "Ball", "Body", "Box", "Cylinder", "KinematicObstacles", "MassProperties",
           "MeshShape", "RigidBodies", "Shape", "Wall"]
