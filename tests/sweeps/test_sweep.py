"""Sweeps on Dask: equal to serial runs, failures recorded, interrupts and dead workers survived."""

from __future__ import annotations

import csv
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

pytest.importorskip("distributed")

from motes.app.runner import run_scene
from motes.scene.load import load_scene
from motes.sweeps import plan_runs, sweep
from motes.sweeps.run import SweepError

SMALL = ("count=80", "steps=40", "output_every=5")
"""A Vicsek run of about 0.2 s."""


def _positions(folder: Path) -> list[np.ndarray]:
    with h5py.File(folder / "run.h5", "r") as file:
        frames = file["frames"]
        return [np.asarray(frames[name]["position"]) for name in sorted(frames)]


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as file:
        return list(csv.DictReader(file))


@pytest.mark.slow
def test_twelve_runs_on_two_workers_equal_serial_runs_bit_for_bit(tmp_path):
    from distributed import Client, LocalCluster

    params = {"noise": [0.0, 1.0, 2.0, 4.0]}
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        rows = sweep("vicsek", params, out=tmp_path / "dask", seeds=3, overrides=SMALL,
                     client=client)
    assert len(rows) == 12 and all(r["status"] == "ok" for r in rows)
    base_seed = load_scene("vicsek", SMALL).scene.seed
    for spec in plan_runs([("noise", params["noise"])], seeds=3, base_seed=base_seed):
        serial = tmp_path / "serial" / spec.run_id
        run_scene(load_scene("vicsek", (*SMALL, *spec.overrides)), serial)
        parallel = _positions(tmp_path / "dask" / spec.run_id)
        expected = _positions(serial)
        assert len(parallel) == len(expected) == 9
        for a, b in zip(parallel, expected, strict=True):
            np.testing.assert_array_equal(a, b)
    table = _rows(tmp_path / "dask" / "sweep.csv")
    assert [r["run_id"] for r in table] == [r["run_id"] for r in rows]
    assert {"final_polarization", "mean_polarization", "wall_s", "seed"} <= set(table[0])
    assert (tmp_path / "dask" / "contact_sheet.png").is_file()


def test_a_failing_run_is_recorded_with_its_error_and_the_rest_finish(tmp_path):
    # Three fcc cells make a periodic box shorter than twice the LJ cutoff plus skin: the
    # scene validates, and the run fails when the neighbour search first runs.
    rows = sweep("lj-melt", {"lattice.cells": [4, 3]}, out=tmp_path, retries=1,
                 overrides=("steps=4", "thermo_every=2"), workers=1,
                 plot="lattice.cells:etotal")
    status = {r["lattice.cells"]: r for r in rows}
    assert status[4]["status"] == "ok"
    failed = status[3]
    assert failed["status"] == "failed" and failed["attempts"] == 2
    assert "twice the search radius" in failed["error"] and "\n" not in failed["error"]
    assert not (tmp_path / failed["run_id"]).exists()  # nothing half-written
    assert (tmp_path / "sweep_lattice.cells_etotal.png").is_file()


def test_bad_parameters_fail_before_anything_runs(tmp_path):
    from motes.scene.load import SceneError

    with pytest.raises(SceneError, match="noise"):
        sweep("vicsek", {"noise": [1.0, -1.0]}, out=tmp_path)
    assert not list(tmp_path.iterdir())
    sweep("vicsek", {"noise": [1.0]}, out=tmp_path, overrides=SMALL, workers=1)
    with pytest.raises(SweepError, match="different sweep"):
        sweep("vicsek", {"noise": [2.0]}, out=tmp_path, overrides=SMALL, workers=1)


def _motes(*args: str) -> list[str]:
    return [sys.executable, "-m", "motes", *args]


def _finished(out: Path) -> list[Path]:
    return sorted(p for p in out.glob("r*") if (p / "result.json").is_file())


@pytest.mark.slow
def test_interrupt_and_rerun_skips_finished_runs(tmp_path):
    out = tmp_path / "sweep"
    command = _motes("sweep", "vicsek", "--param", "noise=0:3:6", "--workers", "1",
                     "--set", "count=2000", "--set", "steps=300", "-o", str(out))
    # A shell's background job starts with SIGINT ignored, and a child inherits that
    # (Python then installs no KeyboardInterrupt handler): give the sweep the default.
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 120
    while len(_finished(out)) < 2 and time.monotonic() < deadline:
        time.sleep(0.2)
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130, err
    assert "run the same command again" in err and "Traceback" not in err
    first = {p.name: (p / "result.json").stat().st_mtime_ns for p in _finished(out)}
    assert 2 <= len(first) < 6
    again = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert again.returncode == 0, again.stderr
    finished = _finished(out)
    assert len(finished) == 6
    for name, stamp in first.items():  # finished runs were skipped, not redone
        assert (out / name / "result.json").stat().st_mtime_ns == stamp
    assert len(_rows(out / "sweep.csv")) == 6


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


@pytest.mark.slow
def test_real_scheduler_survives_a_killed_worker(tmp_path):
    """``dask scheduler`` + two ``dask worker`` processes; one is SIGKILLed mid-sweep."""
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = {**os.environ, "NUMBA_NUM_THREADS": "1"}
    dask = [sys.executable, "-m", "distributed.cli.dask_scheduler"]
    scheduler = subprocess.Popen([*dask, "--host", "127.0.0.1", "--port", str(port),
                                  "--no-dashboard"], stdout=subprocess.DEVNULL,
                                 stderr=subprocess.DEVNULL, env=env)
    worker_cli = [sys.executable, "-m", "distributed.cli.dask_worker", address, "--nthreads",
                  "1", "--no-nanny", "--no-dashboard"]
    workers = [subprocess.Popen(worker_cli, stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL, env=env) for _ in range(2)]
    out = tmp_path / "sweep"
    try:
        sweep_process = subprocess.Popen(
            _motes("sweep", "vicsek", "--param", "noise=0:4:5", "--seeds", "2",
                   "--scheduler", address, "--set", "count=1500", "--set", "steps=300",
                   "-o", str(out)),
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
        deadline = time.monotonic() + 120
        while len(_finished(out)) < 2 and time.monotonic() < deadline:
            time.sleep(0.1)
        assert sweep_process.poll() is None, "the sweep ended before a worker could be killed"
        workers[0].send_signal(signal.SIGKILL)
        workers[0].wait(timeout=30)
        _, err = sweep_process.communicate(timeout=300)
        assert sweep_process.returncode == 0, err
    finally:
        for process in [*workers, scheduler]:
            if process.poll() is None:
                process.kill()
                process.wait(timeout=30)
    rows = _rows(out / "sweep.csv")
    assert len(rows) == 10 and len({r["run_id"] for r in rows}) == 10
    assert all(r["status"] == "ok" for r in rows)
    assert len([p for p in out.iterdir() if p.name.startswith("r")]) == 10
    for row in rows:
        positions = _positions(out / row["run_id"])
        assert len(positions) == 61 and all(np.all(np.isfinite(p)) for p in positions)


@pytest.mark.parametrize("kwargs, message", [
    ({"plot": "bad"}, "expected X:Y"),
    ({"plot": "count:polarization"}, "X must be a swept parameter"),
    pytest.param({"scheduler": "tcp://127.0.0.1:1"}, "cannot reach the Dask scheduler",
                 marks=pytest.mark.slow),  # 10 s of connection timeouts (CI time)
])
def test_a_sweep_that_cannot_run_is_refused_before_it_writes_anything(kwargs, message,
                                                                       tmp_path):
    from motes.sweeps.run import SweepError, sweep

    out = tmp_path / "sweep"
    with pytest.raises(SweepError, match=message):
        sweep("vicsek", {"noise": [1.0, 2.0]}, out=out, overrides=SMALL, **kwargs)
    assert not out.exists()


def test_a_sweep_plan_too_big_to_run_is_refused_before_it_is_built():
    import tracemalloc

    from motes.sweeps.plan import MAX_RUNS, parse_axis, plan_runs

    axes = [parse_axis("noise=0:1:10000"), parse_axis("count=1:1000:10000")]
    tracemalloc.start()
    with pytest.raises(ValueError, match="100,000,000 runs"):
        plan_runs(axes)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 10 * 2**20  # refused from the counts, not after building 10⁸ specs
    with pytest.raises(ValueError, match="count must be between"):
        parse_axis(f"noise=0:1:{MAX_RUNS + 1}")
    assert len(plan_runs([parse_axis("noise=0:1:10")], seeds=3)) == 30
