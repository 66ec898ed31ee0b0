"""``OUT/checkpoint.h5``: everything needed to continue a run bit for bit."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from motes.io.atomic import atomic_path
from motes.simulation import Simulation

__all__ = ["read_checkpoint", "write_checkpoint"]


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


def write_checkpoint(path: Path, simulation: Simulation, scene_text: str,
                     rng_states: dict[str, Any] | None = None) -> None:
    """Write the simulation's state at a frame boundary, atomically."""
    with atomic_path(Path(path)) as temporary, h5py.File(temporary, "w") as file:
        file.attrs["scene"] = scene_text
        file.attrs["format"] = 1
        particles = simulation.system.particles.snapshot()
        group = file.create_group("particles")
        for key, value in particles.items():
            group.create_dataset(key, data=value)
        _write_tree(file.create_group("simulation"), simulation.get_state())
        file.attrs["rng"] = json.dumps(rng_states or {})


def read_checkpoint(path: Path) -> dict[str, Any]:
    """``{"scene": text, "particles": {...}, "simulation": {...}, "rng": {...}}``."""
    with h5py.File(Path(path), "r") as file:
        particles = {}
        for key, item in file["particles"].items():
            if isinstance(item, h5py.Group):
                for sub, dataset in item.items():
                    particles[f"{key}/{sub}"] = np.asarray(dataset)
            else:
                particles[key] = np.asarray(item)
        return {
            "scene": str(file.attrs["scene"]),
            "particles": particles,
            "simulation": _read_tree(file["simulation"]),
            "rng": json.loads(str(file.attrs["rng"])),
        }
