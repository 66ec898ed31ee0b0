"""The fused step kernel of one tableau and chain of pointwise forces, as a generated
module that Numba caches on disk.

The kernel (:mod:`motes.particles.fused_source`) inlines its forces and has the tableau
and the dimension compiled in. Built as a closure it was compiled again by every process
(2–9 s a run: Numba keys a closure's cache entries by objects of the process that made
them). So each tableau, chain and dimension gets a module of its own, written once into
the cache folder; it imports the forces' kernels by name. Numba then caches that module's
kernel like any other, and later runs load it in milliseconds.

The file's name is a digest of its text, Numba's version and the source files of the
forces it inlines (with the modules of their package they take helpers from), so changing
a force gives a new module rather than a stale cached kernel: Numba's cache watches only
the file a kernel is written in. Forces whose kernel is not importable by
name (defined in ``__main__`` or inside a function), and folders that cannot be written,
get the same text executed in memory and compiled in the process, as before.

The folder is ``$NUMBA_CACHE_DIR/motes-fused`` when that is set, else
``$XDG_CACHE_HOME/motes/fused`` (``~/.cache/motes/fused``).
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
import sys
from functools import lru_cache
from pathlib import Path
from typing import Any

import numba as nb

from motes.ode.tableau import ButcherTableau
from motes.particles.fused_source import kernel_text

__all__ = ["cache_folder", "fused_kernel"]

def cache_folder() -> Path | None:
    """Where generated kernel modules are written, created if need be; None if it cannot
    be written."""
    numba_cache = os.environ.get("NUMBA_CACHE_DIR")
    if numba_cache:
        folder = Path(numba_cache) / "motes-fused"
    else:
        root = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
        folder = Path(root) / "motes" / "fused"
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None
    return folder if os.access(folder, os.W_OK) else None


def fused_kernel(tableau: ButcherTableau, kernels: tuple[Any, ...], dim: int) -> Any:
    """The step kernel ``(y, n, t, dt, mass, params, offsets, out)`` of ``tableau`` for the
    pointwise force kernels ``kernels`` (applied in order) in ``dim`` dimensions."""
    return _fused_kernel(tuple(map(tuple, tableau.a.tolist())), tuple(tableau.b.tolist()),
                         tuple(tableau.c.tolist()), kernels, dim)


@lru_cache(maxsize=64)
def _fused_kernel(a: tuple[tuple[float, ...], ...], b: tuple[float, ...], c: tuple[float, ...],
                  kernels: tuple[Any, ...], dim: int) -> Any:
    """:func:`fused_kernel`, keyed by the tableau's coefficients."""
    imports = [_import_line(kernel, j) for j, kernel in enumerate(kernels)]
    folder = cache_folder()
    if folder is None or None in imports:
        text = kernel_text(a, b, c, dim=dim, forces=len(kernels), cache=False, imports=[])
        namespace: dict[str, Any] = {f"_force_{j}": k for j, k in enumerate(kernels)}
        exec(compile(text, "<motes fused kernel>", "exec"), namespace)
        return namespace["kernel"]
    text = kernel_text(a, b, c, dim=dim, forces=len(kernels), cache=True,
                       imports=[str(i) for i in imports])
    digest = hashlib.sha256(text.encode())
    digest.update(nb.__version__.encode())
    for path in sorted({p for k in kernels for p in _sources(k.py_func.__module__)}):
        digest.update(Path(path).read_bytes())  # a changed force is a new module
    return _load(folder, f"motes_fused_{digest.hexdigest()[:24]}", text).kernel


def _sources(module_name: str) -> set[str]:
    """The file of a kernel's module and of the modules of its package it takes names from
    (helpers the kernel may inline)."""
    module = sys.modules[module_name]
    package = module_name.partition(".")[0]
    files = {str(module.__file__)}
    for value in vars(module).values():
        owner = sys.modules.get(getattr(value, "__module__", None) or "")
        if owner is not None and owner.__name__.partition(".")[0] == package:
            files.add(str(getattr(owner, "__file__", None) or module.__file__))
    return files


def _import_line(kernel: Any, index: int) -> str | None:
    """``from module import name as _force_<index>``, or None if the kernel cannot be
    imported by name."""
    function = getattr(kernel, "py_func", None)
    module = sys.modules.get(getattr(function, "__module__", "") or "")
    name = getattr(function, "__qualname__", "")
    if (module is None or module.__name__ == "__main__" or not getattr(module, "__file__", None)
            or getattr(module, name, None) is not kernel):
        return None
    return f"from {module.__name__} import {name} as _force_{index}"


def _load(folder: Path, name: str, text: str) -> Any:
    """Import the module ``name`` from ``folder``, writing ``text`` there first if it is
    not there yet (never rewritten: a new modification time would void Numba's cache)."""
    path = folder / f"{name}.py"
    if not path.exists():
        partial = folder / f".{name}.{os.getpid()}.tmp"
        partial.write_text(text, encoding="utf-8")
        os.replace(partial, path)  # atomic: another process may be writing the same file
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module
