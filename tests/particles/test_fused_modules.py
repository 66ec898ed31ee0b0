"""Fused step kernels are generated modules that Numba caches: written once, loaded by
later processes without compiling, equal to the same text compiled in memory."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numba as nb
import numpy as np

from motes.forces import _kernels as force_kernels
from motes.ode.explicit import RungeKutta4
from motes.particles import fused_modules

CHAIN = (force_kernels.uniform_acceleration_pointwise, force_kernels.linear_drag_pointwise)
PARAMS, OFFSETS = np.array([0.0, 0.0, -9.81, 0.05]), np.array([0, 3, 4])


RK4 = RungeKutta4().tableau


def _fresh(*args):
    """``fused_kernel(*args)`` made anew, not taken from this process's cache."""
    fused_modules._fused_kernel.cache_clear()
    return fused_modules.fused_kernel(*args)


def _step(kernel, n=3000, d=3):
    rng = np.random.default_rng(4)
    y = np.concatenate([rng.uniform(0, 1, n * d), rng.normal(0, 1, n * d)])
    out = np.empty_like(y)
    kernel(y, n, 0.0, 1e-3, np.full(n, 0.1), PARAMS, OFFSETS, out)
    return out


def test_a_chain_is_written_once_and_equals_its_text_compiled_in_memory(tmp_path, monkeypatch):
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    cached = _fresh(RK4, CHAIN, 3)
    written = sorted((tmp_path / "motes-fused").glob("motes_fused_*.py"))
    assert len(written) == 1
    assert "from motes.forces._kernels import linear_drag_pointwise as _force_1" in (
        written[0].read_text())
    _fresh(RK4, CHAIN, 3)  # the same chain again: the same file
    assert sorted((tmp_path / "motes-fused").glob("motes_fused_*.py")) == written
    monkeypatch.setattr(fused_modules, "cache_folder", lambda: None)
    in_memory = _fresh(RK4, CHAIN, 3)
    assert np.array_equal(_step(cached), _step(in_memory))


def test_a_kernel_not_importable_by_name_is_compiled_in_memory(tmp_path, monkeypatch):
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))

    @nb.njit(inline="always")
    def pull(t, x, v, m, base, d, params, acc):
        for k in range(d):
            acc[base + k] -= params[0] * x[base + k]

    kernel = _fresh(RK4, (pull,), 2)
    assert not list((tmp_path / "motes-fused").glob("*.py"))
    y = np.array([1.0, 2.0, 0.0, 0.0])  # one particle: x = (1, 2), v = 0
    out = np.empty(4)
    kernel(y, 1, 0.0, 0.1, np.ones(1), np.array([1.0]), np.array([0, 1]), out)
    # x'' = −x from rest: x(h) = x₀ cos h, to RK4's O(h⁵).
    assert np.allclose(out[:2], y[:2] * np.cos(0.1), rtol=1e-6, atol=0)


_PROCESS = """
import json, sys, time
from numba.core import event
compiled = []
class Listener(event.Listener):
    def on_start(self, ev): pass
    def on_end(self, ev): compiled.append(ev.data["dispatcher"].py_func.__name__)
event.register("numba:compile", Listener())
from motes.forces import _kernels as k
from motes.ode.tableau import EULER
from motes.particles.fused_modules import fused_kernel
kernel = fused_kernel(EULER, (k.uniform_acceleration_pointwise, k.linear_drag_pointwise), 2)
import numpy as np
kernel(np.zeros(4), 1, 0.0, 0.1, np.ones(1), np.array([0.0, -9.81, 0.05]), np.array([0, 2, 3]),
       np.empty(4))
print(json.dumps(compiled))
"""


def test_a_later_process_loads_the_kernel_without_compiling(tmp_path):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    runs = [json.loads(subprocess.run([sys.executable, "-c", _PROCESS], env=env, check=True,
                                      capture_output=True, text=True).stdout)
            for _ in range(2)]
    assert "kernel" in runs[0] and runs[1] == []


def test_the_digest_covers_the_helpers_a_force_module_takes_from_its_package():
    files = fused_modules._sources("motes.forces._kernels")
    assert {os.path.basename(f) for f in files} >= {"_kernels.py", "images.py"}
