"""Output of runs: the run file, checkpoints, diagnostics and exporters."""
