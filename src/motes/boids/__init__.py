"""Flocking: Reynolds' boids (a steering force) and the Vicsek model (a heading rule)."""

from motes.boids.flock import Flock, Goal
from motes.boids.observables import cluster_count, nearest_neighbor_distance, polarization
from motes.boids.vicsek import VicsekAlignment

__all__ = ["Flock", "Goal", "VicsekAlignment", "cluster_count", "nearest_neighbor_distance",
           "polarization"]
