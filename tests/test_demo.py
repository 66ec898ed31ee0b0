"""The demo scene: jelly blocks settle in their box, and `motes demo` writes a movie."""

import numpy as np
from typer.testing import CliRunner

from motes.cli import app
from motes.demo import build_jelly_box, lattice_springs


def test_lattice_springs_count():
    pairs = lattice_springs(3, 4)
    # horizontal 3·3, vertical 2·4, two shear diagonals 2·3 each
    assert len(pairs) == 9 + 8 + 6 + 6
    assert len({tuple(sorted(p)) for p in pairs.tolist()}) == len(pairs)


def test_blocks_lose_energy_and_stay_in_the_box():
    simulation, _ = build_jelly_box(seed=3)
    system = simulation.system
    energies = []
    simulation.observers = [
        lambda s: energies.append(system.kinetic_energy() + system.potential_energy())
    ]
    simulation.run(frames=90)
    position = system.particles.position
    assert position.min() >= 0.0
    assert position[:, 0].max() <= 2.0
    # Damped springs, drag, friction and inelastic walls only remove energy.
    assert energies[-1] < energies[0]
    np.testing.assert_array_less(np.diff(energies[::10]), 1e-9)


def test_demo_command_writes_a_gif(tmp_path):
    result = CliRunner().invoke(app, ["demo", "-o", str(tmp_path), "--frames", "4"])
    assert result.exit_code == 0, result.output
    movie = tmp_path / "movie.gif"
    assert movie.read_bytes()[:6] in (b"GIF89a", b"GIF87a")
    assert not list(tmp_path.glob(".*partial"))
