"""The package's shape (DESIGN §1–§2): no private imports across packages, small modules,
a thin command line. The layers themselves are import-linter contracts (pyproject.toml),
run by .ci/run."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SOURCE = Path(__file__).resolve().parents[1] / "src" / "motes"
MODULES = sorted(SOURCE.rglob("*.py"))


def _name(path: Path) -> str:
    parts = path.relative_to(SOURCE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: Path) -> list[str]:
    """Every module a file imports from, with ``from motes.x import _y`` as ``motes.x._y``."""
    found = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.append(node.module)
            found.extend(f"{node.module}.{alias.name}" for alias in node.names
                         if alias.name.startswith("_"))
        elif isinstance(node, ast.Import):
            found.extend(alias.name for alias in node.names)
    return found


def _package(module: str) -> str:
    return ".".join(module.split(".")[:2])


@pytest.mark.parametrize("path", MODULES, ids=lambda p: _name(p))
def test_no_private_imports_across_packages(path):
    here = _package(_name(path))
    for imported in _imports(path):
        parts = imported.split(".")
        private = [p for p in parts[1:] if p.startswith("_") and p != "__version__"]
        if parts[0] == "motes" and private:
            assert _package(imported) == here, f"{_name(path)} imports {imported}"


@pytest.mark.parametrize("path", MODULES, ids=lambda p: _name(p))
def test_modules_stay_small(path):
    lines = len(path.read_text().splitlines())
    limit = 250 if "app/cli" in path.as_posix() else 420
    assert lines <= limit, f"{_name(path)} has {lines} lines (keep under {limit})"
