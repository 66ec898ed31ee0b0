"""MD helpers: lattices, thermal velocities, thermo, g(r); the lj-melt scene and its overrides."""

import csv

import numpy as np
import pytest

from motes.app.runner import run_scene
from motes.md import lattice, radial_distribution, temperature, thermal_velocities
from motes.neighbors import Domain
from motes.scene import load_scene
from motes.scene.build import build_scene


@pytest.mark.parametrize(("kind", "atoms"), [("fcc", 4), ("bcc", 2), ("sc", 1), ("hex", 2),
                                             ("sq", 1)])
def test_lattices_have_the_requested_density_and_count(kind, atoms):
    position, upper = lattice(kind, 0.8, 4)
    dim = position.shape[1]
    assert position.shape[0] == atoms * 4**dim
    assert position.shape[0] / np.prod(upper) == pytest.approx(0.8, rel=1e-12)
    assert np.all(position >= 0) and np.all(position < upper)


def test_fcc_nearest_neighbours_are_twelve_at_a_over_root_two():
    position, upper = lattice("fcc", 0.8442, 4)
    a = upper[0] / 4
    domain = Domain(lower=np.zeros(3), upper=upper, periodic=[True] * 3)
    r, g = radial_distribution(position, domain, r_max=0.8 * a, bins=400)
    peak = r[np.argmax(g)]
    assert peak == pytest.approx(a / np.sqrt(2), abs=0.01)
    # Coordination number from the integral of g: 12 neighbours in the first shell.
    density = position.shape[0] / np.prod(upper)
    edges = np.linspace(0.0, 0.8 * a, 401)
    shells = 4.0 / 3.0 * np.pi * (edges[1:] ** 3 - edges[:-1] ** 3)
    assert np.sum(g * density * shells) == pytest.approx(12.0, rel=1e-12)


def test_thermal_velocities_hit_the_temperature_with_zero_momentum():
    rng = np.random.default_rng(3)
    mass = rng.uniform(1, 3, 5000)
    velocity = thermal_velocities(mass, 3, 1.44, rng)
    assert temperature(velocity, mass) == pytest.approx(1.44, rel=1e-12)
    np.testing.assert_allclose(mass @ velocity, 0.0, atol=1e-9)


def _rows(out):
    with (out / "diagnostics.csv").open() as file:
        return list(csv.DictReader(file))


def test_lj_melt_thermo_rows_and_columns(tmp_path):
    loaded = load_scene("lj-melt", ("lattice.cells=5", "steps=20", "thermo_every=10",
                                    "potential.shift=true"))
    run_scene(loaded, tmp_path)
    rows = _rows(tmp_path)
    assert list(rows[0]) == ["step", "time", "temp", "pe", "ke", "etotal", "press", "builds",
                             "dangerous"]
    assert [int(r["step"]) for r in rows] == [0, 10, 20]
    assert float(rows[0]["temp"]) == pytest.approx(1.44, rel=1e-12)
    ke = [float(r["ke"]) for r in rows]
    assert ke[0] - ke[-1] > 0.5  # the crystal melts: half the kinetic energy becomes potential


def test_nve_energy_error_is_second_order_in_the_step():
    """Velocity Verlet: the total-energy fluctuation shrinks 4× when dt halves."""
    from motes.md import thermo
    from motes.scene.build import build_scene

    spread = []
    for dt, steps in ((0.005, 40), (0.0025, 80)):
        built = build_scene(load_scene("lj-melt", (
            "lattice.cells=5", f"steps={steps}", f"thermo_every={steps // 20}",
            "potential.shift=true", f"dt={dt}")).scene)
        energies = []
        built.world.observers = [
            lambda s, e=energies: e.append(thermo(s.system, s.t).etotal)]
        built.world.run(frames=built.frames)
        spread.append(max(energies) - min(energies))
    assert spread[0] / spread[1] == pytest.approx(4.0, rel=0.15)


def test_issue_overrides_work_exactly_as_written(tmp_path):
    loaded = load_scene("lj-melt", ("lattice.cells=10", "temperature=3.0", "steps=1000",
                                    "seed=12345", "thermo_every=10"))
    scene = loaded.scene
    assert (scene.lattice.cells, scene.temperature, scene.steps, scene.seed,
            scene.thermo_every) == (10, 3.0, 1000, 12345, 10)
    assert scene.particle_count() == 4000


def test_steps_must_be_a_multiple_of_thermo_every():
    from motes.scene.load import SceneError

    with pytest.raises(SceneError, match="multiple of thermo_every"):
        load_scene("lj-melt", ("steps=105",))


def test_one_pass_energy_and_virial_equal_the_separate_sums_bit_for_bit():
    built = build_scene(load_scene("lj-melt", ("lattice.cells=4",)).scene)
    system = built.world.primary.system
    assert system.energy_and_virial() == (system.potential_energy(), system.virial())
