"""One writer per output folder: an exclusive lock held while a run writes there.

``motes run``, ``resume`` and the rendering and export that follow them hold an advisory
lock (``flock``) on ``OUT/.motes.lock`` for as long as they write into OUT. A second
writer is refused with one line naming the folder and the process holding it, instead of
sharing temporary names with the first and mixing two runs in one folder. The operating
system drops the lock when its process ends, however it ends (SIGKILL included), so a
killed run never leaves a folder locked.
"""

from __future__ import annotations

import fcntl
import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

__all__ = ["LOCK_NAME", "OutputBusyError", "OutputFolderError", "output_lock"]

LOCK_NAME = ".motes.lock"
"""The lock file in an output folder (it stays; only the lock on it comes and goes)."""


class OutputFolderError(OSError):
    """The output folder cannot be used (it cannot be created or written, or is held)."""


class OutputBusyError(OutputFolderError):
    """Another process is writing into the output folder."""


@contextmanager
def output_lock(out: Path) -> Iterator[None]:
    """Hold the output folder ``out`` (created if missing) for the block.

    Raises
    ------
    OutputBusyError
        When another process holds it.
    """
    out = Path(out)
    created = not out.exists()
    try:
        out.mkdir(parents=True, exist_ok=True)
        descriptor = os.open(out / LOCK_NAME, os.O_RDWR | os.O_CREAT, 0o644)
    except OSError as error:
        raise OutputFolderError(f"cannot write into {out}: {error.strerror or error}"
                                ) from None
    try:
        try:
            fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(descriptor, 32, 0).decode(errors="replace").strip() or "?"
            raise OutputBusyError(f"{out}: another motes process (pid {holder}) is writing "
                                  "there; wait for it to finish or choose another folder "
                                  "with -o") from None
        os.ftruncate(descriptor, 0)
        os.pwrite(descriptor, f"{os.getpid()}\n".encode(), 0)
        yield
    finally:
        if created and [p.name for p in out.iterdir()] == [LOCK_NAME]:
            # A run refused before it wrote anything leaves no folder behind.
            (out / LOCK_NAME).unlink()
            out.rmdir()
        os.close(descriptor)  # closing drops the lock
