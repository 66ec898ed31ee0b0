"""Solid bodies as a world model: rigid bodies, dynamic ones and, among them, bodies that are
not dynamic (fixed, or carried along keyframes: a fluid scene's spheres and moving meshes)."""

from motes.rigid.bodies import RigidBodies
from motes.rigid.body import Body
from motes.rigid.contact import Wall
from motes.rigid.mass import MassProperties
from motes.rigid.shapes import SHAPES, Ball, Box, Cylinder, MeshShape, Shape

__all__ = ["SHAPES", "Ball", "Body", "Box", "Cylinder", "MassProperties",
           "MeshShape", "RigidBodies", "Shape", "Wall"]
