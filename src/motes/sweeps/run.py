"""Run a sweep on Dask: an embedded LocalCluster, or any cluster a scheduler address names."""

from __future__ import annotations

import json
import os
import shutil
from collections.abc import Callable, Mapping, Sequence
from contextlib import ExitStack
from pathlib import Path
from typing import Any

from motes.scene.load import load_scene, parse_scene
from motes.sweeps.plan import RunSpec, Value, parse_axis, plan_runs
from motes.sweeps.sheet import contact_sheet, plot_sweep
from motes.sweeps.table import failed_record, write_table
from motes.sweeps.task import read_result, run_task

__all__ = ["SweepError", "sweep", "worker_environment"]

PLAN_FILE = "sweep_plan.json"
Progress = Callable[[dict[str, Any], int, int], None]
"""Called with each run's record, the number of runs recorded so far and the total."""


class SweepError(ValueError):
    """The sweep cannot start: a bad parameter, or OUT holds a different sweep."""


def _axes(params: Mapping[str, Sequence[Value] | str]) -> list[tuple[str, list[Value]]]:
    axes = []
    for key, values in params.items():
        if isinstance(values, str):
            axes.append(parse_axis(f"{key}={values}"))
        else:
            axes.append((key, list(values)))
    return axes


def _check_plan(out: Path, specs: list[RunSpec], scene_text: str) -> None:
    """Refuse to mix two different sweeps in one OUT; remember this one's plan."""
    plan = {"scene": scene_text, "runs": [s.run_id for s in specs]}
    path = out / PLAN_FILE
    if path.is_file():
        try:
            previous = json.loads(path.read_text())
        except json.JSONDecodeError:
            previous = None
        if previous is not None and previous != plan:
            raise SweepError(f"{out} holds a different sweep ({PLAN_FILE} differs); use "
                             "another -o or remove it")
    path.write_text(json.dumps(plan, indent=1))


def sweep(scene: str | Path, params: Mapping[str, Sequence[Value] | str], *,
          out: str | Path, seeds: int = 1, zipped: bool = False,
          overrides: Sequence[str] = (), client: Any = None, scheduler: str | None = None,
          workers: int | None = None, retries: int = 2, plot: str | None = None,
          still_width: int = 320, progress: Progress | None = None) -> list[dict[str, Any]]:
    """Run every combination of ``params`` × ``seeds`` as Dask tasks; return one record each.

    Parameters
    ----------
    scene : str or Path
        Scene file or built-in name.
    params : mapping
        Key path → list of values, or a ``"start:stop:count"`` string.
    out : path
        Sweep folder: ``OUT/<run_id>/`` per run, ``OUT/sweep.csv`` (and ``.json``),
        ``OUT/contact_sheet.png``. Runs already finished there are skipped.
    seeds : int
        Seeds per combination: the scene's seed, +1, +2, …
    zipped : bool
        Pair the parameter lists instead of taking their product.
    overrides : sequence of str
        ``key=value`` settings applied to every run.
    client : distributed.Client, optional
        Use this client; else ``scheduler`` (an address such as ``tcp://host:8786``); else an
        embedded ``LocalCluster`` with ``workers`` single-threaded worker processes.
    retries : int
        Times a failing run is retried before it is recorded as failed.
    plot : str, optional
        ``"X:Y"``: draw diagnostic Y (time-averaged) against parameter X.

    Returns
    -------
    list of dict
        The rows of sweep.csv, in sweep order (no pandas needed; ``pandas.DataFrame(rows)``
        makes a frame).
    """
    loaded = load_scene(scene, tuple(overrides))
    scene_text, origin = loaded.resolved_toml(), loaded.origin
    specs = plan_runs(_axes(params), zipped=zipped, seeds=seeds, base_seed=loaded.scene.seed)
    for spec in specs:  # every run must validate before any starts
        parse_scene(scene_text, f"{origin} [run {spec.run_id}]", spec.overrides)
    if plot is not None:  # checked now, not after every run
        x, sep, y = plot.partition(":")
        swept = list(specs[0].values) if specs else []
        if not sep or not y:
            raise SweepError(f"--plot {plot!r}: expected X:Y")
        if x not in swept:
            raise SweepError(f"--plot {plot!r}: X must be a swept parameter "
                             f"({', '.join(swept)})")
    if client is None and scheduler is not None:
        _reach(scheduler)  # before anything is written into the sweep folder
    root = Path(out)
    root.mkdir(parents=True, exist_ok=True)
    _check_plan(root, specs, scene_text)
    records: dict[int, dict[str, Any]] = {}
    for spec in specs:
        done = read_result(root / spec.run_id)
        if done is not None:
            records[spec.index] = done
    pending = [spec for spec in specs if spec.index not in records]
    # Folders of runs that were cut off (a killed worker, an interrupted sweep) are left over
    # in .partial; they never count as finished, and are cleared before running again.
    shutil.rmtree(root / ".partial", ignore_errors=True)
    table = root / "sweep.csv"
    write_table(table, specs, records)
    if pending:
        _run_pending(pending, records, specs, scene_text, origin, root, client, scheduler,
                     workers, retries, still_width, progress)
    rows = [records[i] for i in sorted(records)]
    keys = list(specs[0].values) if specs else []
    contact_sheet(root, rows, keys)
    if plot is not None:
        x, _, y = plot.partition(":")
        plot_sweep(root, rows, x, y)
    return rows


def _reach(scheduler: str) -> None:
    """Connect to a Dask scheduler once, or say it cannot be reached."""
    from distributed import Client

    try:
        Client(scheduler, timeout="10s").close()
    except (OSError, TimeoutError, ValueError) as error:
        raise SweepError(f"cannot reach the Dask scheduler at {scheduler}: "
                         f"{' '.join(str(error).split())}") from None


def worker_environment() -> dict[str, Any]:
    """Dask config for embedded workers: without distributed's ``MALLOC_TRIM_THRESHOLD_``.

    Distributed starts worker processes with ``MALLOC_TRIM_THRESHOLD_=65536`` so that they
    hand memory back to the OS; for motes, which allocates and frees neighbour lists of
    megabytes every step, that turns each allocation into fresh page faults and made runs
    about 40 % slower (measured: 10.6 s in a worker against 7.5 s without the setting).
    """
    import dask

    environ = dict(dask.config.get("distributed.nanny.pre-spawn-environ", default={}))
    environ.pop("MALLOC_TRIM_THRESHOLD_", None)
    return {"distributed.nanny.pre-spawn-environ": environ}


def _run_pending(pending: list[RunSpec], records: dict[int, dict[str, Any]],
                 specs: list[RunSpec], scene_text: str, origin: str, root: Path, client: Any,
                 scheduler: str | None, workers: int | None, retries: int, still_width: int,
                 progress: Progress | None) -> None:
    import dask
    from distributed import Client, LocalCluster, as_completed

    with ExitStack() as stack:
        # Parallelism comes from the workers: one Numba thread per run unless a worker has
        # cores to spare (an embedded cluster with fewer runs than cores). More threads per
        # run than cores per task slot oversubscribe the machine and slow every run down.
        threads = 1
        if client is None and scheduler is not None:
            client = stack.enter_context(Client(scheduler, timeout="20s"))
        elif client is None:
            cores = os.cpu_count() or 1
            count = workers or min(cores, len(pending))
            stack.enter_context(dask.config.set(worker_environment()))
            cluster = stack.enter_context(LocalCluster(
                n_workers=count, threads_per_worker=1, processes=True,
                dashboard_address=None, silence_logs=40))
            client = stack.enter_context(Client(cluster))
            threads = max(1, cores // count)
        futures = {
            client.submit(run_task, scene_text, origin, spec, str(root), threads, still_width,
                          key=f"motes-run-{spec.run_id}", retries=retries, pure=False): spec
            for spec in pending}
        try:
            for future in as_completed(futures):
                spec = futures[future]
                try:
                    record = future.result()
                except Exception as error:
                    record = failed_record(spec, error, attempts=retries + 1)
                records[spec.index] = record
                write_table(root / "sweep.csv", specs, records)
                if progress is not None:
                    progress(record, len(records), len(specs))
        finally:
            for future in futures:
                future.cancel()
