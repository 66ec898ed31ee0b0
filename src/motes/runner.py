"""Run a scene into an output folder, or resume one: the engine behind ``motes run``."""

from __future__ import annotations

import signal
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from types import FrameType
from typing import Any

from motes import __version__
from motes.io.checkpoint import read_checkpoint, write_checkpoint
from motes.io.diagnostics import DiagnosticsWriter
from motes.io.runfile import RunFileWriter, run_info
from motes.scene.build import BuiltScene, build_scene
from motes.scene.load import LoadedScene, parse_scene
from motes.simulation import Simulation

__all__ = ["RunInterruptedError", "RunResult", "prepare_output", "resume_run", "run_scene"]

Progress = Callable[[Simulation, int], None]
"""Called after every frame with the simulation and the total frame count."""


class RunInterruptedError(Exception):
    """Ctrl-C: the run stopped at a frame boundary and wrote a checkpoint."""


@dataclass
class RunResult:
    """What a run did."""

    out: Path
    frames: int
    time: float
    steps: int
    seconds: float


def prepare_output(out: Path) -> None:
    """Create the output folder and prove it is writable (raises OSError otherwise)."""
    out.mkdir(parents=True, exist_ok=True)
    probe = out / ".motes-write-test"
    probe.write_bytes(b"")
    probe.unlink()


@contextmanager
def _stop_on_interrupt() -> Iterator[Callable[[], bool]]:
    """Turn the first Ctrl-C into a request to stop at the next frame boundary."""
    requested = False

    def handler(_signum: int, _frame: FrameType | None) -> None:
        nonlocal requested
        if requested:
            raise KeyboardInterrupt
        requested = True

    try:
        previous = signal.signal(signal.SIGINT, handler)
    except ValueError:  # not the main thread: leave Ctrl-C alone
        yield lambda: False
        return
    try:
        yield lambda: requested
    finally:
        signal.signal(signal.SIGINT, previous)


def _diagnostics(simulation: Simulation) -> dict[str, float | int]:
    system = simulation.system
    kinetic, potential = system.kinetic_energy(), system.potential_energy(simulation.t)
    return {
        "frame": simulation.frame, "time": simulation.t, "step": simulation.steps,
        "particles": system.particles.n, "kinetic": kinetic, "potential": potential,
        "total": kinetic + potential,
    }


def _drive(built: BuiltScene, scene_text: str, model: str, seed: int, out: Path,
           total_frames: int, keep_frames: int, progress: Progress | None) -> RunResult:
    checkpoint_every = built.checkpoint_every
    rows = built.observables or _diagnostics
    simulation = built.simulation
    particles = simulation.system.particles
    attributes: dict[str, Any] = {
        "motes_version": __version__, "scene": scene_text, "model": model, "seed": seed,
        "dim": particles.dim,
        "fps": simulation.fps, "bounds": built.bounds, "spheres": built.spheres,
        "segments": built.segments,
    }
    writer = RunFileWriter(out, attributes, keep_frames=keep_frames)
    diagnostics = DiagnosticsWriter(out / "diagnostics.csv", keep_frames=keep_frames)
    checkpoint = out / "checkpoint.h5"

    def observe(sim: Simulation) -> None:
        writer.write(sim.frame, sim.t, particles, sim.steps,
                     built.models() if built.models is not None else None)
        diagnostics.add(rows(sim))
        if sim.frame % checkpoint_every == 0 or sim.frame == total_frames:
            write_checkpoint(checkpoint, sim, scene_text)
        if progress is not None:
            progress(sim, total_frames)

    simulation.observers = [observe]
    start = time.perf_counter()
    with _stop_on_interrupt() as stop_requested:
        while simulation.frame < total_frames:
            simulation.advance_frame()
            if stop_requested() and simulation.frame < total_frames:
                write_checkpoint(checkpoint, simulation, scene_text)
                raise RunInterruptedError(f"stopped at frame {simulation.frame}; continue with "
                                  f"'motes resume {out}'")
    return RunResult(out=out, frames=simulation.frame, time=simulation.t,
                     steps=simulation.steps, seconds=time.perf_counter() - start)


def run_scene(loaded: LoadedScene, out: Path, *, frames: int | None = None,
              duration: float | None = None, progress: Progress | None = None) -> RunResult:
    """Simulate a scene from the start into ``out`` (run.h5, diagnostics.csv, checkpoint.h5).

    ``frames`` or ``duration`` (simulated seconds, rounded to frames) override the scene's
    own length.
    """
    scene = loaded.scene
    # Build first: a scene that cannot be built (a missing mesh) leaves no folder behind.
    built = build_scene(scene)
    prepare_output(out)
    total = built.frames
    if frames is not None:
        total = frames
    elif duration is not None:
        total = max(1, round(duration * built.simulation.fps))
    text = loaded.resolved_toml()
    return _drive(built, text, scene.model, scene.seed, out, total, keep_frames=0,
                  progress=progress)


def resume_run(out: Path, *, frames: int | None = None,
               progress: Progress | None = None) -> RunResult:
    """Continue the run in ``out`` from its checkpoint, to ``frames`` frames in total.

    The scene is rebuilt from the resolved scene text stored in the checkpoint, then the
    particles, counters and stepper memory are restored, so the frames that follow are
    bit-for-bit those of an uninterrupted run.
    """
    path = out / "checkpoint.h5"
    if not path.exists():
        raise FileNotFoundError(f"{out}: no checkpoint.h5 to resume from")
    state = read_checkpoint(path)
    loaded = parse_scene(state["scene"], f"{path} (scene)")
    scene = loaded.scene
    built = build_scene(scene)
    built.simulation.system.particles.restore(state["particles"])
    built.simulation.set_state(state["simulation"])
    done = built.simulation.frame
    total = frames if frames is not None else max(built.frames, done)
    if total < done:
        raise ValueError(f"the run already has {done} frames; ask for more than that")
    return _drive(built, state["scene"], scene.model, scene.seed, out, total, keep_frames=done + 1,
                  progress=progress)


def frames_in(out: Path) -> int:
    """Number of frames stored in ``OUT/run.h5``."""
    return int(run_info(out)["frame_count"])


