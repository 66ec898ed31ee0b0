"""A small finished run and a viewer serving it, shared by the viewer tests."""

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


@pytest.fixture
def viewer(small_run: Path) -> Iterator[ViewerServer]:
    server = ViewerServer(small_run, "127.0.0.1", 0)
    server.start_background()
    yield server
    server.shutdown()
    server.server_close()
