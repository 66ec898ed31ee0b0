"""Keyframed obstacles (``motion`` on ``[[spheres]]``/``[[meshes]]``: rigid bodies that are
not dynamic): a sunk cylinder displaces its area of water (Archimedes), and the towed one
of ``tow`` moves on its keyframes, keeps the water out, gives it at least the potential
flow's energy and no more than its own work, and resumes bit for bit."""

from __future__ import annotations

import h5py
import numpy as np
import pytest

from motes.app.runner import run_scene
from motes.coupling.boundary import SolidBoundary
from motes.io.runfile import read_frame
from motes.lab.added_mass import towed_cylinder_added_mass
from motes.scene.build import build_scene
from motes.scene.load import load_scene
from motes.world.coupling import Coupling

COARSE = ("fluid.spacing=0.01", "simulation.checkpoint_every=1000")


def _kept_out(out, spacing: float, radius: float) -> float:
    """The area of water a cylinder lowered into a pool keeps out (``tow``, a 0.5 m tank, a
    14 cm pool, the centre stopping 7 cm up), m²: a disc of radius r + 2s about its centre
    less the water in it, N s² (water at rest fills its lattice cells, DFSPH holding ρ0),
    averaged over 1 s from 0.7 s after it stopped."""
    run_scene(load_scene("tow", (f"fluid.spacing={spacing}", "simulation.checkpoint_every=1000",
                                 "container.upper=[0.5, 0.3]", "blocks.0.upper=[0.5, 0.14]",
                                 f"spheres.0.radius={radius}", "spheres.0.center=[0.25, 0.23]",
                                 "spheres.0.motion=[[0.1, [0.0, 0.0]], [0.8, [0.0, -0.16]]]",
                                 "simulation.frames=75")), out)
    reach = radius + 2 * spacing
    areas = []
    for index in range(45, 76):
        position = read_frame(out, index).arrays["position"]
        inside = np.linalg.norm(position - [0.25, 0.07], axis=1) < reach
        areas.append(np.pi * reach**2 - np.count_nonzero(inside) * spacing**2)
    return float(np.mean(areas))


@pytest.mark.slow
def test_a_sunk_cylinder_keeps_out_its_area_of_water(tmp_path):
    """Archimedes: a cylinder of radius r under water displaces π r² of it. The cylinder is
    a body that is not dynamic, so the fluid sees it as frozen fluid: the lattice cells
    inside it (π r² + 1.9 % at s = r/5, + 0.6 % at r/10). Checked at both within 2 %.

    Measured: +1.0 % at r/5, −0.1 % at r/10. Until 2026-12-22 the cylinder was one surface
    layer of samples with Akinci volumes, which kept the fluid half a spacing off its
    surface: it displaced π (r + s/2)² (+29 % at r/5, +8 % at r/10). That was measured by
    the pool's rise far from it, a 1 s mean of a level that sloshes by ±5 mm about its
    15.7 mm rise with a period of ~0.85 s, so that mean is uncertain by several per cent;
    counting the water round the cylinder does not slosh."""
    radius = 0.05
    errors = {spacing: _kept_out(tmp_path / str(spacing), spacing, radius)
              / (np.pi * radius**2) - 1 for spacing in (0.01, 0.005)}
    assert all(abs(error) <= 0.02 for error in errors.values()), errors


def test_the_towed_cylinder_follows_its_keys_and_keeps_the_water_out(tmp_path):
    run_scene(load_scene("tow", (*COARSE, "simulation.frames=45")), tmp_path)
    with h5py.File(tmp_path / "run.h5") as file:
        frames = file["frames"]
        for name in sorted(frames):
            frame = frames[name]
            samples = frame["models/sphere_0/position"][()]
            time = frame.attrs["time"]
            expected_x = 0.1 + 0.3 * min(max(time - 0.3, 0.0), 2.0)  # 0.3 m/s from 0.3 s
            np.testing.assert_allclose(samples.mean(axis=0), [expected_x, 0.1], atol=1e-9)
            fluid = frame["position"][()]
            gap = np.linalg.norm(fluid - [expected_x, 0.1], axis=1)
            assert gap.min() > 0.03 - 0.005, name  # none inside the cylinder


def test_a_resumed_tow_continues_bit_for_bit(resumes_bit_for_bit):
    resumes_bit_for_bit("tow", COARSE, split=18, total=24)  # split mid-tow


class _Work(Coupling):
    """The work a keyframed obstacle's samples do on the water, step by step: minus the
    force the water puts on each sample (pressure and wall friction, as the rigid bodies
    are handed it) dotted with the sample's velocity."""

    name = "work"

    def __init__(self, water, obstacles, first: int) -> None:
        self.water, self.obstacles, self.first, self.work = water, obstacles, first, 0.0

    def after(self, model, t: float, dt: float) -> None:
        if model is not self.water or self.water.fluid.neighbourhood is None:
            return
        samples = self.obstacles.boundary_samples()
        forces = (self.water.pressure.boundary_forces(self.water.fluid.neighbourhood)
                  + self.water.fluid.viscous_boundary_forces())
        on_samples = forces[self.first:self.first + len(samples.position), :2]
        self.work -= dt * float(np.sum(on_samples * samples.velocity))


def test_towing_gives_the_water_at_least_kelvins_energy_and_no_more_than_its_work():
    """``tow``: a cylinder (a = 3 cm, centre 10 cm above the floor and 5 cm under the
    surface) towed at U = 0.3 m/s from 0.3 s to 2.3 s.

    * Lower bound, Kelvin's minimum-energy theorem: no incompressible flow with the
      cylinder's and the floor's normal velocities has less kinetic energy than the
      potential flow with φ = 0 on the surface, ½ C_a ρ π a² U², C_a from
      :mod:`motes.lab.added_mass`. The surface over the cylinder may sag by the Bernoulli
      head of flow at 2U over its top, 3U²/2g = 14 mm, so C_a is taken 14 mm shallower:
      0.734 (0.851 at the still surface). Checked at every frame from 0.5 s to 2.3 s.
    * Upper bound, energy: the water's kinetic plus potential energy grows by no more
      than the work the cylinder does on it (viscosity only takes energy away), with
      slack of 5 % of the final work for the time stepping's energy error. Checked at
      every frame.

    Neither bound is tight here: the water holds about 12 times the lower bound (a wake
    and waves, and the pool's own slosh from its start-up, 0.1–0.2 J/m, which alone
    passes it: a cylinder of 4 mm did) and gains a tenth of the work (the rest is
    viscous: the drag is ~18 N/m)."""
    built = build_scene(load_scene("tow", (*COARSE, "simulation.frames=75")).scene)
    world = built.world
    water, obstacles = world.primary, world.models["bodies"]
    boundary = next(c for c in world.couplings if isinstance(c, SolidBoundary))
    probe = _Work(water, obstacles, next(starts[0] for provider, starts in boundary.solids
                                         if provider.__self__ is obstacles))
    world.couplings.append(probe)
    a, U, rho = 0.03, 0.3, 1000.0
    bound = 0.5 * towed_cylinder_added_mass(a, 0.1, 0.05 - 1.5 * U**2 / 9.81) * rho * np.pi * (
        a * U) ** 2
    start = water.kinetic_energy() + water.potential_energy()
    gains, works, kinetic, times = [], [], [], []
    for _ in range(75):  # 2.5 s
        world.advance_frame()
        times.append(world.t)
        kinetic.append(water.kinetic_energy())
        gains.append(kinetic[-1] + water.potential_energy() - start)
        works.append(probe.work)
    times, kinetic = np.array(times), np.array(kinetic)
    towing = (times >= 0.5) & (times <= 2.3)
    assert kinetic[towing].min() >= bound, (kinetic[towing].min(), bound)
    slack = 0.05 * works[-1]
    assert works[-1] > 0
    assert all(g <= w + slack for g, w in zip(gains, works, strict=True)), max(
        g - w for g, w in zip(gains, works, strict=True))
