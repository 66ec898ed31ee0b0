"""The ``motes`` command line.

Each command imports what it needs inside its body, so ``motes --help`` stays fast.
User mistakes end with one line on stderr and exit code 2, never a traceback.
"""

from __future__ import annotations

import sys
import warnings

import typer

from motes.app.cli import blender, lab, runs, scenes, surface, validation  # noqa: F401  (register)
from motes.app.cli.app import app
from motes.app.cli.common import fail

__all__ = ["app", "fail", "main"]


def main() -> None:
    """Entry point of the ``motes`` script.

    Command-line mistakes (an unknown option, a missing argument) end with one line, as
    scene mistakes do, not a framed box: ``motes: error: … (see motes CMD --help)``.
    """
    # NumPy's overflow warnings from a state that blew up would come before the one line
    # the run's divergence check prints; the check reports it.
    warnings.simplefilter("ignore", RuntimeWarning)
    try:
        code = app(standalone_mode=False)
    except typer.TyperException as error:  # typer's usage errors (its own click's)
        if type(error).__name__ == "NoArgsIsHelpError":  # bare `motes`: the help is shown
            sys.exit(0)
        context = getattr(error, "ctx", None)
        message = " ".join(str(getattr(error, "format_message", error.__str__)()).split())
        hint = f" (see {context.command_path} --help)" if context is not None else ""
        typer.echo(f"motes: error: {message}{hint}", err=True)
        sys.exit(int(getattr(error, "exit_code", 2)))
    except (KeyboardInterrupt, typer.Abort):
        typer.echo("motes: interrupted", err=True)
        sys.exit(130)
    sys.exit(code if isinstance(code, int) else 0)
