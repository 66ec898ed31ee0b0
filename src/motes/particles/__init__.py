"""Particle systems as world models."""

from motes.particles.model import ParticleModel

__all__ = ["ParticleModel"]
