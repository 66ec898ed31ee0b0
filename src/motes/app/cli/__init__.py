"""The ``motes`` command line.

Each command imports what it needs inside its body, so ``motes --help`` stays fast.
User mistakes end with one line on stderr and exit code 2, never a traceback.
"""

from __future__ import annotations

import sys

import typer

from motes.app.cli import lab, runs, scenes  # noqa: F401  (register the commands)
from motes.app.cli.app import app
from motes.app.cli.common import fail

__all__ = ["app", "fail", "main"]


def main() -> None:
    """Entry point of the ``motes`` script."""
    try:
        app()
    except KeyboardInterrupt:
        typer.echo("motes: interrupted", err=True)
        sys.exit(130)
