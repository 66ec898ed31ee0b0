"""The viewer's HTTP server: the page, and the run's data in compact binary form.

Only a fixed set of routes exists — the page's own files and ``/api/...`` — so no request
can name a file of its own choosing (no path traversal is possible by construction).
Frames are read lazily from ``run.h5`` per request (float32 positions and one chosen field),
and the frame count is re-read each time, so a run that is still being written can be
followed live.
"""

from __future__ import annotations

import csv
import ipaddress
import json
import math
import re
import socket
import struct
import threading
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from importlib import resources
from pathlib import Path
from typing import Any
from urllib.parse import parse_qs, urlsplit

import numpy as np
from numpy.typing import NDArray

from motes.io.runfile import read_arrays, read_frame, run_info
from motes.render.meshes import vertex_normals
from motes.scene.scenery import FluidSurface, fluid_surface

__all__ = ["MAX_REQUEST", "PARTICLES", "SURFACE", "ViewerServer", "describe_run", "frame_payload",
           "serve", "surface_payload"]

MAX_REQUEST = 2048
"""Longest request target accepted, characters (anything longer is refused with 414)."""

MAX_FIELDS = 4
"""Most query fields a request may carry (the page sends two; more is refused with 400)."""


def _is_address(name: str) -> bool:
    try:
        ipaddress.ip_address(name)
    except ValueError:
        return False
    return True

STATIC = {"/": ("index.html", "text/html; charset=utf-8"),
          "/index.html": ("index.html", "text/html; charset=utf-8"),
          "/viewer.js": ("viewer.js", "text/javascript; charset=utf-8")}
"""The page's files: route → (file in motes/view/static, content type)."""

FRAME_ROUTE = re.compile(r"^/api/frame/(\d{1,9})$")
SURFACE_ROUTE = re.compile(r"^/api/surface/(\d{1,9})$")
FIELD_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]{0,63}$")
DERIVED = ("speed", "heading")


PARTICLES = "particles"
SURFACE = "surface"
"""The fluid's surface, a model of 3-D fluid runs drawn as a mesh (``/api/surface/<i>``)."""
"""The main model: the particles the simulation moves (frame arrays at the group's top)."""


def _scalar_fields(arrays: dict[str, NDArray[Any]], n: int) -> list[str]:
    """Per-sample scalar fields of a model, ``color`` first, then the derived ones."""
    fields = sorted(k for k, v in arrays.items()
                    if v.ndim == 1 and v.shape[0] == n and k not in ("id",))
    derived = [name for name in DERIVED if "velocity" in arrays]
    return [*(["color"] if "color" in arrays else []), *derived, *fields]


def _model_description(arrays: dict[str, NDArray[Any]]) -> dict[str, Any]:
    n = int(arrays["position"].shape[0])
    radius = (float(np.median(arrays["radius"]))
              if "radius" in arrays and arrays["radius"].size else None)
    return {"particles": n, "radius": radius, "fields": _scalar_fields(arrays, n)}


def describe_run(out: Path) -> dict[str, Any]:
    """What the page needs to start: frame count, dimension, fps, bounds, the models with
    their sizes and scalar fields (``fields``/``particles``/``radius`` repeat the main
    model's), and the scene furniture as line segments."""
    info = run_info(out)
    count = int(info.get("frame_count", 0))
    models: dict[str, dict[str, Any]] = {}
    if count:
        frame = read_frame(out, 0)
        models[PARTICLES] = _model_description(frame.arrays)
        for name, arrays in frame.models.items():
            if "position" in arrays and FIELD_NAME.match(name):
                models[name] = _model_description(arrays)
        if fluid_surface(out) is not None and SURFACE not in models:
            models[SURFACE] = {"particles": 0, "radius": None, "fields": [], "mesh": True}
    main = models.get(PARTICLES, {"particles": 0, "radius": None, "fields": []})
    bounds = np.asarray(info.get("bounds", np.zeros((2, 3))), dtype=float).tolist()
    segments = np.asarray(info.get("segments", np.zeros((0, 2, 3))), dtype=float).reshape(-1, 2, 3)
    spheres = np.asarray(info.get("spheres", np.zeros((0, 4))), dtype=float).reshape(-1, 4)
    return {"frames": count, "dim": int(info.get("dim", 3)), "fps": float(info.get("fps", 30)),
            "bounds": bounds, "fields": main["fields"], "particles": main["particles"],
            "radius": main["radius"], "models": list(models) or [PARTICLES],
            "model_info": models, "lines": _prop_lines(segments, spheres).tolist()}


def _prop_lines(segments: np.ndarray, spheres: np.ndarray, sides: int = 48) -> np.ndarray:
    """Scene furniture as line segments (m, 2, 3): box edges, and three great circles per
    collider sphere."""
    lines = [segments]
    angle = np.linspace(0.0, 2.0 * np.pi, sides + 1)
    ring = np.column_stack([np.cos(angle), np.sin(angle), np.zeros_like(angle)])
    for x, y, z, r in spheres:
        for plane in ((0, 1, 2), (0, 2, 1), (2, 0, 1)):
            points = ring[:, plane] * r + np.array([x, y, z])
            lines.append(np.stack([points[:-1], points[1:]], axis=1))
    return np.concatenate(lines) if lines else np.zeros((0, 2, 3))


def frame_payload(out: Path, index: int, field: str, model: str = PARTICLES) -> bytes:
    """Frame ``index`` of ``model`` as bytes: ``uint32 n, uint32 channels, float64 time``,
    then ``n × 3`` float32 positions (z = 0 in 2-D), then ``n × channels`` float32 values
    of ``field`` (3 for ``color``, else 1).

    Only the arrays the field needs are read, and they are written (as float32) straight
    into the reply. Raises KeyError when the frame has no such
    model or the model no such field.
    """
    source = ("velocity",) if field in DERIVED else (field,)
    time, arrays = read_arrays(out, index, ("position", *source),
                               None if model == PARTICLES else model)
    if "position" not in arrays or source[0] not in arrays or field == "id":
        raise KeyError(field)
    position, values = arrays["position"], arrays[source[0]]
    if field == "speed":
        values = np.sqrt(np.einsum("ij,ij->i", values, values))
    elif field == "heading":
        values = np.arctan2(values[:, 1], values[:, 0])
    elif values.ndim != 1 and field != "color":
        raise KeyError(field)
    n = position.shape[0]
    channels = values.shape[1] if values.ndim == 2 else 1
    values = values.reshape(n, channels)  # (0, channels) too: a frame before any inflow
    body = bytearray(16 + 4 * n * (3 + channels))
    struct.pack_into("<IId", body, 0, n, channels, time)
    np.frombuffer(body, np.float32, 3 * n, 16).reshape(n, 3)[:, : position.shape[1]] = position
    np.frombuffer(body, np.float32, channels * n, 16 + 12 * n).reshape(n, channels)[:] = values
    return bytes(body)


def surface_payload(out: Path, index: int, surface: FluidSurface | None = None) -> bytes:
    """Frame ``index``'s fluid surface as bytes: ``uint32 vertices, uint32 triangles,
    float64 time``, then the vertices' float32 positions and unit normals (3 each), then
    the triangles' uint32 corners (3 each). Raises KeyError for a run with no fluid
    surface. The mesh is ``OUT/surface/NNNNNN.ply`` where there is one, else meshed now;
    ``surface`` is the run's :func:`fluid_surface` when the caller has it already."""
    surface = surface if surface is not None else fluid_surface(out)
    if surface is None:
        raise KeyError(SURFACE)
    frame = read_frame(out, index)
    vertices, triangles = surface.mesh(frame)
    normals = vertex_normals(vertices, triangles) if len(triangles) else vertices
    m, k = len(vertices), len(triangles)
    head = struct.pack("<IId", m, k, frame.time)
    return b"".join([head, np.asarray(vertices, "<f4").tobytes(),
                     np.asarray(normals, "<f4").tobytes(),
                     np.asarray(triangles, "<u4").tobytes()])


def read_diagnostics(out: Path) -> dict[str, list[float | None]]:
    """``diagnostics.csv`` as columns of numbers (empty when there is none).

    A cell that is empty, not a number or not finite (a porous wet front is NaN while
    nothing is wet) becomes None — JSON's null — so that every column stays aligned with
    ``time`` and the reply is strict JSON (which has no NaN).
    """
    path = out / "diagnostics.csv"
    if not path.is_file():
        return {}
    with path.open(newline="") as file:
        rows = list(csv.DictReader(file))
    columns: dict[str, list[float | None]] = {}
    for row in rows:
        for key, text in row.items():
            try:
                value: float | None = float(text)
            except (TypeError, ValueError):
                value = None
            columns.setdefault(key, []).append(
                value if value is not None and math.isfinite(value) else None)
    return {key: values for key, values in columns.items()
            if any(value is not None for value in values)}


class _Handler(BaseHTTPRequestHandler):
    server: ViewerServer
    protocol_version = "HTTP/1.1"
    # Headers and body go out as separate writes; with Nagle's algorithm on, a keep-alive
    # connection then waits for the browser's delayed ACK before every frame.
    disable_nagle_algorithm = True

    def log_message(self, format: str, *args: Any) -> None:
        return  # quiet: the terminal shows the address, not every request

    def setup(self) -> None:
        # An idle keep-alive connection is closed after this long (each one holds a
        # thread); a read that times out ends the connection quietly.
        super().setup()
        self.connection.settimeout(self.server.idle_timeout)

    def _host_allowed(self) -> bool:
        """Whether the request's ``Host`` names this server (DNS rebinding: a page from
        another site whose name resolves to 127.0.0.1 must not read the run)."""
        host = (self.headers.get("Host") or "").strip().lower()
        if host.startswith("["):  # [v6 address] and maybe :port
            name, _, rest = host[1:].partition("]")
            port = rest.removeprefix(":")
        elif host.count(":") == 1:
            name, port = host.split(":")
        else:  # no port (the scheme's default), or a bare name
            name, port = host, ""
        if port and str(self.server.server_address[1]) != port:
            return False
        bound = str(self.server.server_address[0])
        if name in ("localhost", "127.0.0.1", "::1", bound):
            return True
        # Bound to every interface (LAN use): an address literal, or this machine's name.
        if bound in ("0.0.0.0", "::"):
            return _is_address(name) or name == socket.gethostname().lower()
        return False

    def _send(self, status: int, body: bytes, content_type: str) -> None:
        self.send_response(status)
        self.send_header("Content-Type", content_type)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-store")
        self.send_header("X-Content-Type-Options", "nosniff")
        self.end_headers()
        self.wfile.write(body)

    def _error(self, status: HTTPStatus, message: str) -> None:
        self._send(status, json.dumps({"error": message}).encode(), "application/json")

    def _refuse_body(self) -> None:
        self._error(HTTPStatus.METHOD_NOT_ALLOWED, "only GET")

    do_POST = do_PUT = do_DELETE = do_PATCH = _refuse_body  # noqa: N815 - http.server's names

    def do_GET(self) -> None:
        if len(self.path) > MAX_REQUEST:
            self._error(HTTPStatus.REQUEST_URI_TOO_LONG, "request too long")
            return
        if not self._host_allowed():
            self._error(HTTPStatus.FORBIDDEN, "unknown Host")
            return
        parts = urlsplit(self.path)
        try:
            query = parse_qs(parts.query, max_num_fields=MAX_FIELDS)
        except ValueError:
            self._error(HTTPStatus.BAD_REQUEST, f"more than {MAX_FIELDS} query fields")
            return
        route, out = parts.path, self.server.out
        try:
            if route in STATIC:
                name, content_type = STATIC[route]
                body = (resources.files("motes.view") / "static" / name).read_bytes()
                self._send(HTTPStatus.OK, body, content_type)
            elif route == "/api/info":
                self._send(HTTPStatus.OK, json.dumps(self.server.describe()).encode(),
                           "application/json")
            elif route == "/api/diagnostics":
                body = json.dumps(read_diagnostics(out), allow_nan=False).encode()
                self._send(HTTPStatus.OK, body, "application/json")
            elif (match := FRAME_ROUTE.match(route)) is not None:
                self._frame(int(match.group(1)), query)
            elif (match := SURFACE_ROUTE.match(route)) is not None:
                self._surface(int(match.group(1)))
            else:
                self._error(HTTPStatus.NOT_FOUND, "no such page")
        except (OSError, KeyError, ValueError) as error:
            self._error(HTTPStatus.INTERNAL_SERVER_ERROR, f"cannot read the run: {error}")

    def _frame(self, index: int, query: dict[str, list[str]]) -> None:
        field = query.get("field", ["color"])[0]
        model = query.get("model", [PARTICLES])[0]
        if not FIELD_NAME.match(field) or not FIELD_NAME.match(model):
            self._error(HTTPStatus.BAD_REQUEST, "malformed field or model name")
            return
        count = int(run_info(self.server.out).get("frame_count", 0))
        if index >= count:
            self._error(HTTPStatus.NOT_FOUND, f"frame {index} does not exist ({count} frames)")
            return
        try:
            body = frame_payload(self.server.out, index, field, model)
        except KeyError:
            self._error(HTTPStatus.NOT_FOUND, f"no field {field!r} of model {model!r}")
            return
        self._send(HTTPStatus.OK, body, "application/octet-stream")


    def _surface(self, index: int) -> None:
        count = int(run_info(self.server.out).get("frame_count", 0))
        if index >= count:
            self._error(HTTPStatus.NOT_FOUND, f"frame {index} does not exist ({count} frames)")
            return
        try:
            body = surface_payload(self.server.out, index, self.server.fluid_surface())
        except KeyError:
            self._error(HTTPStatus.NOT_FOUND, "this run has no fluid surface")
            return
        self._send(HTTPStatus.OK, body, "application/octet-stream")


class ViewerServer(ThreadingHTTPServer):
    """Serves one run folder. ``daemon_threads`` so Ctrl-C ends it promptly."""

    daemon_threads = True

    def __init__(self, out: Path, host: str = "127.0.0.1", port: int = 0, *,
                 idle_timeout: float = 30.0) -> None:
        self.out = Path(out)
        self.idle_timeout = idle_timeout
        self._description: dict[str, Any] | None = None
        self._surface: tuple[FluidSurface | None] | None = None
        self._lock = threading.Lock()
        super().__init__((host, port), _Handler)

    def describe(self) -> dict[str, Any]:
        """:func:`describe_run`, with only the frame count re-read after the first frame.

        The page polls this to follow a live run; the fields, sizes and props do not change
        as frames are added, so frame 0 is read once, not on every poll.
        """
        with self._lock:
            if self._description is None or not self._description["frames"]:
                self._description = describe_run(self.out)
                return dict(self._description)
            frames = int(run_info(self.out).get("frame_count", 0))
            return {**self._description, "frames": frames}

    def fluid_surface(self) -> FluidSurface | None:
        """The run's :func:`fluid_surface`, found once (its scene does not change)."""
        with self._lock:
            if self._surface is None:
                self._surface = (fluid_surface(self.out),)
            return self._surface[0]

    @property
    def url(self) -> str:
        host, port = self.server_address[:2]
        name = host.decode() if isinstance(host, bytes) else str(host)
        return f"http://{name}:{port}/"

    def start_background(self) -> threading.Thread:
        """Serve from a daemon thread (tests, notebooks); stop with :meth:`shutdown`."""
        thread = threading.Thread(target=self.serve_forever, daemon=True)
        thread.start()
        return thread


def serve(out: Path, host: str = "127.0.0.1", port: int = 8765) -> ViewerServer:
    """Check ``out`` is a readable run and return a server for it (not yet serving)."""
    out = Path(out)
    if not (out / "run.h5").is_file():
        raise FileNotFoundError(f"{out}: no run.h5 here (not a motes run folder)")
    try:
        run_info(out)
    except OSError as error:
        raise ValueError(f"{out}/run.h5 cannot be read ({error})") from None
    return ViewerServer(out, host, port)
