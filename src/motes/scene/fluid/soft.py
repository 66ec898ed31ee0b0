"""The soft porous bodies of ``model = "fluid"`` scenes: sponges that squeeze.

Each ``[[porous]]`` entry with a ``[porous.soft]`` table is a deforming porous body (its
water, :class:`motes.porous.PorousBody`) carried by a model of its own, ``<name>``: one
node per sample, joined by damped springs to its axis neighbours and cell diagonals,
stepped by backward Euler, under gravity, held in the tank, its ``fixed`` faces held
where they start and its ``moved`` faces carried along the keyframes of the plate that
presses them. The nodes carry no colour, so movies draw the body's samples (darkened as
they wet), not its nodes twice.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from motes.contact.colliders import Box
from motes.coupling import Squeezing
from motes.forces import DampedSprings, Gravity
from motes.geometry.keyframes import Keyframes
from motes.particles import ParticleModel, ParticleSystem
from motes.particles.pins import MovingPins
from motes.porous import PorousBody
from motes.porous.lattice import lattice_springs
from motes.porous.model import PorousModel
from motes.scene.fluid.cloth import CLOTH_STEP
from motes.scene.fluid.porous_spec import FACES, PorousSpec, SoftSpec, porous_name
from motes.scene.fluid.schema import FluidScene
from motes.state import FieldSpec, Particles

__all__ = ["soft_models"]


def _face_samples(body: PorousBody, faces: Sequence[str]) -> NDArray[np.bool_]:
    """Samples on any of ``faces`` (their face of that side open)."""
    on = np.zeros(body.n, dtype=bool)
    for face in faces:
        column = FACES.index(face)
        if column >= body.faces.shape[1]:
            raise ValueError(f"face {face} does not exist in {body.dim}-D")
        on |= body.faces[:, column] < 0
    return on


def _nodes(scene: FluidScene, spec: PorousSpec, soft: SoftSpec, body: PorousBody,
           gravity: NDArray[np.float64], name: str) -> ParticleModel:
    """A soft body's nodes: springs, gravity, the tank, the held and pressed faces."""
    fixed, moved = _face_samples(body, soft.fixed), _face_samples(body, soft.moved)
    particles = Particles(body.dim, capacity=body.n, fields={"pinned": FieldSpec(default=0.0)})
    dry = body.material.solid_density * body.volume
    particles.add(body.rest_position, None, dry + body.water,
                  pinned=(fixed | moved).astype(np.float64))
    springs = DampedSprings.from_positions(lattice_springs(body.rest_position, body.spacing),
                                           particles.position, stiffness=soft.stiffness,
                                           damping=soft.damping)
    pins = []
    if soft.moved_by is not None:
        plate = next(b for b in scene.bodies if b.name == soft.moved_by)
        assert plate.motion is not None  # checked with the scene
        held = np.flatnonzero(moved)
        pins.append(MovingPins(held, particles.position[held].copy(), Keyframes(plate.motion)))
    colliders = []
    if scene.container is not None:
        upper = list(scene.container.upper)
        if scene.container.open_top:
            upper[-1] = 1e30
        colliders.append(Box(lower=scene.container.lower, upper=upper, restitution=0.0,
                             friction=spec.friction))
    system = ParticleSystem(particles=particles,
                            forces=[Gravity(acceleration=tuple(gravity)), springs],
                            colliders=colliders, projections=pins)
    return ParticleModel(system, "backward_euler", CLOTH_STEP, fps=scene.simulation.fps,
                         name=name)


def soft_models(scene: FluidScene, porous: PorousModel, gravity: NDArray[np.float64]
                ) -> list[tuple[ParticleModel, Squeezing]]:
    """Each soft porous body's nodes and the coupling that carries its pores on them
    (published at t = 0, so the fluid sees the body where its nodes are)."""
    found = []
    for k, spec in enumerate(scene.porous):
        if spec.soft is None:
            continue
        name = porous_name(spec, k)
        nodes = _nodes(scene, spec, spec.soft, porous.bodies[k], gravity, name)
        squeezing = Squeezing(porous, k, nodes, name=name, pores=spec.soft.pores)
        squeezing.publish(0.0)
        found.append((nodes, squeezing))
    return found
