"""Archimedes for a floating 2-D slab (REFERENCES §7.3: a 2:1 slab is upright-stable): a
box body 0.2 m wide and 0.1 m tall (10 spacings), density ratio s, released at rest 5 mm
above a pool 0.5 m deep in a 1 m tank, settles with draft s·H (within 5 %, mean of the
third second).

The water level is read as the mean of the top particle of each column away from the
slab plus half a spacing. That estimator reads a pool without a body 3.4 mm (a third of a
spacing) low, because SPH's free-surface row sits below the lattice's top face. The
pool-alone level at the same resolution calibrates it, so the draft compares like with
like. The slab's samples lie half a spacing inside its faces, because the fluid keeps
half a spacing from samples as it does from the tank's walls. With samples on the faces,
the body displaced a skin of water around itself as well, and when released half a
spacing above the water it was thrown out at once.
"""

from __future__ import annotations

import numpy as np
import pytest

from motes.contact.colliders import Box
from motes.coupling import RigidFluid, SolidBoundary
from motes.forces import Gravity
from motes.particles.system import ParticleSystem
from motes.rigid import Body, RigidBodies
from motes.rigid import mass as shapes
from motes.sph import DFSPH, FluidModel, SPHFluid, SPHStepper, container_samples, fluid_block
from motes.sph.boundary import boundary_volumes
from motes.state import Particles
from motes.world import Coupling, Model, World

S, WIDTH, HEIGHT, DEPTH = 0.01, 0.2, 0.1, 0.5


def _box_surface(size: list[float]) -> np.ndarray:
    """Samples a spacing apart on the perimeter of a box centred at the origin (2-D)."""
    w, h = size
    xs = np.linspace(-w / 2, w / 2, round(w / S) + 1)
    ys = np.linspace(-h / 2, h / 2, round(h / S) + 1)[1:-1]
    return np.concatenate([np.column_stack([xs, np.full_like(xs, -h / 2)]),
                           np.column_stack([xs, np.full_like(xs, h / 2)]),
                           np.column_stack([np.full_like(ys, -w / 2), ys]),
                           np.column_stack([np.full_like(ys, w / 2), ys])])


def _pool(ratio: float | None):
    """The tank and pool, with a slab of density ratio ``ratio`` above it (or none)."""
    walls = container_samples([0.0, 0.0], [1.0, 1.0], S)
    lattice = SPHFluid(spacing=S, dim=2).lattice_volume
    samples, volumes = [walls], [np.full(len(walls), lattice)]
    start = np.array([0.5, DEPTH + 0.005 + HEIGHT / 2])
    if ratio is not None:
        rest = _box_surface([WIDTH - S, HEIGHT - S])  # half a spacing inside the faces
        volume = boundary_volumes(rest, 2.0 * S, 2)
        samples.append(rest + start)
        volumes.append(volume)
    fluid = SPHFluid(spacing=S, dim=2, viscosity=1e-3, boundary=np.concatenate(samples),
                     boundary_volume=np.concatenate(volumes))
    block = fluid_block([0.0, 0.0], [1.0, DEPTH], S)
    particles = Particles(2, capacity=len(block))
    particles.add(block, None, fluid.particle_mass)
    system = ParticleSystem(particles=particles, forces=[Gravity(acceleration=(0.0, -9.81))],
                            colliders=[Box(lower=[0.0, 0.0], upper=[1.0, 1e30],
                                           restitution=0.0)])
    water = FluidModel(system, SPHStepper(fluid, DFSPH(), max_step=2e-3), 1e-4, fps=20.0)
    models: list[Model] = [water]
    couplings: list[Coupling] = []
    slab = None
    if ratio is not None:
        density = ratio * fluid.rest_density
        slab = RigidBodies([Body(properties=shapes.box([WIDTH, HEIGHT], density))], [start],
                           gravity=[0.0, -9.81], samples=[rest], sample_volume=[volume],
                           sample_spacing=S, max_step=2e-3)
        models.append(slab)
        couplings += [SolidBoundary(fluid, [(slab.boundary_samples, [len(walls)])]),
                      RigidFluid(water, slab, [len(walls)])]
    return World(models, couplings, fps=20.0), particles, slab


def _level(particles: Particles) -> float:
    x = particles.position
    far = np.abs(x[:, 0] - 0.5) > 0.25
    columns = np.floor(x[far, 0] / S).astype(np.int64)
    tops = np.full(columns.max() + 1, -np.inf)
    np.maximum.at(tops, columns, x[far, 1])
    return float(tops[np.isfinite(tops)].mean() + 0.5 * S)


@pytest.fixture(scope="module")
def level_bias() -> float:
    world, particles, _ = _pool(None)
    world.run(frames=40)
    return _level(particles) - DEPTH


@pytest.mark.slow
@pytest.mark.parametrize("ratio", [0.5, 0.75])
def test_a_floating_slab_settles_at_the_archimedes_draft(ratio, level_bias):
    assert -0.5 * S < level_bias < 0.0  # the estimator's known low reading
    world, particles, slab = _pool(ratio)
    assert slab is not None
    drafts, tilts = [], []
    for frame in range(60):  # 3 s
        world.advance_frame()
        angle = float(slab.orientation[0])
        bottom = (slab.position[0, 1] - HEIGHT / 2 * abs(np.cos(angle))
                  - WIDTH / 2 * abs(np.sin(angle)))
        tilts.append(abs(angle))
        if frame >= 40:
            drafts.append(_level(particles) - level_bias - bottom)
    assert max(tilts) < 0.05  # it stays upright
    assert np.mean(drafts) == pytest.approx(ratio * HEIGHT, rel=0.05)
