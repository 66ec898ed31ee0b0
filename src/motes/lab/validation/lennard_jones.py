"""Lennard-Jones cases: ``lj-melt`` (LAMMPS' bench/in.lj) against LAMMPS.

Step 0 depends only on the lattice, the potential and the temperature the velocities are
scaled to, so motes must print LAMMPS' thermo line digit for digit. Later steps depend on
the random velocities, which LAMMPS draws with its own generator (``loop geom``), so step
100 is compared statistically: motes' mean over seeds against LAMMPS' published line (one
realisation), and — where the ``lmp`` binary is installed (the ``lammps`` pip wheel is in
the dev extra) — against LAMMPS runs over as many seeds.

Published lines (``Step Temp E_pair E_mol TotEng Press``) from the LAMMPS distribution's
``bench/`` logs of in.lj (32,000 atoms; identical on 1, 4 and 32 ranks) and of its
``x = y = z = 0.5`` variant (4,000 atoms), LAMMPS 2020–2025 releases.
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path
from typing import ClassVar

import numpy as np

from motes.lab.validation.case import Figure, Outcome, Series, UnavailableError, ValidationCase

__all__ = ["PUBLISHED", "LammpsRuns", "StepHundredPublished", "StepZero4000", "StepZero32000"]

COLUMNS = ("temp", "pe", "etotal", "press")

PUBLISHED: dict[int, dict[int, tuple[str, str, str, str]]] = {
    32000: {0: ("1.44", "-6.7733681", "-4.6134356", "-5.0197073"),
            100: ("0.7574531", "-5.7585055", "-4.6223613", "0.20726105")},
    4000: {0: ("1.44", "-6.7733681", "-4.6139081", "-5.0199732"),
           100: ("0.75715334", "-5.7581426", "-4.6226965", "0.20850222")},
}
"""LAMMPS' printed Temp, E_pair, TotEng and Press of in.lj at steps 0 and 100, by atoms."""

IN_LJ = """units lj
atom_style atomic
lattice fcc 0.8442
region box block 0 {cells} 0 {cells} 0 {cells}
create_box 1 box
create_atoms 1 box
mass 1 1.0
velocity all create 1.44 {seed} loop geom
pair_style lj/cut 2.5
pair_coeff 1 1 1.0 1.0 2.5
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
fix 1 all nve
thermo_style custom step temp pe etotal press
thermo 100
run {steps}
"""
"""bench/in.lj with the lattice size, seed and run length filled in."""


def _cells(atoms: int) -> int:
    return round((atoms / 4) ** (1 / 3))


def motes_line(atoms: int, steps: int, seed: int | None = None) -> tuple[float, ...]:
    """motes' (temp, pe, etotal, press) of ``lj-melt`` after ``steps`` steps."""
    from motes.md import thermo
    from motes.scene.build import build_scene
    from motes.scene.load import load_scene

    sets = [f"lattice.cells={_cells(atoms)}", f"steps={max(steps, 1)}",
            f"thermo_every={max(steps, 1)}", *([f"seed={seed}"] if seed is not None else [])]
    built = build_scene(load_scene("lj-melt", tuple(sets)).scene)
    if steps:
        built.world.run(frames=built.frames)
    line = thermo(built.world.primary.system, built.world.t)  # type: ignore[attr-defined]
    return (line.temp, line.pe, line.etotal, line.press)


class _StepZero(ValidationCase):
    atoms: ClassVar[int]
    reference = "LAMMPS' printed step-0 thermo line of in.lj"
    source = "LAMMPS bench/in.lj and its published logs (bench/log.*.lj.*)"

    def run(self, quick: bool) -> Outcome:
        ours = tuple(f"{v:.8g}" for v in motes_line(self.atoms, 0))
        theirs = PUBLISHED[self.atoms][0]
        same = sum(a == b for a, b in zip(ours, theirs, strict=True))
        return Outcome(
            measured=same, expected=len(theirs),
            tolerance="columns equal to every printed digit (Temp, E_pair, TotEng, Press)",
            passed=same == len(theirs), summary=f"{self.atoms} atoms: {' '.join(ours)}",
            rows=[(column, f"motes {a}, LAMMPS {b}")
                  for column, a, b in zip(COLUMNS, ours, theirs, strict=True)],
            figure=Figure("column: 1 Temp, 2 E_pair, 3 TotEng, 4 Press", "value at step 0", [
                Series.of("motes", range(1, 5), [float(v) for v in ours], "points"),
                Series.of("LAMMPS (published)", range(1, 5), [float(v) for v in theirs],
                          "dashed")]))


class StepZero32000(_StepZero):
    name = "lj-step0-32000"
    title = "in.lj step 0, 32,000 atoms: LAMMPS' thermo line to every digit"
    atoms = 32000


class StepZero4000(_StepZero):
    name = "lj-step0-4000"
    title = "in.lj step 0, 4,000 atoms: LAMMPS' thermo line to every digit"
    atoms = 4000


def _agreement(ours: np.ndarray, theirs: np.ndarray) -> np.ndarray:
    """Difference of the means in standard errors, per column (each side's spread; one
    published realisation carries the per-run spread of ``ours``)."""
    spread_ours = ours.std(axis=0, ddof=1)
    spread_theirs = theirs.std(axis=0, ddof=1) if len(theirs) > 1 else spread_ours
    error = np.sqrt(spread_ours**2 / len(ours) + spread_theirs**2 / len(theirs))
    # A tiny absolute floor: etotal is conserved, its spread over seeds is ~1e-5.
    return np.abs(ours.mean(axis=0) - theirs.mean(axis=0)) / np.maximum(error, 5e-5)


class _StepHundred(ValidationCase):
    sigmas: ClassVar[float] = 4.0
    """Pass band in standard errors of the difference of means (a 4σ band fails a true
    agreement with probability ~6e-5 per column)."""

    def _seeds(self, quick: bool) -> list[int]:
        return [101, 202, 303, 404] if quick else [101, 202, 303, 404, 505, 606, 707, 808]

    def _outcome(self, ours: np.ndarray, theirs: np.ndarray, what: str) -> Outcome:
        z = _agreement(ours, theirs)
        worst = int(np.argmax(z))
        return Outcome(
            measured=float(z.max()), expected=0.0,
            tolerance=f"every column's means within {self.sigmas:.0f} standard errors",
            passed=bool(z.max() <= self.sigmas), summary=what,
            rows=[(column, f"motes {ours[:, k].mean():.6g} ± {ours[:, k].std(ddof=1):.2g}, "
                           f"LAMMPS {theirs[:, k].mean():.6g}: {z[k]:.2f} σ")
                  for k, column in enumerate(COLUMNS)],
            figure=Figure("seed", f"{COLUMNS[worst]} at step 100", [
                Series.of("motes", np.arange(len(ours)), ours[:, worst], "points"),
                Series.of("LAMMPS", np.arange(len(theirs)), theirs[:, worst], "points")]))


class StepHundredPublished(_StepHundred):
    name = "lj-step100-published"
    title = "in.lj step 100 against LAMMPS' published line, over seeds"
    reference = "LAMMPS' printed step-100 thermo line of in.lj (4,000 atoms)"
    source = "LAMMPS bench/in.lj and its published logs"

    def run(self, quick: bool) -> Outcome:
        atoms = 4000
        ours = np.array([motes_line(atoms, 100, seed) for seed in self._seeds(quick)])
        theirs = np.array([[float(v) for v in PUBLISHED[atoms][100]]])
        return self._outcome(ours, theirs, f"{atoms} atoms, {len(ours)} motes seeds against "
                                           "LAMMPS' one published run")


def lammps_line(binary: str, cells: int, seed: int, steps: int) -> tuple[float, ...]:
    """(temp, pe, etotal, press) LAMMPS prints after ``steps`` steps of in.lj."""
    with tempfile.TemporaryDirectory() as folder:
        script = Path(folder) / "in.lj"
        script.write_text(IN_LJ.format(cells=cells, seed=seed, steps=steps))
        result = subprocess.run([binary, "-in", str(script), "-log", "none"],
                                capture_output=True, text=True, timeout=600, cwd=folder)
    if result.returncode != 0:
        raise UnavailableError(f"lmp failed: {(result.stderr or result.stdout).strip()[:200]}")
    lines = result.stdout.splitlines()
    start = next(i for i, line in enumerate(lines) if line.split()[:2] == ["Step", "Temp"])
    last = next(line for line in lines[start + 1:] if line.split()[0] == str(steps))
    return tuple(float(v) for v in last.split()[1:])


class LammpsRuns(_StepHundred):
    name = "lj-step100-lammps"
    title = "in.lj step 100 against LAMMPS runs, over seeds"
    reference = "LAMMPS 2025 (pip wheel) runs of in.lj, 4,000 atoms"
    source = "LAMMPS (Thompson et al., Comp. Phys. Comm. 271, 2022), run here"

    def run(self, quick: bool) -> Outcome:
        binary = shutil.which("lmp") or shutil.which("lmp_serial")
        if binary is None:
            raise UnavailableError("LAMMPS' lmp is not on PATH (pip install lammps mpich)")
        seeds = self._seeds(quick)
        theirs = np.array([lammps_line(binary, 10, seed, 100) for seed in seeds])
        ours = np.array([motes_line(4000, 100, seed) for seed in seeds])
        return self._outcome(ours, theirs, f"4,000 atoms, {len(seeds)} seeds each")
