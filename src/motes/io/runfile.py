"""The run file ``OUT/run.h5``: attributes of the run and one group per finished frame.

Each frame is written to its own file ``OUT/frames/NNNNNN.h5`` (temporary name, then
rename) and ``run.h5`` is rewritten, also atomically, as a small index whose group
``frames/NNNNNN`` is an HDF5 external link to that file. h5py follows the links
transparently, and a run killed at any instant (even by SIGKILL) leaves a ``run.h5``
that opens and lists every frame that was finished.
"""

from __future__ import annotations

from collections.abc import Collection
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import h5py
import numpy as np
from numpy.typing import NDArray

from motes.io.atomic import atomic_path
from motes.state import Particles

__all__ = ["FrameData", "RunFileWriter", "frame_name", "read_arrays", "read_frame", "run_info"]


def frame_name(index: int) -> str:
    """``frames/NNNNNN`` group name of a frame index."""
    return f"{index:06d}"


@dataclass(frozen=True)
class FrameData:
    """One frame read back: time, per-particle arrays (``position``, ``id``, fields) and
    the arrays of any further models (``models[name][field]``, e.g. a porous body's
    ``saturation``)."""

    index: int
    time: float
    arrays: dict[str, NDArray[Any]]
    models: dict[str, dict[str, NDArray[Any]]] = field(default_factory=dict)


class RunFileWriter:
    """Observer that stores every frame of a simulation.

    Parameters
    ----------
    out : Path
        Run folder.
    attributes : dict
        Root attributes (``motes_version``, ``scene``, ``seed``, ``dim``).
    keep_frames : int
        Frames already on disk that stay (when resuming from frame ``keep_frames - 1``).
    """

    def __init__(self, out: Path, attributes: dict[str, Any], keep_frames: int = 0) -> None:
        self.out = Path(out)
        self.attributes = attributes
        self.frames_dir = self.out / "frames"
        self.frames_dir.mkdir(parents=True, exist_ok=True)
        self.count = keep_frames
        stale = [path for path in self.frames_dir.glob("*.h5")
                 if path.stem.isdigit() and int(path.stem) >= keep_frames]
        if stale:
            # The index first, then the files: a run killed in between (resuming) still
            # lists only frames that exist.
            self._write_index()
            for path in stale:
                path.unlink()

    def write(self, index: int, time: float, particles: Particles, step: int,
              models: dict[str, dict[str, NDArray[Any]]] | None = None) -> None:
        """Write frame ``index`` and publish it in the index.

        ``models`` holds the arrays of further models by name (a porous body's samples),
        stored as ``models/<name>/<field>`` in the frame.
        """
        self.write_arrays(index, time, step, particles.arrays(), models)

    def write_arrays(self, index: int, time: float, step: int, arrays: dict[str, NDArray[Any]],
                     models: dict[str, dict[str, NDArray[Any]]] | None = None) -> None:
        """Write frame ``index`` from the primary model's arrays (``position`` first) and
        the further models' (``models/<name>/<field>``), and publish it in the index."""
        path = self.frames_dir / f"{frame_name(index)}.h5"
        with atomic_path(path) as temporary, h5py.File(temporary, "w") as file:
            group = file.create_group("frame")
            group.attrs["time"] = time
            group.attrs["step"] = step
            for name, values in arrays.items():
                group.create_dataset(name, data=values)
            for model, model_arrays in (models or {}).items():
                subgroup = group.create_group(f"models/{model}")
                for name, values in model_arrays.items():
                    subgroup.create_dataset(name, data=values)
        self.count = index + 1
        self._write_index()

    def _write_index(self) -> None:
        with atomic_path(self.out / "run.h5") as temporary, h5py.File(temporary, "w") as file:
            for key, value in self.attributes.items():
                file.attrs[key] = value
            file.attrs["frame_count"] = self.count
            frames = file.create_group("frames")
            for index in range(self.count):
                name = frame_name(index)
                frames[name] = h5py.ExternalLink(f"frames/{name}.h5", "/frame")


def run_info(out: Path) -> dict[str, Any]:
    """Root attributes of ``OUT/run.h5`` (raises FileNotFoundError/OSError if unreadable)."""
    with h5py.File(Path(out) / "run.h5", "r") as file:
        return {key: (value.item() if isinstance(value, np.generic) else value)
                for key, value in file.attrs.items()}


def read_frame(out: Path, index: int) -> FrameData:
    """Read frame ``index`` of a run."""
    with h5py.File(Path(out) / "run.h5", "r") as file:
        group = file["frames"][frame_name(index)]
        arrays = {name: np.asarray(item) for name, item in group.items()
                  if isinstance(item, h5py.Dataset)}
        models = {name: {key: np.asarray(values) for key, values in model.items()}
                  for name, model in group.get("models", {}).items()}
        return FrameData(index=index, time=float(group.attrs["time"]), arrays=arrays,
                         models=models)


def read_arrays(out: Path, index: int, names: Collection[str], model: str | None = None
                ) -> tuple[float, dict[str, NDArray[Any]]]:
    """Time and only the arrays ``names`` (those present) of frame ``index``.

    ``model`` names a further model (``models/<model>``) instead of the particles. A view
    of one frame needs two of the frame's many arrays; this reads just those. Raises
    KeyError when the frame has no such model.
    """
    with h5py.File(Path(out) / "run.h5", "r") as file:
        frame = file["frames"][frame_name(index)]
        group = frame
        if model is not None:
            if model not in frame.get("models", {}):
                raise KeyError(model)
            group = frame["models"][model]
        arrays = {}
        for name in names:
            item = group.get(name)
            if isinstance(item, h5py.Dataset):
                arrays[name] = item[()]
        return float(frame.attrs["time"]), arrays
