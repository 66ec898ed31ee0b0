"""lj-melt against LAMMPS (bench/in.lj): its published thermo lines always, and runs of the
``lmp`` binary (the ``lammps`` pip wheel of the dev extra) where it is installed.

Step 0 depends only on the lattice and the temperature, so it must match every printed
digit. Later steps depend on the random velocities (LAMMPS' `loop geom` cannot be
reproduced), so they are compared statistically over several seeds.
"""

import shutil

import numpy as np
import pytest

from motes.lab.validation.lennard_jones import PUBLISHED, lammps_line, motes_line

LMP = shutil.which("lmp") or shutil.which("lmp_serial")
needs_lmp = pytest.mark.skipif(LMP is None, reason="LAMMPS (lmp) is not installed")


@pytest.mark.parametrize("atoms", sorted(PUBLISHED))
def test_step_zero_matches_the_published_line_to_every_printed_digit(atoms):
    ours = tuple(f"{value:.8g}" for value in motes_line(atoms, 0))
    assert ours == PUBLISHED[atoms][0]


@needs_lmp
def test_step_zero_matches_a_lammps_run_to_every_printed_digit():
    theirs = lammps_line(LMP, cells=10, seed=87287, steps=0)
    ours = motes_line(4000, 0)
    assert [f"{v:.8g}" for v in ours] == [f"{v:.8g}" for v in theirs]


@needs_lmp
@pytest.mark.slow  # in CI as the validation suite's lj-step100-lammps case (tests/lab)
def test_later_steps_agree_statistically_over_seeds():
    """Temperature, potential and total energy and pressure after 100 steps (4000 atoms),
    4 seeds each: means within 4 standard errors (or a tiny margin for etotal)."""
    seeds = [101, 202, 303, 404]
    theirs = np.array([lammps_line(LMP, cells=10, seed=s, steps=100) for s in seeds])
    ours = np.array([motes_line(4000, 100, seed) for seed in seeds])
    for column, name in enumerate(["temp", "pe", "etotal", "press"]):
        a, b = ours[:, column], theirs[:, column]
        spread = np.sqrt(a.var(ddof=1) / len(a) + b.var(ddof=1) / len(b))
        assert abs(a.mean() - b.mean()) <= 4 * spread + 2e-4, (name, a, b)
