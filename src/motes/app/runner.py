"""Run a scene into an output folder, or resume one: the engine behind ``motes run``."""

from __future__ import annotations

import math
import shutil
import signal
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from types import FrameType
from typing import Any

import numpy as np

from motes import __version__
from motes.app.meshing import surface_writer
from motes.io.checkpoint import file_digest, read_checkpoint, write_checkpoint
from motes.io.diagnostics import DiagnosticsWriter
from motes.io.runfile import RunFileWriter, frame_name
from motes.render.movie import check_color_by
from motes.scene.build import BuiltScene, build_scene
from motes.scene.load import LoadedScene, input_files, parse_scene
from motes.world import World
from motes.world.simulation import SimulationError

__all__ = ["OUTPUTS", "FolderInUseError", "RunInterruptedError", "RunResult", "prepare_output",
           "resume_run", "run_scene"]

Progress = Callable[[World, int], None]
"""Called after every frame with the world and the total frame count."""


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


OUTPUTS = ("run.h5", "frames", "diagnostics.csv", "checkpoint.h5", "movie.mp4", "movie.gif",
           "png", "export", "packed.h5", "surface", "cycles.mp4", "shot.blend")
"""What a run and its rendering and export write into an output folder (``--force``
removes these, and nothing else)."""


class FolderInUseError(ValueError):
    """The output folder holds another run already."""


def prepare_output(out: Path, *, force: bool = False) -> None:
    """Create the output folder and prove it is writable (raises OSError otherwise).

    A folder that holds a run already is refused (:class:`FolderInUseError`) unless
    ``force``, which first removes that run's files (:data:`OUTPUTS`): a new run never
    sits beside the old one's movie, frames or exports.
    """
    out.mkdir(parents=True, exist_ok=True)
    found = [name for name in OUTPUTS if (out / name).exists()]
    if found and not force:
        raise FolderInUseError(f"{out}: holds a run already ({', '.join(found)}); resume it "
                               "with 'motes resume', replace it with --force, or choose "
                               "another folder with -o")
    for name in found:
        path = out / name
        if path.is_dir():
            shutil.rmtree(path)
        else:
            path.unlink()
    probe = out / ".motes-write-test"
    probe.write_bytes(b"")
    probe.unlink()


@contextmanager
def _stop_on_interrupt() -> Iterator[Callable[[], bool]]:
    """Turn the first Ctrl-C (or SIGTERM, what a job scheduler or ``kill`` sends) into a
    request to stop at the next frame boundary; a second one stops at once."""
    requested = False

    def handler(_signum: int, _frame: FrameType | None) -> None:
        nonlocal requested
        if requested:
            raise KeyboardInterrupt
        requested = True

    try:
        previous = {number: signal.signal(number, handler)
                    for number in (signal.SIGINT, signal.SIGTERM)}
    except ValueError:  # not the main thread: leave the signals alone
        yield lambda: False
        return
    try:
        yield lambda: requested
    finally:
        for number, old in previous.items():
            signal.signal(number, old)


def frame_models(world: World) -> dict[str, dict[str, Any]]:
    """The arrays of every model but the primary, by group name (those with any)."""
    models: dict[str, dict[str, Any]] = {}
    for model in list(world.models.values())[1:]:
        models.update(model.frame_groups())
    return models


MAY_BE_NAN = ("wet_front",)
"""Diagnostics columns whose NaN means "none yet", not a blow-up."""


def _blown_up(world: World, what: str, checkpoint: Path) -> SimulationError:
    kept = (f"{checkpoint.name} holds the last good frame" if world.frame > 0
            else "nothing was written")
    return SimulationError(f"simulation blew up by frame {world.frame} (t={world.t:.6g} s): "
                           f"{what}; stopped before writing it ({kept}); try a smaller dt")


def _check_finite(world: World, arrays: dict[str, Any], row: dict[str, float | int],
                  checkpoint: Path) -> None:
    """Refuse a frame with a non-finite position or diagnostic (a flock at speed 1e308)."""
    position = arrays.get("position")
    if position is not None and not np.isfinite(position).all():
        raise _blown_up(world, "non-finite positions", checkpoint)
    # NaN in a column that means "none yet" (the wet front before anything is wet) is
    # the scene's business; anywhere else it is a blow-up.
    bad = [key for key, value in row.items() if isinstance(value, float)
           and not math.isfinite(value) and key not in MAY_BE_NAN]
    if bad:
        raise _blown_up(world, f"{bad[0]} is {row[bad[0]]}", checkpoint)


def _check_conserved(world: World, name: str, first: float, now: float,
                     checkpoint: Path) -> None:
    """Refuse a conserved quantity grown a hundredfold past its start's scale (an NVE
    run at too large a dt heats without bound: LJ at dt = 0.5 reached T = 1.5e45)."""
    if abs(now - first) > 100.0 * max(abs(first), 1.0):
        raise _blown_up(world, f"{name} went from {first:.6g} to {now:.6g}", checkpoint)


def _drive(built: BuiltScene, scene_text: str, model: str, seed: int, out: Path,
           total_frames: int, keep_frames: int, progress: Progress | None,
           inputs: dict[str, str],
           surface: Callable[[int, dict[str, Any]], None] | None = None) -> RunResult:
    checkpoint_every = built.checkpoint_every
    rows = built.observables or World.diagnostics
    world = built.world
    attributes: dict[str, Any] = {
        "motes_version": __version__, "scene": scene_text, "model": model, "seed": seed,
        "dim": world.dim,
        "fps": world.fps, "bounds": built.bounds, "spheres": built.spheres,
        "segments": built.segments,
    }
    writer = RunFileWriter(out, attributes, keep_frames=keep_frames)
    diagnostics = DiagnosticsWriter(out / "diagnostics.csv", keep_frames=keep_frames)
    checkpoint = out / "checkpoint.h5"

    conserved_at_start: list[float] = []

    def observe(world: World) -> None:
        arrays, row = world.primary.frame_arrays(), rows(world)
        # A blown-up state is not written: the run stops at its last good checkpoint.
        _check_finite(world, arrays, row, checkpoint)
        if built.conserved is not None:
            conserved_at_start.append(float(row[built.conserved]))
            _check_conserved(world, built.conserved, conserved_at_start[0],
                             float(row[built.conserved]), checkpoint)
        writer.write_arrays(world.frame, world.t, world.steps, arrays, frame_models(world))
        if surface is not None:  # [surface]: the frame's mesh, beside it
            surface(world.frame, arrays)
        diagnostics.add(row)
        if world.frame % checkpoint_every == 0 or world.frame == total_frames:
            write_checkpoint(checkpoint, world, scene_text, inputs)
        if progress is not None:
            progress(world, total_frames)

    world.observers = [observe]
    start = time.perf_counter()
    with _stop_on_interrupt() as stop_requested:
        while world.frame < total_frames:
            world.advance_frame()
            if stop_requested() and world.frame < total_frames:
                write_checkpoint(checkpoint, world, scene_text, inputs)
                raise RunInterruptedError(f"stopped at frame {world.frame}; continue with "
                                          f"'motes resume {out}'")
    return RunResult(out=out, frames=world.frame, time=world.t,
                     steps=world.steps, seconds=time.perf_counter() - start)


def run_scene(loaded: LoadedScene, out: Path, *, frames: int | None = None,
              duration: float | None = None, progress: Progress | None = None,
              force: bool = False) -> RunResult:
    """Simulate a scene from the start into ``out`` (run.h5, diagnostics.csv, checkpoint.h5).

    ``frames`` or ``duration`` (simulated seconds, rounded to frames) override the scene's
    own length. A folder holding a run already is refused unless ``force`` (then that
    run's files are removed first: :func:`prepare_output`). The caller holds the folder
    against other writers (``motes run`` does: :func:`motes.io.lock.output_lock`).
    """
    scene = loaded.scene
    # Build first: a scene that cannot be built (a missing mesh) leaves no folder behind.
    built = build_scene(scene)
    # A colouring that names no field fails now, not after the whole simulation.
    check_color_by(scene.render.color_by, built.world.primary.frame_arrays())
    prepare_output(out, force=force)
    total = built.frames
    if frames is not None:
        total = frames
    elif duration is not None:
        total = max(1, round(duration * built.world.fps))
    text = loaded.resolved_toml()
    inputs = {path: file_digest(Path(path)) for path in input_files(text)}
    return _drive(built, text, scene.model, scene.seed, out, total, keep_frames=0,
                  progress=progress, inputs=inputs, surface=surface_writer(scene, out))


def resume_run(out: Path, *, frames: int | None = None,
               progress: Progress | None = None) -> RunResult:
    """Continue the run in ``out`` from its checkpoint, to ``frames`` frames in total.

    The scene is rebuilt from the resolved scene text stored in the checkpoint, then every
    model's state (particles, counters, stepper memory) and every coupling's are restored,
    so the frames that follow are bit-for-bit those of an uninterrupted run.
    """
    path = out / "checkpoint.h5"
    if not path.exists():
        raise FileNotFoundError(f"{out}: no checkpoint.h5 to resume from")
    state = read_checkpoint(path)
    for name, digest in state["inputs"].items():  # the files the run read, unchanged
        if not Path(name).is_file():
            raise FileNotFoundError(f"{name}: an input file of this run is gone; resuming "
                                    "needs it as it was")
        if file_digest(Path(name)) != digest:
            raise ValueError(f"{name}: changed since the run started (its SHA-256 differs); "
                             "resuming would not continue the same run — rerun the scene")
    loaded = parse_scene(state["scene"], f"{path} (scene)")
    scene = loaded.scene
    built = build_scene(scene)
    built.world.load_state_dict(state["world"])
    done = built.world.frame
    if done < 0:
        raise ValueError(f"{path}: its frame counter is {done}; the checkpoint is damaged")
    missing = [k for k in range(done + 1)
               if not (out / "frames" / f"{frame_name(k)}.h5").exists()]
    if missing:
        raise FileNotFoundError(f"{out}: frame {missing[0]} of the {done + 1} the checkpoint "
                                f"follows is missing (frames/{frame_name(missing[0])}.h5); "
                                "run the scene again")
    total = frames if frames is not None else max(built.frames, done)
    if total < done:
        raise ValueError(f"the run already has {done} frames; ask for more than that")
    return _drive(built, state["scene"], scene.model, scene.seed, out, total, keep_frames=done + 1,
                  progress=progress, inputs=state["inputs"], surface=surface_writer(scene, out))
