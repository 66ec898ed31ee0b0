"""The ``motes`` Typer application and its ``lab`` group (commands register on import)."""

from __future__ import annotations

import typer

app = typer.Typer(
    help="motes: physically-based particle animation.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
lab_app = typer.Typer(help="The lab: integrator studies, the dam break and the validation suite.",
                      no_args_is_help=True)
app.add_typer(lab_app, name="lab")
