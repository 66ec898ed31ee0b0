"""lj-melt (32,000 LJ atoms, 100 steps) against LAMMPS bench/in.lj, on 1 and on 2 cores.

motes runs the built-in ``lj-melt`` scene in-process with Numba limited to N threads and
times the 100-step loop alone; start-up (scene build, lattice, neighbour lists and the
first force evaluation from a warm Numba cache) is reported separately. LAMMPS runs the
unmodified ``bench/in.lj`` (``neigh_modify every 20 check no``) and reports its own
"Loop time"; 2 cores are 2 MPI ranks. Usage::

    python benchmarks/bench_lj.py [--repeats 3]
"""

from __future__ import annotations

import argparse
import re
import shutil
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

import numba

IN_LJ = """variable x index 1
variable y index 1
variable z index 1
variable xx equal 20*$x
variable yy equal 20*$y
variable zz equal 20*$z
units lj
atom_style atomic
lattice fcc 0.8442
region box block 0 ${xx} 0 ${yy} 0 ${zz}
create_box 1 box
create_atoms 1 box
mass 1 1.0
velocity all create 1.44 87287 loop geom
pair_style lj/cut 2.5
pair_coeff 1 1 1.0 1.0 2.5
neighbor 0.3 bin
neigh_modify delay 0 every 20 check no
fix 1 all nve
run 100
"""


def motes_loop(threads: int, overrides: tuple[str, ...] = ()) -> tuple[float, float, int]:
    """(start-up seconds, loop seconds, neighbour-list builds) for one lj-melt run with
    ``--set`` style ``overrides``."""
    from motes.scene import load_scene
    from motes.scene.build import build_scene

    numba.set_num_threads(threads)
    start = time.perf_counter()
    built = build_scene(load_scene("lj-melt", overrides).scene)
    system = built.world.primary.system
    system.potential_energy()  # first force evaluation: lists built, kernels loaded
    startup = time.perf_counter() - start
    start = time.perf_counter()
    built.world.run(frames=built.frames)
    loop = time.perf_counter() - start
    assert built.world.steps == 100
    assert system.neighbors is not None
    return startup, loop, system.neighbors.builds


def lammps_loop(lmp: str, ranks: int, folder: Path) -> float:
    script = folder / "in.lj"
    script.write_text(IN_LJ)
    command = [lmp, "-in", str(script), "-log", "none"]
    if ranks > 1:
        command = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks),
                   *command]
    output = subprocess.run(command, capture_output=True, text=True, check=True,
                            cwd=folder).stdout
    return float(re.search(r"Loop time of ([0-9.eE+-]+)", output).group(1))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    lmp = shutil.which("lmp") or shutil.which("lmp_serial")
    motes_loop(2)  # warm the Numba cache
    with tempfile.TemporaryDirectory() as folder:
        print(f"{'cores':>5}{'motes loop s':>14}{'LAMMPS loop s':>15}{'ratio':>8}"
              f"{'motes start-up s':>18}{'builds':>8}")
        for cores in (1, 2):
            ours, theirs, startups, builds = [], [], [], 0
            for _ in range(args.repeats):
                startup, loop, builds = motes_loop(cores)
                ours.append(loop)
                startups.append(startup)
                if lmp is not None:
                    theirs.append(lammps_loop(lmp, cores, Path(folder)))
            mine = statistics.median(ours)
            other = statistics.median(theirs) if theirs else float("nan")
            print(f"{cores:>5}{mine:>14.3f}{other:>15.3f}{mine / other:>8.2f}"
                  f"{statistics.median(startups):>18.3f}{builds:>8}")


if __name__ == "__main__":
    main()
