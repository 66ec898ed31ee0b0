"""Export a run's frames from ``run.h5`` into ``OUT/export/`` for other tools."""

from __future__ import annotations

import os
import shutil
from collections.abc import Callable, Iterator
from pathlib import Path

from motes.io.export_ply import write_ply
from motes.io.export_usd import usd_available, write_usd
from motes.io.export_vtk import write_pvd, write_vtu
from motes.io.runfile import FrameData, read_frame, run_info

__all__ = ["EXPORT_FORMATS", "export_run"]

EXPORT_FORMATS = ("ply", "vtu", "usd")


def _frames(out: Path, count: int) -> Iterator[FrameData]:
    for index in range(count):
        yield read_frame(out, index)


def export_run(out: Path, formats: tuple[str, ...],
               progress: Callable[[str], None] | None = None) -> list[Path]:
    """Write the requested formats; each appears complete or not at all.

    ``ply``: ``export/ply/frame_NNNNNN.ply``; ``vtu``: ``export/vtu/frame_NNNNNN.vtu`` with
    ``export/vtu/motes.pvd``; ``usd``: ``export/motes.usdc`` (needs ``motes[usd]``).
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
    root.mkdir(exist_ok=True)
    written = []
    for kind in formats:
        if progress is not None:
            progress(kind)
        if kind == "usd":
            target = root / "motes.usdc"
            partial = root / ".motes.partial.usdc"
            try:
                write_usd(partial, _frames(out, count), fps, dim)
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
            entries = []
            for frame in _frames(out, count):
                name = f"frame_{frame.index:06d}.{kind}"
                (write_ply if kind == "ply" else write_vtu)(partial / name, frame)
                entries.append((frame.time, name))
            if kind == "vtu":
                write_pvd(partial / "motes.pvd", entries)
            shutil.rmtree(target, ignore_errors=True)
            os.replace(partial, target)
        finally:
            shutil.rmtree(partial, ignore_errors=True)
        written.append(target)
    return written
