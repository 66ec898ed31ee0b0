"""The ``particles`` scene kind: groups, forces, colliders, constraints, emitters."""

from motes.scene.particles.schema import ParticleScene

__all__ = ["ParticleScene"]
