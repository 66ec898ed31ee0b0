"""Frame sinks: H.264 MP4 (through imageio-ffmpeg), animated GIF, PNG sequences.

Every sink writes under a temporary name and publishes the result only in ``close()``;
``abort()`` removes what was written, so a failed render leaves nothing behind.
"""

from __future__ import annotations

import contextlib
import os
import shutil
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motes.io.atomic import partial_name

__all__ = ["FORMATS", "FrameSink", "open_sink"]

FORMATS = ("mp4", "gif", "png")


class FrameSink:
    """Accepts RGB frames (height, width, 3) uint8 and writes them to ``path``."""

    def __init__(self, path: Path, kind: str, fps: float) -> None:
        if kind not in FORMATS:
            raise ValueError(f"unknown movie format {kind!r}; allowed: {', '.join(FORMATS)}")
        self.path, self.kind, self.fps = Path(path), kind, fps
        self.temporary = partial_name(self.path)
        self._writer: Any = None
        self._frames: list[NDArray[np.uint8]] = []
        self.count = 0
        if kind == "png":
            shutil.rmtree(self.temporary, ignore_errors=True)
            self.temporary.mkdir(parents=True)

    def add(self, image: NDArray[np.uint8]) -> None:
        """Append one frame."""
        if self.kind == "mp4":
            if self._writer is None:
                import imageio_ffmpeg

                height, width = image.shape[:2]
                self._writer = imageio_ffmpeg.write_frames(
                    str(self.temporary), (width, height), fps=self.fps, codec="libx264",
                    pix_fmt_in="rgb24", pix_fmt_out="yuv420p", quality=None,
                    output_params=["-crf", "18", "-preset", "medium", "-movflags", "+faststart"],
                    macro_block_size=2, ffmpeg_log_level="error",
                )
                self._writer.send(None)
            self._writer.send(np.ascontiguousarray(image))
        elif self.kind == "gif":
            self._frames.append(image)
        else:
            import imageio.v3 as iio

            iio.imwrite(self.temporary / f"frame_{self.count:06d}.png", image)
        self.count += 1

    def close(self) -> Path:
        """Finish writing and publish the file (or folder, for PNG)."""
        if self.kind == "mp4" and self._writer is not None:
            self._writer.close()
        elif self.kind == "gif":
            import imageio.v3 as iio

            iio.imwrite(self.temporary, np.stack(self._frames), extension=".gif",
                        duration=1000.0 / self.fps, loop=0)
        if self.kind == "png":
            shutil.rmtree(self.path, ignore_errors=True)
        os.replace(self.temporary, self.path)
        return self.path

    def abort(self) -> None:
        """Discard everything written so far."""
        if self._writer is not None:
            with contextlib.suppress(Exception):  # the file is being discarded anyway
                self._writer.close()
        if self.temporary.is_dir():
            shutil.rmtree(self.temporary, ignore_errors=True)
        else:
            self.temporary.unlink(missing_ok=True)


def open_sink(out: Path, kind: str, fps: float, name: str = "movie") -> FrameSink:
    """A sink for ``OUT/movie.mp4``, ``OUT/movie.gif`` or the folder ``OUT/png``."""
    target = Path(out) / ("png" if kind == "png" else f"{name}.{kind}")
    return FrameSink(target, kind, fps)
