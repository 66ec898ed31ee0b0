"""The built-in demo scene: soft jelly blocks made of damped springs, dropped into a box."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from motes.collide import Box
from motes.forces import DampedSprings, Gravity, LinearDrag
from motes.simulation import Simulation
from motes.state import FieldSpec, Particles
from motes.system import ParticleSystem

__all__ = ["JellyBox", "build_jelly_box", "lattice_springs"]


def lattice_springs(rows: int, cols: int, offset: int = 0) -> NDArray[np.int64]:
    """Structural and shear spring pairs of a ``rows × cols`` particle lattice, shape (m, 2).

    Particle ``(r, c)`` has index ``offset + r·cols + c``.
    """
    index = offset + np.arange(rows * cols).reshape(rows, cols)
    pairs = [
        np.column_stack([index[:, :-1].ravel(), index[:, 1:].ravel()]),    # horizontal
        np.column_stack([index[:-1, :].ravel(), index[1:, :].ravel()]),    # vertical
        np.column_stack([index[:-1, :-1].ravel(), index[1:, 1:].ravel()]),  # shear \
        np.column_stack([index[:-1, 1:].ravel(), index[1:, :-1].ravel()]),  # shear /
    ]
    return np.concatenate(pairs).astype(np.int64)


@dataclass(frozen=True, kw_only=True)
class JellyBox:
    """Parameters of the demo scene.

    Attributes
    ----------
    blocks : int
        Number of jelly blocks.
    size : int
        Particles per block edge.
    spacing : float
        Rest distance between neighbouring particles, m.
    stiffness, damping : float
        Spring ``k_s`` (N/m) and ``k_d`` (kg/s).
    particle_mass : float
        kg.
    """

    blocks: int = 3
    size: int = 7
    spacing: float = 0.06
    stiffness: float = 900.0
    damping: float = 0.6
    particle_mass: float = 0.02
    box_width: float = 2.0
    box_height: float = 1.6


def build_jelly_box(
    params: JellyBox | None = None, *, seed: int = 1
) -> tuple[Simulation, DampedSprings]:
    """Blocks of spring-connected particles thrown into a box under gravity.

    Each block starts at a random height, tilt and spin (from ``seed``), falls, bounces
    off the floor and walls (restitution 0.5, friction 0.4) and wobbles to rest.
    """
    p = params or JellyBox()
    rng = np.random.default_rng(seed)
    particles = Particles(
        2, capacity=p.blocks * p.size**2, fields={"color": FieldSpec(shape=(3,))}
    )
    grid = np.stack(np.meshgrid(np.arange(p.size), np.arange(p.size), indexing="ij"), axis=-1)
    local = (grid.reshape(-1, 2)[:, ::-1] - (p.size - 1) / 2) * p.spacing
    palette = np.array([[0.95, 0.45, 0.2], [0.25, 0.65, 0.95], [0.45, 0.85, 0.35],
                        [0.9, 0.35, 0.65], [0.95, 0.8, 0.25]])
    pairs = []
    for block in range(p.blocks):
        angle = rng.uniform(-0.6, 0.6)
        rotation = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
        center = np.array([
            (block + 0.5) * p.box_width / p.blocks + rng.uniform(-0.05, 0.05),
            p.box_height * rng.uniform(0.55, 0.85),
        ])
        spin = rng.uniform(-4.0, 4.0)
        offset_positions = local @ rotation.T
        rotation_velocity = np.column_stack([-offset_positions[:, 1], offset_positions[:, 0]])
        velocity = np.array([rng.uniform(-0.3, 0.3), rng.uniform(-0.5, 1.0)]) + spin * (
            rotation_velocity
        )
        pairs.append(lattice_springs(p.size, p.size, offset=particles.n))
        particles.add(center + offset_positions, velocity, p.particle_mass,
                      color=palette[block % len(palette)])
    springs = DampedSprings.from_positions(
        np.concatenate(pairs), particles.position, stiffness=p.stiffness, damping=p.damping
    )
    system = ParticleSystem(
        particles=particles,
        forces=[Gravity(acceleration=(0.0, -9.81)), springs, LinearDrag(coefficient=0.002)],
        colliders=[Box(lower=(0.0, 0.0), upper=(p.box_width, p.box_height), restitution=0.5,
                       friction=0.4)],
    )
    return Simulation(system=system, method="rk4", dt=1.0 / 1200.0, fps=30.0), springs
