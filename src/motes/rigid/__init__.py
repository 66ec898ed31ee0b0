"""Solid bodies as world models: today kinematic (keyframed) obstacles."""

from motes.rigid.kinematic import KinematicObstacles

__all__ = ["KinematicObstacles"]
