"""``OUT/checkpoint.h5``: everything needed to continue a run bit for bit."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from motes.io.atomic import atomic_path
from motes.world import World

__all__ = ["FORMAT", "USER_BLOCK", "file_digest", "read_checkpoint", "write_checkpoint"]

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


USER_BLOCK = 512
"""Bytes reserved at the start of the file (an HDF5 user block, which HDF5 never touches)
for the SHA-256 of the rest: a flipped byte anywhere is found before the state is used."""

_TAG = b"motes-sha256:"


def file_digest(path: Path) -> str:
    """SHA-256 (hex) of a file's content: what a checkpoint records of each input file."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def write_checkpoint(path: Path, world: World, scene_text: str,
                     inputs: dict[str, str] | None = None) -> None:
    """Write the world's state at a frame boundary (:meth:`World.state_dict`), atomically,
    sealed with the SHA-256 of its content, and the digests of the run's input files
    (``inputs``: path → :func:`file_digest`)."""
    with atomic_path(Path(path)) as temporary:
        with h5py.File(temporary, "w", userblock_size=USER_BLOCK) as file:
            file.attrs["scene"] = scene_text
            file.attrs["format"] = FORMAT
            file.attrs["inputs"] = json.dumps(inputs or {})
            _write_tree(file.create_group("world"), world.state_dict())
        with temporary.open("r+b") as raw:
            raw.seek(USER_BLOCK)
            digest = hashlib.sha256(raw.read()).hexdigest().encode()
            raw.seek(0)
            raw.write(_TAG + digest)


def _check_seal(path: Path) -> None:
    with Path(path).open("rb") as raw:
        block = raw.read(USER_BLOCK)
        rest = raw.read()
    if not block.startswith(_TAG):
        raise ValueError(f"{path}: not a sealed motes checkpoint (written by an older motes, "
                         "or damaged); rerun the scene")
    stored = block[len(_TAG):len(_TAG) + 64].decode(errors="replace")
    if stored != hashlib.sha256(rest).hexdigest():
        raise ValueError(f"{path}: damaged (its content does not match the checksum it was "
                         "written with); resume from it would not be bit for bit — rerun "
                         "the scene")


def read_checkpoint(path: Path) -> dict[str, Any]:
    """``{"scene": text, "world": state, "inputs": {path: digest}}`` (``state`` for
    :meth:`World.load_state_dict`), after checking the file's seal."""
    _check_seal(Path(path))
    with h5py.File(Path(path), "r") as file:
        found = int(file.attrs.get("format", 0))
        if found != FORMAT:
            raise ValueError(f"{path}: checkpoint format {found}, this motes reads format "
                             f"{FORMAT} (written by motes before the world of models); rerun "
                             f"the scene")
        return {"scene": str(file.attrs["scene"]), "world": _read_tree(file["world"]),
                "inputs": json.loads(file.attrs.get("inputs", "{}"))}
