"""The ``flock`` scene kind."""
