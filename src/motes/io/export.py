"""Export a run's frames from ``run.h5`` into ``OUT/export/`` for other tools."""

from __future__ import annotations

import os
import shutil
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np

from motes.io.export_ply import write_ply
from motes.io.export_usd import StageProps, usd_available, write_usd
from motes.io.export_vtk import write_pvd, write_vtu
from motes.io.runfile import FrameData, read_frame, run_info

__all__ = ["EXPORT_FORMATS", "export_run"]

EXPORT_FORMATS = ("ply", "vtu", "usd")


def _frames(out: Path, count: int, model: str | None = None) -> Iterator[FrameData]:
    """The run's frames; with ``model``, that further model's samples as frames."""
    for index in range(count):
        frame = read_frame(out, index)
        yield frame if model is None else _model_frame(frame, model)


def _model_frame(frame: FrameData, model: str) -> FrameData:
    """A further model's arrays (a porous body's samples) as a frame of its own.

    Only per-sample arrays are kept (a rigid body's ``pose`` and ``velocity`` are the
    body's, not its samples'). Samples without ids of their own get id = sample index, and
    velocity 0 where the model stores none.
    """
    n = frame.models[model]["position"].shape[0]
    arrays = {key: values for key, values in frame.models[model].items()
              if values.ndim >= 1 and values.shape[0] == n
              and not (key in ("pose", "velocity") and values.ndim == 1)}
    arrays.setdefault("velocity", np.zeros_like(arrays["position"]))
    arrays.setdefault("id", np.arange(n, dtype=np.int64))
    return FrameData(index=frame.index, time=frame.time, arrays=arrays)


USD_RESERVED = ("particles", "camera", "tank")
"""Prim names of the stage's own: a model of one of these names goes to ``model_<name>``."""


def export_run(out: Path, formats: tuple[str, ...],
               progress: Callable[[str], None] | None = None,
               props: StageProps | None = None) -> list[Path]:
    """Write the requested formats; each appears complete or not at all.

    ``ply``: ``export/ply/frame_NNNNNN.ply``; ``vtu``: ``export/vtu/frame_NNNNNN.vtu`` with
    ``export/vtu/motes.pvd``; ``usd``: ``export/motes.usdc`` (needs ``motes[usd]``).
    Further models (a porous body) go beside the particles as ``<model>_NNNNNN.ply`` and
    ``<model>_NNNNNN.vtu`` with ``<model>.pvd``, and into the one USD stage as
    ``/motes/<model>`` (the particles are ``/motes/particles``; ``props`` adds the camera
    and the tank), every per-sample field (``saturation``) a PLY property, VTK point array
    or USD primvar.
    """
    unknown = [f for f in formats if f not in EXPORT_FORMATS]
    if unknown:
        raise ValueError(f"unknown export format {unknown[0]!r}; allowed: "
                         f"{', '.join(EXPORT_FORMATS)}")
    if "usd" in formats and not usd_available():
        raise ValueError("USD export needs usd-core: pip install 'motes[usd]'")
    info = run_info(out)
    count, fps, dim = int(info["frame_count"]), float(info["fps"]), int(info["dim"])
    root = Path(out) / "export"
    created = not root.exists()
    root.mkdir(exist_ok=True)
    try:
        return _export(out, root, formats, count, fps, dim, progress, props)
    except BaseException:
        if created and not any(root.iterdir()):
            root.rmdir()  # a failed export leaves no empty folder behind
        raise


def _export(out: Path, root: Path, formats: tuple[str, ...], count: int, fps: float, dim: int,
            progress: Callable[[str], None] | None, props: StageProps | None) -> list[Path]:
    models = sorted(read_frame(out, 0).models) if count else []
    written = []
    for kind in formats:
        if progress is not None:
            progress(kind)
        if kind == "usd":
            target, partial = root / "motes.usdc", root / ".motes.partial.usdc"
            streams = {"particles": _frames(out, count)}
            streams.update({(f"model_{m}" if m in USD_RESERVED else m): _frames(out, count, m)
                            for m in models})
            try:
                write_usd(partial, streams, fps, dim, props, surface_frames=_frames(out, count))
                os.replace(partial, target)
            finally:
                partial.unlink(missing_ok=True)
            written.append(target)
            continue
        target = root / kind
        partial = root / f".{kind}.partial"
        shutil.rmtree(partial, ignore_errors=True)
        partial.mkdir()
        try:
            for stem, model in [("frame", None), *((m, m) for m in models)]:
                entries = []
                for frame in _frames(out, count, model):
                    name = f"{stem}_{frame.index:06d}.{kind}"
                    (write_ply if kind == "ply" else write_vtu)(partial / name, frame)
                    entries.append((frame.time, name))
                if kind == "vtu":
                    write_pvd(partial / ("motes.pvd" if model is None else f"{model}.pvd"),
                              entries)
            shutil.rmtree(target, ignore_errors=True)
            os.replace(partial, target)
        finally:
            shutil.rmtree(partial, ignore_errors=True)
        written.append(target)
    return written
