"""lj-melt against LAMMPS (bench/in.lj), when an `lmp` binary is present.

Step 0 depends only on the lattice and the temperature, so it must match every printed
digit. Later steps depend on the random velocities (LAMMPS' `loop geom` cannot be
reproduced), so they are compared statistically over several seeds.
"""

import shutil
import subprocess

import numpy as np
import pytest

from motes.md import thermo
from motes.scene import load_scene
from motes.scene.build import build_scene

LMP = shutil.which("lmp") or shutil.which("lmp_serial")
pytestmark = pytest.mark.skipif(LMP is None, reason="LAMMPS (lmp) is not installed")

IN_LJ = """units lj
atom_style atomic
lattice fcc 0.8442
region box block 0 {cells} 0 {cells} 0 {cells}
create_box 1 box
create_atoms 1 box
mass 1 1.0
velocity all create {temperature} {seed} loop geom
pair_style lj/cut 2.5
pair_coeff 1 1 1.0 1.0 2.5
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
fix 1 all nve
thermo_style custom step temp pe ke etotal press
thermo {every}
run {steps}
"""


def lammps_thermo(tmp_path, cells=20, temperature=1.44, seed=87287, steps=100, every=50):
    """Rows of (step, temp, pe, ke, etotal, press) as LAMMPS printed them (strings)."""
    script = tmp_path / f"in.lj.{seed}"
    script.write_text(IN_LJ.format(cells=cells, temperature=temperature, seed=seed,
                                   steps=steps, every=every))
    result = subprocess.run([LMP, "-in", str(script), "-log", "none"], capture_output=True,
                            text=True, timeout=600, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    start = next(i for i, line in enumerate(lines) if line.split()[:2] == ["Step", "Temp"])
    rows = []
    for line in lines[start + 1 :]:
        if line.startswith("Loop time"):
            break
        rows.append(line.split())
    return rows


def test_step_zero_matches_lammps_to_every_printed_digit(tmp_path):
    step0 = lammps_thermo(tmp_path, steps=0)[0]
    system = build_scene(load_scene("lj-melt").scene).world.primary.system
    line = thermo(system)
    ours = ["0"] + [f"{value:.8g}" for value in (line.temp, line.pe, line.ke, line.etotal,
                                                 line.press)]
    assert ours == step0


def test_later_steps_agree_statistically_over_seeds(tmp_path):
    """Temperature, potential energy and pressure after 100 steps (4000 atoms), 4 seeds each."""
    seeds = [101, 202, 303, 404]
    theirs = np.array([[float(v) for v in lammps_thermo(tmp_path, cells=10, seed=s)[-1][1:]]
                       for s in seeds])
    ours = []
    for seed in seeds:
        built = build_scene(load_scene("lj-melt", ("lattice.cells=10", f"seed={seed}")).scene)
        built.world.run(frames=built.frames)
        line = thermo(built.world.primary.system, built.world.t)
        ours.append([line.temp, line.pe, line.ke, line.etotal, line.press])
    ours = np.array(ours)
    for column, name in enumerate(["temp", "pe", "ke", "etotal", "press"]):
        a, b = ours[:, column], theirs[:, column]
        spread = np.sqrt(a.var(ddof=1) / len(a) + b.var(ddof=1) / len(b))
        # Means within 4 standard errors (or a tiny absolute margin for near-constant etotal).
        assert abs(a.mean() - b.mean()) <= 4 * spread + 2e-4, (name, a, b)
