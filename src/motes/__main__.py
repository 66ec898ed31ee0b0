"""``python -m motes`` runs the command line."""

from motes.cli import main

main()
