"""The ``fluid`` scene kind."""
