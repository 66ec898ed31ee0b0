"""Pictures of a sweep: a contact sheet of last frames and a Y-against-X plot over seeds."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["contact_sheet", "plot_sweep"]


def contact_sheet(out: Path, records: list[dict[str, Any]], keys: list[str]) -> Path | None:
    """A grid of each finished run's last frame, titled by its parameters and seed."""
    import imageio.v3 as iio
    from matplotlib.figure import Figure  # not pyplot: its backend is global

    stills = [(r, out / r["run_id"] / "last.png") for r in records if r.get("status") == "ok"]
    stills = [(r, p) for r, p in stills if p.is_file()]
    if not stills:
        return None
    columns = math.ceil(math.sqrt(len(stills)))
    rows = math.ceil(len(stills) / columns)
    first = iio.imread(stills[0][1])
    aspect = first.shape[0] / first.shape[1]
    fig = Figure(figsize=(2.6 * columns, 2.6 * aspect * rows + 0.4), dpi=110)
    axes = fig.subplots(rows, columns, squeeze=False)
    for ax in axes.ravel():
        ax.axis("off")
    for ax, (record, path) in zip(axes.ravel(), stills, strict=False):
        ax.imshow(iio.imread(path))
        label = ", ".join(f"{k}={_short(record.get(k))}" for k in keys)
        ax.set_title(f"{label}{', ' if label else ''}seed={record['seed']}", fontsize=7)
    fig.tight_layout()
    path = out / "contact_sheet.png"
    fig.savefig(path)
    return path


def _short(value: Any) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def plot_sweep(out: Path, records: list[dict[str, Any]], x: str, y: str) -> Path:
    """Y (time-averaged) against parameter X: the mean over seeds and a ±1 std band.

    ``y`` names a diagnostic (its ``mean_`` column is used) or a full column name.
    """
    from matplotlib.figure import Figure  # not pyplot: its backend is global

    ok = [r for r in records if r.get("status") == "ok"]
    if not ok:
        raise ValueError("no finished runs to plot")
    if x not in ok[0]:
        raise ValueError(f"--plot {x}:{y}: {x!r} is not a swept parameter")
    column = y if y in ok[0] else f"mean_{y}"
    if column not in ok[0]:
        names = sorted(k[5:] for k in ok[0] if k.startswith("mean_"))
        raise ValueError(f"--plot {x}:{y}: no diagnostic {y!r}; have {', '.join(names)}")
    groups: dict[float, list[float]] = {}
    for record in ok:
        groups.setdefault(float(record[x]), []).append(float(record[column]))
    xs = np.array(sorted(groups))
    mean = np.array([np.mean(groups[v]) for v in xs])
    spread = np.array([np.std(groups[v]) for v in xs])
    fig = Figure(figsize=(5, 3.4), dpi=120)
    ax = fig.subplots()
    ax.fill_between(xs, mean - spread, mean + spread, alpha=0.3, label="±1 std over seeds")
    ax.plot(xs, mean, "o-", label=f"mean of {max(len(v) for v in groups.values())} seeds")
    ax.set_xlabel(x)
    ax.set_ylabel(f"{y} (time average)" if column.startswith("mean_") else y)
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    path = out / f"sweep_{_file_part(x)}_{_file_part(y)}.png"
    fig.savefig(path)
    return path


def _file_part(text: str) -> str:
    return "".join(c if c.isalnum() or c in "._-" else "-" for c in text)
