"""A fluid's numbers do not depend on whether its kernels were compiled in the process or
loaded from Numba's cache: a first run after an install and every later run agree bit for
bit. (With ``fastmath`` the WCSPH pressure kernel once differed between the two at
round-off: its dam break's safety net caught 1,107 particles compiled, 914 cached.)"""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

RUN = """
import numpy as np
from motes.scene.build import build_scene
from motes.scene.load import load_scene
built = build_scene(load_scene("dam-break-2d", ("fluid.solver=\\"{solver}\\"",
                                                "fluid.spacing=0.005")).scene)
for _ in range(3):
    built.world.advance_frame()
x = built.world.primary.particles.position[:built.world.primary.particles.n]
print(np.ascontiguousarray(x).tobytes().hex())
"""


@pytest.mark.slow
@pytest.mark.parametrize("solver", ["wcsph", "dfsph"])
def test_a_run_compiling_its_kernels_and_one_loading_them_agree(tmp_path, solver):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache"), "NUMBA_NUM_THREADS": "1"}
    runs = [subprocess.run([sys.executable, "-c", RUN.format(solver=solver)], env=env,
                           capture_output=True, text=True, check=True).stdout
            for _ in range(2)]  # the first fills the empty cache, the second loads it
    assert any((tmp_path / "cache").rglob("*.nbc"))
    assert runs[0] == runs[1]
