"""Kinematic obstacles (``motion`` on ``[[spheres]]``/``[[meshes]]``): a sunk cylinder
displaces its area of water (Archimedes, with a known bias that refinement removes), and
the towed one of ``tow`` moves on its keyframes, keeps the water out, gives it at least
the potential flow's energy and no more than its own work, and resumes bit for bit."""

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


def _sunk_cylinder_rise(out, spacing: float, radius: float) -> float:
    """The pool's rise far from a cylinder lowered into it (``tow``, a 0.5 m tank, a 14 cm
    pool, the centre stopping 7 cm up), averaged over 1 s from 0.7 s after it stopped."""
    run_scene(load_scene("tow", (f"fluid.spacing={spacing}", "simulation.checkpoint_every=1000",
                                 "container.upper=[0.5, 0.3]", "blocks.0.upper=[0.5, 0.14]",
                                 f"spheres.0.radius={radius}", "spheres.0.center=[0.25, 0.23]",
                                 "spheres.0.motion=[[0.1, [0.0, 0.0]], [0.8, [0.0, -0.16]]]",
                                 "simulation.frames=75")), out)
    far_width = 0.2  # the columns x < 0.1 and x > 0.4
    levels = []
    for index in range(45, 76):
        position = read_frame(out, index).arrays["position"]
        far = (position[:, 0] < 0.1) | (position[:, 0] > 0.4)
        levels.append(np.count_nonzero(far) * spacing**2 / far_width)
    return float(np.mean(levels) - 0.14)


@pytest.mark.slow
def test_a_sunk_cylinder_raises_the_pool_by_its_area_over_the_width_under_refinement(
        tmp_path):
    """Archimedes: a cylinder of radius r sunk in a tank of width W raises the water by
    π r² / W. Known error: the fluid keeps half a spacing s off the samples on the
    cylinder's surface (as it does off the tank's walls, whose samples sit on the wall), so
    the cylinder displaces about π (r + s/2)²: a bias of (1 + s/2r)² − 1, 10.25 % at
    s = r/10, that vanishes under refinement. Checked: at s = r/10 the rise is within that
    bias above π r²/W (and not below it by more than the 1 s average's slosh, 2 %), and
    halving s from r/5 at least halves the error (first-order convergence to Archimedes)."""
    radius, width = 0.05, 0.5
    truth = np.pi * radius**2 / width
    errors = {}
    for spacing in (0.01, 0.005):
        errors[spacing] = _sunk_cylinder_rise(tmp_path / str(spacing), spacing, radius) / truth - 1
    bias = (1 + 0.005 / (2 * radius)) ** 2 - 1
    assert -0.02 <= errors[0.005] <= bias, errors
    assert abs(errors[0.005]) <= 0.5 * abs(errors[0.01]), errors


def test_the_towed_cylinder_follows_its_keys_and_keeps_the_water_out(tmp_path):
    run_scene(load_scene("tow", (*COARSE, "simulation.frames=45")), tmp_path)
    with h5py.File(tmp_path / "run.h5") as file:
        frames = file["frames"]
        for name in sorted(frames):
            frame = frames[name]
            samples = frame["models/obstacles/position"][()]
            time = frame.attrs["time"]
            expected_x = 0.1 + 0.3 * min(max(time - 0.3, 0.0), 2.0)  # 0.3 m/s from 0.3 s
            np.testing.assert_allclose(samples.mean(axis=0), [expected_x, 0.1], atol=1e-9)
            fluid = frame["position"][()]
            gap = np.linalg.norm(fluid - [expected_x, 0.1], axis=1)
            assert gap.min() > 0.03 - 0.005, name  # none inside the cylinder


def test_a_resumed_tow_continues_bit_for_bit(resumes_bit_for_bit):
    resumes_bit_for_bit("tow", COARSE, split=18, total=24)  # split mid-tow


class _Work(Coupling):
    """The work a kinematic obstacle's samples do on the water, step by step: minus the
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
    water, obstacles = world.primary, world.models["obstacles"]
    boundary = next(c for c in world.couplings if isinstance(c, SolidBoundary))
    probe = _Work(water, obstacles, boundary.solids[0][1][0])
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
