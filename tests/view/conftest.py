"""Small finished runs (one with a porous model) and a viewer serving the first, shared by
the viewer tests."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from motes.app.runner import run_scene
from motes.io.runfile import RunFileWriter
from motes.scene.load import load_scene
from motes.state import Particles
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


@pytest.fixture(scope="session")
def fluid_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A coarse 3-D dam break: a run whose fluid has a surface (the ``surface`` model)."""
    out = tmp_path_factory.mktemp("view") / "dam"
    run_scene(load_scene("dam-break-3d", ("fluid.spacing=0.1", "simulation.frames=1")), out)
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


@pytest.fixture
def fluid_viewer(fluid_run: Path) -> Iterator[ViewerServer]:
    yield from _serving(fluid_run)


class GrowingRun:
    """A run being written while it is viewed: :meth:`add_frame` publishes one more frame
    (a cloud of particles drifting along +x, 100 more born each frame), as a simulation
    does."""

    def __init__(self, out: Path, particles: int = 400) -> None:
        rng = np.random.default_rng(3)
        self.rng = rng
        self.out = out
        self.particles = Particles(3)
        self.particles.add(rng.random((particles, 3)), np.tile([0.5, 0.0, 0.0], (particles, 1)))
        bounds = np.array([[0.0, 0.0, 0.0], [2.0, 1.0, 1.0]])
        self.writer = RunFileWriter(out, {"dim": 3, "fps": 30.0, "bounds": bounds})
        self.frames = 0

    def add_frame(self) -> None:
        self.particles.position[:, 0] += 0.1
        if self.frames:
            self.particles.add(self.rng.random((100, 3)), np.tile([0.5, 0.0, 0.0], (100, 1)))
        self.writer.write(self.frames, self.frames / 30.0, self.particles, step=self.frames)
        self.frames += 1


@pytest.fixture
def growing_run(tmp_path: Path) -> GrowingRun:
    run = GrowingRun(tmp_path / "live")
    run.add_frame()
    return run


@pytest.fixture
def growing_viewer(growing_run: GrowingRun) -> Iterator[ViewerServer]:
    yield from _serving(growing_run.out)
