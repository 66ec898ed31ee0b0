"""``python -m motes`` runs the command line."""

from motes.app.cli import main

main()
