"""Parameter sweeps and ensembles of ordinary motes runs, executed on Dask."""

from motes.sweeps.plan import RunSpec, parse_axis, plan_runs
from motes.sweeps.run import SweepError, sweep

__all__ = ["RunSpec", "SweepError", "parse_axis", "plan_runs", "sweep"]
