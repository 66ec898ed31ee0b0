"""``OUT/checkpoint.h5``: everything needed to continue a run bit for bit."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from motes.io.atomic import atomic_path
from motes.world import World

__all__ = ["FORMAT", "read_checkpoint", "write_checkpoint"]

FORMAT = 2
"""Version of the checkpoint layout (2: one ``world`` tree of every model's state)."""


def _write_tree(group: h5py.Group, data: dict[str, Any]) -> None:
    """Arrays as datasets, scalars and None as JSON attributes, dicts as subgroups."""
    for key, value in data.items():
        if isinstance(value, dict):
            _write_tree(group.create_group(key), value)
        elif isinstance(value, np.ndarray):
            group.create_dataset(key, data=value)
        else:
            group.attrs[key] = json.dumps(value)


def _read_tree(group: h5py.Group) -> dict[str, Any]:
    data: dict[str, Any] = {key: json.loads(value) for key, value in group.attrs.items()}
    for key, item in group.items():
        data[key] = _read_tree(item) if isinstance(item, h5py.Group) else np.asarray(item)
    return data


def write_checkpoint(path: Path, world: World, scene_text: str) -> None:
    """Write the world's state at a frame boundary (:meth:`World.state_dict`), atomically."""
    with atomic_path(Path(path)) as temporary, h5py.File(temporary, "w") as file:
        file.attrs["scene"] = scene_text
        file.attrs["format"] = FORMAT
        _write_tree(file.create_group("world"), world.state_dict())


def read_checkpoint(path: Path) -> dict[str, Any]:
    """``{"scene": text, "world": state}`` (``state`` for :meth:`World.load_state_dict`)."""
    with h5py.File(Path(path), "r") as file:
        found = int(file.attrs.get("format", 0))
        if found != FORMAT:
            raise ValueError(f"{path}: checkpoint format {found}, this motes reads format "
                             f"{FORMAT} (written by motes before the world of models); rerun "
                             f"the scene")
        return {"scene": str(file.attrs["scene"]), "world": _read_tree(file["world"])}
