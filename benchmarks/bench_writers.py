"""Cost of the output writers per frame, early and late in a long run (issue 22).

A run writes, per frame, the frame's own file, its link in ``run.h5`` and a row of
``diagnostics.csv``. Both used to be rewritten whole every frame (the cost grew with the
frame count: 800 frames of a 20-particle run spent a third of 42 s in the writers); they
are now written whole only when a run starts or resumes, and appended per frame. This
writes 10,000 frames of 20 particles with the run's own writers
(:class:`motes.io.runfile.RunFileWriter`, :class:`motes.io.diagnostics.DiagnosticsWriter`)
and reports the mean wall time per frame over frames 10–110, 1,000–1,100 and
9,900–10,000, and the ratio of the last window to the first (flat: close to 1). Usage::

    python benchmarks/bench_writers.py [--frames 10000] [--out /tmp/bench-writers]
"""

from __future__ import annotations

import argparse
import shutil
import time
from pathlib import Path

import numpy as np

from motes.io.diagnostics import DiagnosticsWriter
from motes.io.runfile import RunFileWriter


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=10_000)
    parser.add_argument("--out", type=Path, default=Path("/tmp/bench-writers"))
    args = parser.parse_args()
    shutil.rmtree(args.out, ignore_errors=True)
    args.out.mkdir(parents=True)
    rng = np.random.default_rng(0)
    arrays = {"position": rng.random((20, 3)), "velocity": rng.random((20, 3)),
              "id": np.arange(20), "mass": np.ones(20), "radius": np.full(20, 0.01)}
    writer = RunFileWriter(args.out, {"scene": "x" * 2000, "dim": 3, "fps": 30.0})
    diagnostics = DiagnosticsWriter(args.out / "diagnostics.csv")
    seconds = np.empty(args.frames)
    for frame in range(args.frames):
        start = time.perf_counter()
        writer.write_arrays(frame, frame / 30.0, frame * 10, arrays)
        diagnostics.add({"frame": frame, "time": frame / 30.0, "kinetic": float(frame)})
        seconds[frame] = time.perf_counter() - start
    windows = [(10, 110), (1000, 1100), (args.frames - 100, args.frames)]
    means = [1e3 * seconds[a:b].mean() for a, b in windows if b <= args.frames]
    print("| frames | ms per frame |")
    print("|---|---|")
    for (a, b), mean in zip(windows, means, strict=False):
        print(f"| {a:,}–{b:,} | {mean:.2f} |")
    print(f"\nlast / first window: {means[-1] / means[0]:.2f}")


if __name__ == "__main__":
    main()
