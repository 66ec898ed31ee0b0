"""The command line and what drives a scene into a run folder."""
