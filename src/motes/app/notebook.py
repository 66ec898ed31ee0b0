"""motes in Jupyter: ``motes.run(...)`` and ``motes.open(...)`` give a :class:`Run`.

A :class:`Run` is a run folder (``run.h5``, ``diagnostics.csv``, the movie) with a rich
display: the movie, the diagnostics against time and the scene's summary, inline and
offline. :meth:`Run.view` embeds the browser viewer (``motes view``) in the notebook,
served on loopback from a thread of the kernel, so it ends with the kernel; :func:`start`
runs a scene in a process of its own, which the viewer follows live. Nothing here
is imported by ``import motes``; IPython is needed only for the progress bar.
"""

from __future__ import annotations

import csv
import dataclasses
import html
import os
import re
import subprocess
import sys
import threading
import time
import tomllib
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motes.io.runfile import FrameData, read_frame, run_info
from motes.render.inline import figure_html, movie_html, table_html
from motes.scene.load import LoadedScene

__all__ = ["Run", "Viewer", "open", "run", "start"]

_LOGGED_FRAME = re.compile(r"frame (\d+)/(\d+)\s+t=(\S+) s")
"""A progress line of ``motes run`` (``frame 6/100  t=0.24 s  steps=51  …``)."""


@dataclass(frozen=True)
class Run:
    """A finished (or growing) run folder.

    Parameters
    ----------
    folder : Path
        The run's output folder (holding ``run.h5``).
    process : subprocess.Popen, optional
        The ``motes run`` still writing it (:func:`start`).
    """

    folder: Path
    process: subprocess.Popen[bytes] | None = field(default=None, compare=False, repr=False)

    @property
    def running(self) -> bool:
        """Whether the run is still being simulated (or rendered) in the background."""
        return self.process is not None and self.process.poll() is None

    def wait(self, timeout: float | None = None, *, progress: bool = True) -> Run:
        """Wait for a background run to end, showing how far it has got (a bar in a
        notebook, a line every two seconds elsewhere, from the frames its log reports);
        refused with its last error line if it failed."""
        if self.process is None:
            return self
        if progress:
            self._follow(timeout)
        if self.process.wait(timeout) != 0:
            lines = self._log.read_text().splitlines()
            raise RuntimeError(lines[-1] if lines else f"motes run exited with "
                                                       f"{self.process.returncode}")
        return self

    @property
    def _log(self) -> Path:
        """Where :func:`start`'s process writes its output."""
        return self.folder.parent / f".{self.folder.name}.log"

    def _follow(self, timeout: float | None) -> None:
        """Update a progress bar from the log's latest ``frame k/N  t=… s`` line until the
        process ends (or ``timeout`` passes)."""
        assert self.process is not None
        update, shown = _progress(), (-1, -1)
        end = None if timeout is None else time.monotonic() + timeout
        while True:
            done = self.process.poll() is not None
            found = _LOGGED_FRAME.findall(self._log.read_text()) if self._log.exists() else []
            if found and (int(found[-1][0]), int(found[-1][1])) != shown:
                frame, total, t = found[-1]
                shown = (int(frame), int(total))
                update(SimpleNamespace(frame=shown[0], t=float(t)), shown[1])
            if done or (end is not None and time.monotonic() > end):
                return
            time.sleep(0.25)

    @property
    def info(self) -> dict[str, Any]:
        """The run's attributes (scene, dim, fps, frame count, …), re-read each time."""
        return run_info(self.folder)

    @property
    def diagnostics(self) -> dict[str, NDArray[np.float64]]:
        """``diagnostics.csv`` by column, one value per frame."""
        with (self.folder / "diagnostics.csv").open(newline="") as file:
            rows = list(csv.DictReader(file))
        if not rows:
            return {}
        return {name: np.array([float(row[name]) for row in rows]) for name in rows[0]}

    def frame(self, index: int) -> FrameData:
        """Frame ``index`` (negative counts from the end): arrays and the other models'."""
        count = int(self.info["frame_count"])
        if not -count <= index < count:
            raise IndexError(f"frame {index} is not in this run's {count} frames")
        return read_frame(self.folder, index % count)

    @property
    def movie(self) -> Path | None:
        """The movie ``motes run`` rendered (MP4 or GIF), if any."""
        for name in ("movie.mp4", "movie.gif"):
            if (self.folder / name).is_file():
                return self.folder / name
        return None

    def plot(self, path: Path, columns: Sequence[str] = ()) -> None:
        """Write the diagnostics against time (PNG): ``columns``, or the energies and the
        particle count where the run has them (the first four columns otherwise)."""
        from motes.render.plots import figure

        table = self.diagnostics
        shown = [c for c in (columns or ("kinetic", "potential", "particles")) if c in table]
        if not columns and not shown:
            shown = [c for c in table if c not in ("frame", "step", "time")][:4]
        unknown = sorted(set(columns) - set(table))
        if unknown:
            raise KeyError(f"no diagnostics column {', '.join(unknown)} (has "
                           f"{', '.join(table)})")
        with figure(path, size=(6.4, 3.2)) as (_fig, ax):
            for name in shown:
                ax.plot(table["time"], table[name], label=name)
            ax.set_xlabel("t (s)")
            if shown:
                ax.legend(fontsize=8)

    def _repr_html_(self) -> str:
        info = self.info
        scene = tomllib.loads(str(info.get("scene", "")))
        name = str(scene.get("name", self.folder.name))
        rows = [("model", info.get("model", "")), ("dimensions", info.get("dim", "")),
                ("frames", f"{info.get('frame_count', 0)} at {info.get('fps', 0):g} fps"),
                ("folder", self.folder.as_posix())]
        parts = [f"<h4>motes run: {html.escape(name)}</h4>",
                 f"<p>{html.escape(str(scene.get('description', '')))}</p>",
                 table_html(("", ""), rows)]
        if self.movie is not None:
            parts.append(movie_html(self.movie))
        if (self.folder / "diagnostics.csv").is_file() and self.diagnostics:
            parts.append(figure_html(self.plot, "diagnostics", width=640))
        return "".join(parts)

    def view(self, *, height: int = 540) -> Viewer:
        """The browser viewer of this run, embedded (shown when it is a cell's value)."""
        from motes.view.server import serve

        server = serve(self.folder, "127.0.0.1", 0)
        server.start_background()
        return Viewer(server, height)


class Viewer:
    """A viewer server on loopback shown as an ``<iframe>``; :meth:`close` stops it (it
    stops with the kernel in any case: its threads are daemons)."""

    def __init__(self, server: Any, height: int) -> None:
        self.server, self.height = server, height

    @property
    def url(self) -> str:
        return str(self.server.url)

    def close(self) -> None:
        """Stop serving and free the port."""
        self.server.shutdown()
        self.server.server_close()

    def _repr_html_(self) -> str:
        return (f'<iframe src="{html.escape(self.url)}" width="100%" height="{self.height}" '
                f'style="border:0"></iframe>')


def open(folder: str | Path) -> Run:  # motes.open, as the issue names it (not the builtin)
    """The run in ``folder`` (refused with one line if it holds none)."""
    folder = Path(folder)
    if not (folder / "run.h5").is_file():
        raise FileNotFoundError(f"{folder}: no run.h5 here (not a motes run folder)")
    run_info(folder)  # readable, or a clear error now
    return Run(folder)


def run(scene: str | LoadedScene, *, output: str | Path | None = None, frames: int | None = None,
        duration: float | None = None, overrides: Sequence[str] = (), seed: int | None = None,
        movie: str = "mp4", force: bool | None = None, progress: bool = True,
        width: int | None = 640) -> Run:
    """Simulate a scene as ``motes run`` does and return its :class:`Run`.

    Parameters
    ----------
    scene : str or LoadedScene
        A built-in scene's name, a scene file, or a scene made in Python
        (:func:`motes.scene.scene`).
    output : path, optional
        Output folder; ``motes-out/<scene name>`` by default.
    frames, duration : optional
        Length of the run (frames, or simulated seconds), instead of the scene's.
    overrides : sequence of str
        ``key.path=value`` assignments, as ``--set``.
    seed : int, optional
    movie : {"mp4", "gif", "none"}
    force : bool, optional
        Replace a run already in ``output``. By default only the default folder is
        replaced (re-running a cell), an explicit ``output`` never.
    progress : bool
        A progress bar in the notebook (plain lines elsewhere).
    width : int or None
        The movie's width at most, pixels (its height keeps the scene's aspect): the movie
        is embedded in the notebook, where 640 is plenty; None keeps the scene's size.
    """
    from motes.app.runner import run_scene
    from motes.io.lock import output_lock

    loaded, out = _prepared(scene, output, overrides, seed, movie)
    replace = output is None if force is None else force
    with output_lock(out):
        run_scene(loaded, out, frames=frames, duration=duration,
                  progress=_progress() if progress else None, force=replace)
        if movie != "none":
            from motes.render.movie import MovieSettings, render_run
            from motes.scene.scenery import scenery_factory

            settings = MovieSettings.from_scene(loaded.scene.render.model_dump(mode="json"))
            if width is not None and settings.width > width:
                height = max(16, 2 * round(settings.height * width / settings.width / 2))
                settings = dataclasses.replace(settings, width=max(16, 2 * (width // 2)),
                                               height=height)
            render_run(out, settings, movie, scenery=scenery_factory(out, settings.color_by))
    return Run(out)


def start(scene: str | LoadedScene, *, output: str | Path | None = None,
          frames: int | None = None, duration: float | None = None,
          overrides: Sequence[str] = (), seed: int | None = None, movie: str = "mp4",
          force: bool | None = None) -> Run:
    """Start ``motes run`` in a process of its own and return its :class:`Run` at once
    (arguments as :func:`run`): ``run.view()`` follows it live while the kernel stays
    free; ``run.wait()`` waits for it. Its output goes to ``.<folder>.log`` beside the
    folder."""
    loaded, out = _prepared(scene, output, overrides, seed, movie)
    out.parent.mkdir(parents=True, exist_ok=True)
    text = out.parent / f".{out.name}.toml"
    loaded.to_toml(text)  # checked now: a bad scene fails here, not in the process
    # Not --quiet: its frame lines in the log are what Run.wait's progress bar shows.
    command = [sys.executable, "-m", "motes", "run", str(text), "-o", str(out),
               "--render", movie]
    if frames is not None:
        command += ["--frames", str(frames)]
    if duration is not None:
        command += ["--duration", str(duration)]
    if (output is None if force is None else force):
        command.append("--force")
    with (out.parent / f".{out.name}.log").open("wb") as log:
        # A kernel sets FORCE_COLOR, which would make the child draw a terminal's bar into
        # its log; without it the child writes the plain frame lines Run.wait reads.
        env = {k: v for k, v in os.environ.items() if k not in ("FORCE_COLOR", "CLICOLOR_FORCE")}
        process = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, env=env)
    return Run(out, process)


def _prepared(scene: str | LoadedScene, output: str | Path | None, overrides: Sequence[str],
              seed: int | None, movie: str) -> tuple[LoadedScene, Path]:
    """The checked scene with its overrides and seed, and its output folder
    (``motes-out/<scene name>`` by default), for :func:`run` and :func:`start`."""
    from motes.scene.load import load_scene, parse_scene

    if movie not in ("mp4", "gif", "none"):
        raise ValueError(f"movie must be mp4, gif or none, got {movie!r}")
    if isinstance(scene, LoadedScene):
        extra = (*overrides, f"seed={seed}") if seed is not None else tuple(overrides)
        loaded = parse_scene(scene.resolved_toml(), scene.origin, extra) if extra else scene
    else:
        loaded = load_scene(scene, tuple(overrides), seed=seed)
    return loaded, (Path(output) if output is not None
                    else Path("motes-out") / loaded.scene.name)


def _progress() -> Any:
    """A per-frame callback drawing an HTML ``<progress>`` bar in the cell's output (at
    most four updates a second), or printing a line every two seconds outside IPython."""
    started, last = time.perf_counter(), [0.0]
    lock = threading.Lock()
    try:
        from IPython import get_ipython
        from IPython.display import HTML, display
    except ImportError:
        get_ipython = None  # type: ignore[assignment]
    if get_ipython is None or get_ipython() is None:
        def plain(world: Any, total: int) -> None:
            now = time.perf_counter()
            if now - last[0] >= 2.0 or world.frame == total:
                last[0] = now
                print(f"frame {world.frame}/{total}  t={world.t:.4g} s", flush=True)
        return plain
    handle = display(HTML(""), display_id=True)

    def bar(world: Any, total: int) -> None:
        now = time.perf_counter()
        with lock:
            if now - last[0] < 0.25 and world.frame != total:
                return
            last[0] = now
        rate = world.frame / max(now - started, 1e-9)
        handle.update(HTML(
            f'<progress value="{world.frame}" max="{total}" style="width:60%"></progress> '
            f"frame {world.frame}/{total} · t = {world.t:.3g} s · {rate:.1f} frames/s"))
    return bar
