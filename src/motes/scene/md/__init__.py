"""The ``md`` scene kind."""
