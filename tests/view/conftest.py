"""Small finished runs (one with a porous model) and a viewer serving the first, shared by
the viewer tests."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from motes.runner import run_scene
from motes.scene.load import load_scene
from motes.view.server import ViewerServer


@pytest.fixture(scope="session")
def small_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("view") / "run"
    run_scene(load_scene("bounce", ("simulation.frames=12",)), out)
    return out


@pytest.fixture(scope="session")
def porous_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Water falling on a sponge: a run with a second model (``porous``) in its frames."""
    out = tmp_path_factory.mktemp("view") / "sponge"
    run_scene(load_scene("sponge", ("simulation.frames=3",)), out)
    return out


def _serving(out: Path) -> Iterator[ViewerServer]:
    server = ViewerServer(out, "127.0.0.1", 0)
    server.start_background()
    yield server
    server.shutdown()
    server.server_close()


@pytest.fixture
def viewer(small_run: Path) -> Iterator[ViewerServer]:
    yield from _serving(small_run)


@pytest.fixture
def porous_viewer(porous_run: Path) -> Iterator[ViewerServer]:
    yield from _serving(porous_run)
