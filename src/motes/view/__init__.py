"""``motes view``: a browser viewer for runs, served from this machine."""

from motes.view.server import ViewerServer, serve

__all__ = ["ViewerServer", "serve"]
