"""The run file ``OUT/run.h5``: attributes of the run and one group per finished frame.

Each frame is written to its own file ``OUT/frames/NNNNNN.h5`` (temporary name, then
rename) and only then listed in ``run.h5``, a small index whose group ``frames/NNNNNN`` is
an HDF5 external link to that file. h5py follows the links transparently. The index is
written whole (temporary name, then rename) when a run starts or resumes, and between
those one link is added in place per frame, so a frame costs the same at frame 10 and at
frame 10,000 (rewriting the index every frame cost 150 ms a frame at 10,000). A run killed
at any instant (even by SIGKILL) leaves every finished frame's file, and an index that
lists them (``motes resume`` rewrites it whole, so even one cut in the middle of adding a
link is mended). The layout is documented in ``docs/runfile.md``.
"""

from __future__ import annotations

import time
from collections.abc import Collection
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import h5py
import numpy as np
from numpy.typing import NDArray

from motes.io.atomic import atomic_path
from motes.state import Particles

__all__ = ["UNITS", "FrameData", "RunFileWriter", "frame_name", "open_run", "pack_run",
           "read_arrays", "read_frame", "run_info"]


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
        # The index first, then the files: a run killed in between (resuming) still lists
        # only frames that exist.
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
                _dataset(group, name, values)
            for model, model_arrays in (models or {}).items():
                subgroup = group.create_group(f"models/{model}")
                for name, values in model_arrays.items():
                    _dataset(subgroup, name, values)
        self.count = index + 1
        self._add_to_index(index)

    def _add_to_index(self, index: int) -> None:
        """List frame ``index`` in run.h5, in place (constant cost per frame)."""
        with h5py.File(self.out / "run.h5", "r+") as file:
            name = frame_name(index)
            if name not in file["frames"]:  # a resumed run writes its first frame again
                file["frames"][name] = h5py.ExternalLink(f"frames/{name}.h5", "/frame")
            file.attrs["frame_count"] = self.count

    def _write_index(self) -> None:
        with atomic_path(self.out / "run.h5") as temporary, h5py.File(temporary, "w") as file:
            for key, value in self.attributes.items():
                file.attrs[key] = value
            file.attrs["frame_count"] = self.count
            frames = file.create_group("frames")
            for index in range(self.count):
                name = frame_name(index)
                frames[name] = h5py.ExternalLink(f"frames/{name}.h5", "/frame")


UNITS = {"position": "m", "velocity": "m/s", "mass": "kg", "radius": "m", "color": "1",
         "age": "s", "lifetime": "s", "saturation": "1", "water": "kg", "buffer": "kg",
         "density": "kg/m^3", "pressure": "Pa", "pose": "m, rad", "gloss": "1", "id": "1",
         "alpha": "1", "temperature": "1"}
"""The ``units`` attribute of the datasets motes writes (SI; in 2-D, masses are per unit
depth, kg/m, and volumes areas). A ``pose`` is a centre in m, then an angle in rad (2-D)
or a unit quaternion (3-D)."""


def _dataset(group: h5py.Group, name: str, values: NDArray[Any]) -> None:
    # Fletcher-32 checksums: HDF5 checks them on every read, so a flipped byte in a frame
    # is an error, not a silently different array (empty and scalar arrays have none).
    values = np.asarray(values)
    sealed = values.ndim >= 1 and values.size > 0
    dataset = group.create_dataset(name, data=values, fletcher32=sealed,
                                   chunks=values.shape if sealed else None)
    if name in UNITS:
        dataset.attrs["units"] = UNITS[name]


def pack_run(out: Path, target: Path) -> Path:
    """Write ``target``: run.h5 with every frame copied in, standing alone (no frames/).

    Written under a temporary name, then renamed; readers open it as they open run.h5
    (:func:`read_frame` of its folder reads it when it is named run.h5).
    """
    out, target = Path(out), Path(target)
    with h5py.File(out / "run.h5", "r") as source, atomic_path(target) as temporary, \
            h5py.File(temporary, "w") as packed:
        for key, value in source.attrs.items():
            packed.attrs[key] = value
        frames = packed.create_group("frames")
        for index in range(int(source.attrs["frame_count"])):
            source.copy(_frame_group(source, out, index), frames, name=frame_name(index))
    return target


def open_run(out: Path, attempts: int = 40) -> h5py.File:
    """``OUT/run.h5`` opened for reading. A run being written holds its file's lock for a
    moment at each frame (HDF5's lock refuses readers then, errno 11): the open is tried
    again every 50 ms, up to ``attempts`` times, so a viewer can follow a live run."""
    for attempt in range(attempts):
        try:
            return h5py.File(Path(out) / "run.h5", "r")
        except OSError as error:
            if "unable to lock file" not in str(error) or attempt == attempts - 1:
                raise
            time.sleep(0.05)
    raise AssertionError("unreachable")


def run_info(out: Path) -> dict[str, Any]:
    """Root attributes of ``OUT/run.h5`` (raises FileNotFoundError/OSError if unreadable)."""
    with open_run(out) as file:
        return {key: (value.item() if isinstance(value, np.generic) else value)
                for key, value in file.attrs.items()}


def _frame_group(file: h5py.File, out: Path, index: int) -> h5py.Group:
    """Frame ``index`` of an open run.h5: its linked file's group (or a packed copy's own
    group), with an error naming the file when the link leads nowhere."""
    frames = file["frames"]
    name = frame_name(index)
    if name not in frames:
        raise KeyError(f"{out}: run.h5 has no frame {index} (it lists {len(frames)})")
    try:
        return frames[name]
    except KeyError:
        raise FileNotFoundError(f"{Path(out) / 'frames' / (name + '.h5')}: frame {index}'s "
                                "file is missing (run.h5 was copied without its frames/ "
                                "folder? 'motes pack' writes a copy that stands alone)"
                                ) from None


def read_frame(out: Path, index: int) -> FrameData:
    """Read frame ``index`` of a run."""
    with open_run(out) as file:
        group = _frame_group(file, Path(out), index)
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
    with open_run(out) as file:
        frame = _frame_group(file, Path(out), index)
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
