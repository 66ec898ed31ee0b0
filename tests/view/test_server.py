"""The viewer server: it serves what run.h5 holds and refuses traversal, bad indices, big asks."""

from __future__ import annotations

import http.client
import json
import struct
from urllib.parse import urlsplit

import numpy as np
import pytest

from motes.io.runfile import read_frame, run_info


def _get(server, target: str, method: str = "GET") -> tuple[int, bytes]:
    address = urlsplit(server.url)
    connection = http.client.HTTPConnection(address.hostname, address.port, timeout=10)
    connection.putrequest(method, target, skip_accept_encoding=True)
    connection.putheader("Content-Length", "0")
    connection.endheaders()
    response = connection.getresponse()
    body = response.read()
    connection.close()
    return response.status, body


def test_binds_to_loopback_by_default(viewer):
    assert viewer.server_address[0] == "127.0.0.1"


def test_page_and_info(viewer, small_run):
    status, page = _get(viewer, "/")
    assert status == 200 and b"viewer.js" in page
    status, script = _get(viewer, "/viewer.js")
    assert status == 200 and b"webgl2" in script
    status, body = _get(viewer, "/api/info")
    info = json.loads(body)
    assert info["frames"] == int(run_info(small_run)["frame_count"]) == 13
    assert {"color", "speed"} <= set(info["fields"])


@pytest.mark.parametrize("field", ["speed", "color", "radius"])
def test_frames_are_float32_positions_and_the_chosen_field(viewer, small_run, field):
    status, body = _get(viewer, f"/api/frame/5?field={field}")
    assert status == 200
    n, channels, time = struct.unpack_from("<IId", body)
    frame = read_frame(small_run, 5)
    assert time == frame.time and n == frame.arrays["position"].shape[0]
    positions = np.frombuffer(body, np.float32, n * 3, 16).reshape(n, 3)
    np.testing.assert_array_equal(positions, frame.arrays["position"].astype(np.float32))
    values = np.frombuffer(body, np.float32, n * channels, 16 + 12 * n)
    expected = (np.linalg.norm(frame.arrays["velocity"], axis=1) if field == "speed"
                else frame.arrays[field])
    np.testing.assert_array_equal(values, np.asarray(expected, np.float32).ravel())
    assert len(body) == 16 + 12 * n + 4 * n * channels


@pytest.mark.parametrize("target", [
    "/../run.h5", "/static/../../run.h5", "/%2e%2e/%2e%2e/etc/passwd", "/run.h5",
    "/frames/000000", "/api/../run.h5", "//etc/passwd", "/checkpoint.h5", "/api/frame/1/../..",
])
def test_paths_outside_the_routes_are_refused(viewer, target):
    status, body = _get(viewer, target)
    assert status == 404
    assert b"HDF" not in body and b"root:" not in body


@pytest.mark.parametrize("target", [
    "/api/frame/-1", "/api/frame/abc", "/api/frame/1.5", "/api/frame/99",
    "/api/frame/" + "9" * 30, "/api/frame/3?field=../../x", "/api/frame/3?field=nope",
    "/api/frame/3?field=" + "a" * 200,
])
def test_malformed_frame_requests_are_refused(viewer, target):
    status, _ = _get(viewer, target)
    assert status in (400, 404)


def test_oversized_requests_and_other_methods_are_refused(viewer):
    status, _ = _get(viewer, "/api/info?" + "x" * 5000)
    assert status == 414
    status, _ = _get(viewer, "/api/info", method="POST")
    assert status == 405


def test_missing_or_corrupt_output_gives_one_line_errors(tmp_path):
    from typer.testing import CliRunner

    from motes.app.cli import app

    runner = CliRunner()
    result = runner.invoke(app, ["view", str(tmp_path / "nothing")])
    assert result.exit_code == 2
    assert "no run.h5" in result.output and "Traceback" not in result.output
    (tmp_path / "bad").mkdir()
    (tmp_path / "bad" / "run.h5").write_bytes(b"not hdf5")
    result = runner.invoke(app, ["view", str(tmp_path / "bad")])
    assert result.exit_code == 2 and "cannot be read" in result.output


def test_info_lists_every_model_with_its_fields(porous_viewer, porous_run):
    info = json.loads(_get(porous_viewer, "/api/info")[1])
    frame = read_frame(porous_run, 0)
    assert info["models"] == ["particles", "porous"]
    porous = info["model_info"]["porous"]
    assert porous["particles"] == frame.models["porous"]["position"].shape[0] > 0
    assert {"color", "saturation", "water"} <= set(porous["fields"])
    assert "speed" not in porous["fields"]  # the samples do not move
    assert porous["radius"] == pytest.approx(float(np.median(frame.models["porous"]["radius"])))
    assert info["model_info"]["particles"]["fields"] == info["fields"]


@pytest.mark.parametrize("field", ["saturation", "color"])
def test_a_further_model_streams_its_own_samples(porous_viewer, porous_run, field):
    status, body = _get(porous_viewer, f"/api/frame/2?field={field}&model=porous")
    assert status == 200
    n, channels, time = struct.unpack_from("<IId", body)
    frame = read_frame(porous_run, 2)
    model = frame.models["porous"]
    assert time == frame.time
    assert n == model["position"].shape[0] and channels == (3 if field == "color" else 1)
    positions = np.frombuffer(body, np.float32, n * 3, 16).reshape(n, 3)
    dim = model["position"].shape[1]  # the sponge scene is 2-D: z = 0
    np.testing.assert_array_equal(positions[:, :dim], model["position"].astype(np.float32))
    assert not positions[:, dim:].any()
    values = np.frombuffer(body, np.float32, n * channels, 16 + 12 * n)
    np.testing.assert_array_equal(values, model[field].astype(np.float32).ravel())


@pytest.mark.parametrize(("target", "expected"), [
    ("/api/frame/1?model=nope", 404), ("/api/frame/1?field=speed&model=porous", 404),
    ("/api/frame/1?model=../porous", 400), ("/api/frame/1?model=" + "p" * 100, 400),
    ("/api/frame/1?field=id&model=porous", 404),
])
def test_unknown_models_and_their_missing_fields_are_refused(porous_viewer, target, expected):
    status, _ = _get(porous_viewer, target)
    assert status == expected


def test_a_frame_without_particles_is_an_empty_payload(porous_viewer, porous_run):
    assert read_frame(porous_run, 0).arrays["position"].shape[0] == 0  # before the inflow
    for field, channels in (("color", 3), ("speed", 1)):
        status, body = _get(porous_viewer, f"/api/frame/0?field={field}")
        assert status == 200 and len(body) == 16
        assert struct.unpack_from("<II", body) == (0, channels)


def test_diagnostics_are_strict_json_with_gaps_as_null(porous_viewer, porous_run):
    status, body = _get(porous_viewer, "/api/diagnostics")
    assert status == 200
    columns = json.loads(body, parse_constant=lambda name: pytest.fail(f"{name} in JSON"))
    assert None in columns["wet_front"]  # NaN while nothing is wet
    assert all(len(values) == len(columns["time"]) for values in columns.values())


def test_a_run_still_being_written_is_followed(growing_viewer, growing_run):
    assert json.loads(_get(growing_viewer, "/api/info")[1])["frames"] == 1
    assert _get(growing_viewer, "/api/frame/2")[0] == 404  # not written yet
    growing_run.add_frame()
    growing_run.add_frame()
    info = json.loads(_get(growing_viewer, "/api/info")[1])
    assert info["frames"] == 3 and info["particles"] == 400
    status, body = _get(growing_viewer, "/api/frame/2?field=speed")
    assert status == 200
    n = struct.unpack_from("<I", body)[0]
    x = np.frombuffer(body, np.float32, n * 3, 16).reshape(n, 3)[:, 0]
    np.testing.assert_allclose(x, growing_run.particles.position[:, 0].astype(np.float32))


def _raw(server, request: bytes) -> bytes:
    import socket

    address = urlsplit(server.url)
    with socket.create_connection((address.hostname, address.port), timeout=10) as sock:
        sock.sendall(request)
        chunks = []
        while chunk := sock.recv(65536):
            chunks.append(chunk)
            if b"\r\n\r\n" in b"".join(chunks):
                break
        return b"".join(chunks)


def test_five_query_fields_get_a_400_not_silence(viewer):
    status, body = _get(viewer, "/api/frame/0?a=1&b=2&c=3&d=4&e=5")
    assert status == 400 and b"query fields" in body
    assert _get(viewer, "/api/info")[0] == 200  # and it goes on serving


@pytest.mark.parametrize("host, allowed", [
    ("localhost:{port}", True), ("127.0.0.1:{port}", True), ("LOCALHOST:{port}", True),
    ("[::1]:{port}", True), ("evil.example:{port}", False), ("evil.example", False),
    ("127.0.0.1:1", False), ("[::1]:1", False),
    ("", False),
])
def test_only_requests_naming_this_server_are_served(viewer, host, allowed):
    port = urlsplit(viewer.url).port
    header = f"Host: {host.format(port=port)}\r\n" if host else ""
    reply = _raw(viewer, f"GET /api/info HTTP/1.1\r\n{header}Connection: close\r\n\r\n"
                 .encode())
    status = int(reply.split(b" ", 2)[1])
    assert status == (200 if allowed else 403)


def test_idle_connections_are_closed(small_run):
    import socket
    import time

    from motes.view.server import ViewerServer

    server = ViewerServer(small_run, "127.0.0.1", 0, idle_timeout=0.5)
    server.start_background()
    try:
        address = urlsplit(server.url)
        with socket.create_connection((address.hostname, address.port), timeout=10) as sock:
            start = time.monotonic()
            assert sock.recv(1) == b""  # the server hung up on a connection saying nothing
            assert time.monotonic() - start < 5
    finally:
        server.shutdown()
        server.server_close()


def test_a_fluid_run_serves_its_surface_as_a_closed_mesh(fluid_viewer, fluid_run):
    from motes.surface import SurfaceMesh, SurfaceSettings, reconstruct

    status, body = _get(fluid_viewer, "/api/info")
    info = json.loads(body)
    assert status == 200 and "surface" in info["models"]
    assert info["model_info"]["surface"]["mesh"] is True
    status, body = _get(fluid_viewer, "/api/surface/1")
    assert status == 200
    m, k, time = struct.unpack_from("<IId", body)
    assert time == read_frame(fluid_run, 1).time
    assert len(body) == 16 + 24 * m + 12 * k
    vertices = np.frombuffer(body, "<f4", 3 * m, 16).reshape(m, 3)
    normals = np.frombuffer(body, "<f4", 3 * m, 16 + 12 * m).reshape(m, 3)
    corners = np.frombuffer(body, "<u4", 3 * k, 16 + 24 * m).reshape(k, 3).astype(np.int64)
    mesh = SurfaceMesh(vertices.astype(np.float64), corners)
    report = mesh.edge_report()
    assert report["boundary"] == 0 and report["non_manifold"] == 0
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-5)
    # The mesh the renderer would draw: the frame's particles reconstructed.
    expected = reconstruct(read_frame(fluid_run, 1).arrays["position"], 0.1, SurfaceSettings())
    assert k == len(expected.triangles)
    assert _get(fluid_viewer, "/api/surface/9")[0] == 404


def test_runs_without_a_fluid_have_no_surface(viewer):
    status, body = _get(viewer, "/api/info")
    assert status == 200
    assert "surface" not in json.loads(body)["models"]
    assert _get(viewer, "/api/surface/0")[0] == 404
