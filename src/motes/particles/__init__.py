"""Particle systems (Witkin & Baraff) and the between-step operators that act on them
(Reeves' emitters and lifetimes, projections), as world models."""

from motes.particles.model import ParticleModel
from motes.particles.system import ParticleSystem

__all__ = ["ParticleModel", "ParticleSystem"]
