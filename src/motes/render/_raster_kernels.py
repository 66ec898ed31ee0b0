"""Numba kernels that draw triangle meshes into the renderer's image and depth buffer.

Triangles are binned into the same square screen tiles as the particle splats (counting
sort over their screen bounding boxes); each tile is drawn by one thread from its own
list, in index order, so there are no write races and an image never depends on the
thread count. Depth is interpolated as 1/z across a perspective triangle and attributes
perspective-correctly (their barycentric weights divided by z, renormalised).

Water is drawn in two passes: :func:`raster_water` keeps, per pixel, the nearest water
surface in front of the opaque depth (its normal) and the thickness of water the eye
ray crosses before it meets something opaque — the signed sum of the crossing depths
(back faces plus, front faces minus), plus the opaque depth where the ray ends inside the
water; :func:`composite_water` then shades it.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from motes.render._kernels import TILE, bin_ranges

FAST = {"nsz", "arcp", "afn"}
"""Fast-math flags short of ``nnan``/``ninf`` (empty pixels hold an infinite depth) and of
``contract``/``reassoc`` (a fused multiply-add would break the exact opposite signs of a
shared edge's two edge functions, leaving holes along it)."""


@nb.njit(cache=True)
def vertex_normals(vertices, triangles, out):
    """Area-weighted unit vertex normals (m, 3) of outward triangles, into ``out``.

    Serial (a scatter), so the sums — and the image — never depend on the thread count.
    """
    out[:] = 0.0
    for t in range(triangles.shape[0]):
        a, b, c = triangles[t, 0], triangles[t, 1], triangles[t, 2]
        e1 = vertices[b] - vertices[a]
        e2 = vertices[c] - vertices[a]
        nx = e1[1] * e2[2] - e1[2] * e2[1]
        ny = e1[2] * e2[0] - e1[0] * e2[2]
        nz = e1[0] * e2[1] - e1[1] * e2[0]
        for v in (a, b, c):
            out[v, 0] += nx
            out[v, 1] += ny
            out[v, 2] += nz
    for v in range(out.shape[0]):
        length = np.sqrt(out[v, 0] ** 2 + out[v, 1] ** 2 + out[v, 2] ** 2)
        if length > 0.0:
            out[v] /= length


@nb.njit(parallel=True, cache=True)
def to_camera(vectors, basis, out):
    """World directions (m, 3) into the camera's (right, up, towards the viewer) axes."""
    for i in nb.prange(vectors.shape[0]):
        for k in range(2):
            out[i, k] = (vectors[i, 0] * basis[k, 0] + vectors[i, 1] * basis[k, 1]
                         + vectors[i, 2] * basis[k, 2])
        out[i, 2] = -(vectors[i, 0] * basis[2, 0] + vectors[i, 1] * basis[2, 1]
                      + vectors[i, 2] * basis[2, 2])


@nb.njit(cache=True, inline="always")
def _box(screen, triangles, t, tiles_x, tiles_y):
    """Tile range of triangle ``t``'s screen bounding box; x0 > x1 when hidden or off-screen."""
    a, b, c = triangles[t, 0], triangles[t, 1], triangles[t, 2]
    if np.isnan(screen[a, 0]) or np.isnan(screen[b, 0]) or np.isnan(screen[c, 0]):
        return 1, 0, 1, 0
    lo_x = min(screen[a, 0], screen[b, 0], screen[c, 0])
    hi_x = max(screen[a, 0], screen[b, 0], screen[c, 0])
    lo_y = min(screen[a, 1], screen[b, 1], screen[c, 1])
    hi_y = max(screen[a, 1], screen[b, 1], screen[c, 1])
    x0 = max(int(lo_x // TILE), 0)
    x1 = min(int(hi_x // TILE), tiles_x - 1)
    y0 = max(int(lo_y // TILE), 0)
    y1 = min(int(hi_y // TILE), tiles_y - 1)
    return x0, x1, y0, y1


@nb.njit(cache=True)
def bin_triangles(screen, triangles, width, height):
    """CSR lists of the triangles (in index order) whose bounding box touches each tile."""
    tiles_x = (width + TILE - 1) // TILE
    tiles_y = (height + TILE - 1) // TILE
    ranges = np.empty((triangles.shape[0], 4), dtype=np.int64)
    for t in range(triangles.shape[0]):
        x0, x1, y0, y1 = _box(screen, triangles, t, tiles_x, tiles_y)
        ranges[t, 0], ranges[t, 1], ranges[t, 2], ranges[t, 3] = x0, x1, y0, y1
    return bin_ranges(ranges, width, height)


@nb.njit(cache=True, inline="always")
def _pixels(screen, a, b, c, x_start, y_start, x_stop, y_stop):
    """The pixels of a tile a triangle's bounding box covers: x and y from–to (inclusive)."""
    lo_x = max(x_start, int(min(screen[a, 0], screen[b, 0], screen[c, 0])))
    hi_x = min(x_stop - 1, int(max(screen[a, 0], screen[b, 0], screen[c, 0])))
    lo_y = max(y_start, int(min(screen[a, 1], screen[b, 1], screen[c, 1])))
    hi_y = min(y_stop - 1, int(max(screen[a, 1], screen[b, 1], screen[c, 1])))
    return lo_x, hi_x, lo_y, hi_y


@nb.njit(cache=True, inline="always")
def _owns(e, dx, dy):
    """Whether a pixel with edge function ``e`` (positive inside) is the triangle's: inside,
    or on the edge of direction (dx, dy) when that direction is the one of the two
    opposite ones a shared edge has that points down the screen (or right)."""
    return e > 0.0 or (e == 0.0 and (dy > 0.0 or (dy == 0.0 and dx > 0.0)))


@nb.njit(cache=True, inline="always")
def _weights(screen, a, b, c, px, py, orthographic):
    """Barycentric weights of pixel centre (px, py) in the screen triangle a, b, c, the
    depth there, and whether the pixel is covered; weights perspective-corrected."""
    ax, ay = screen[a, 0], screen[a, 1]
    bx, by = screen[b, 0], screen[b, 1]
    cx, cy = screen[c, 0], screen[c, 1]
    area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    if area == 0.0:
        return 0.0, 0.0, 0.0, 0.0, False
    s = 1.0 if area > 0.0 else -1.0
    # Each edge function from its own two end points, so the two triangles sharing an edge
    # compute it from the same numbers with opposite signs; a pixel centre exactly on the
    # edge goes to the one triangle that sees it as a "top-left" edge (_owns).
    e0 = s * ((bx - px) * (cy - py) - (by - py) * (cx - px))
    e1 = s * ((cx - px) * (ay - py) - (cy - py) * (ax - px))
    e2 = s * ((ax - px) * (by - py) - (ay - py) * (bx - px))
    if not (_owns(e0, s * (cx - bx), s * (cy - by)) and _owns(e1, s * (ax - cx), s * (ay - cy))
            and _owns(e2, s * (bx - ax), s * (by - ay))):
        return 0.0, 0.0, 0.0, 0.0, False
    total = e0 + e1 + e2
    w0, w1, w2 = e0 / total, e1 / total, e2 / total
    if orthographic:
        return w0, w1, w2, w0 * screen[a, 2] + w1 * screen[b, 2] + w2 * screen[c, 2], True
    q0, q1, q2 = w0 / screen[a, 2], w1 / screen[b, 2], w2 / screen[c, 2]
    inverse = q0 + q1 + q2
    return q0 / inverse, q1 / inverse, q2 / inverse, 1.0 / inverse, True


@nb.njit(cache=True, inline="always")
def _view(px, py, width, height, focal, orthographic):
    """Unit direction from the surface towards the eye, camera axes (right, up, toward)."""
    if orthographic:
        return 0.0, 0.0, 1.0
    a = -(px - 0.5 * width) / focal
    b = (py - 0.5 * height) / focal
    length = np.sqrt(a * a + b * b + 1.0)
    return a / length, b / length, 1.0 / length


@nb.njit(parallel=True, cache=True, fastmath=FAST)
def raster_opaque(screen, triangles, normals, colors, gloss, offsets, items, width, height,
                  focal, orthographic, light, depth, image):
    """Opaque two-sided triangles with the depth test against ``depth`` (h, w), lit like
    the spheres (ambient + Lambert + Blinn specular of per-vertex strength ``gloss``);
    ``normals`` are per-vertex in camera axes, turned towards the eye."""
    tiles_x = (width + TILE - 1) // TILE
    hx, hy, hz = light[0], light[1], light[2] + 1.0
    hn = np.sqrt(hx * hx + hy * hy + hz * hz)
    for k in nb.prange(offsets.shape[0] - 1):
        x_start, y_start = (k % tiles_x) * TILE, (k // tiles_x) * TILE
        x_stop, y_stop = min(x_start + TILE, width), min(y_start + TILE, height)
        for q in range(offsets[k], offsets[k + 1]):
            t = items[q]
            a, b, c = triangles[t, 0], triangles[t, 1], triangles[t, 2]
            lo_x, hi_x, lo_y, hi_y = _pixels(screen, a, b, c, x_start, y_start, x_stop, y_stop)
            for y in range(lo_y, hi_y + 1):
                for x in range(lo_x, hi_x + 1):
                    w0, w1, w2, z, inside = _weights(screen, a, b, c, x + 0.5, y + 0.5,
                                                     orthographic)
                    if not inside or z <= 0.0 or z >= depth[y, x]:
                        continue
                    depth[y, x] = z
                    nx = w0 * normals[a, 0] + w1 * normals[b, 0] + w2 * normals[c, 0]
                    ny = w0 * normals[a, 1] + w1 * normals[b, 1] + w2 * normals[c, 1]
                    nz = w0 * normals[a, 2] + w1 * normals[b, 2] + w2 * normals[c, 2]
                    vx, vy, vz = _view(x + 0.5, y + 0.5, width, height, focal, orthographic)
                    if nx * vx + ny * vy + nz * vz < 0.0:  # the back of a sheet
                        nx, ny, nz = -nx, -ny, -nz
                    length = np.sqrt(nx * nx + ny * ny + nz * nz) + 1e-30
                    lambert = max(0.0, (nx * light[0] + ny * light[1] + nz * light[2])
                                  / length)
                    s1 = max(0.0, (nx * hx + ny * hy + nz * hz) / (hn * length))
                    s8 = (s1 * s1) ** 4
                    spec = (w0 * gloss[a] + w1 * gloss[b] + w2 * gloss[c]) * s8 * s8 * s8
                    shade = 0.22 + 0.78 * lambert
                    for ch in range(3):
                        albedo = w0 * colors[a, ch] + w1 * colors[b, ch] + w2 * colors[c, ch]
                        image[y, x, ch] = albedo * shade + spec


@nb.njit(parallel=True, cache=True, fastmath=FAST)
def raster_water(screen, triangles, normals, offsets, items, width, height, orthographic,
                 depth, front, normal, thickness):
    """Nearest water surface before ``depth`` (its depth into ``front``, unit normal into
    ``normal`` (h, w, 3)) and the crossed thickness along z into ``thickness`` (h, w)."""
    tiles_x = (width + TILE - 1) // TILE
    for k in nb.prange(offsets.shape[0] - 1):
        x_start, y_start = (k % tiles_x) * TILE, (k // tiles_x) * TILE
        x_stop, y_stop = min(x_start + TILE, width), min(y_start + TILE, height)
        balance = np.zeros((TILE, TILE), dtype=np.int64)  # front minus back crossings
        for q in range(offsets[k], offsets[k + 1]):
            t = items[q]
            a, b, c = triangles[t, 0], triangles[t, 1], triangles[t, 2]
            # Outward triangles wind counter-clockwise seen from outside; the screen's y
            # points down, so a front face has a negative signed area here.
            area = ((screen[b, 0] - screen[a, 0]) * (screen[c, 1] - screen[a, 1])
                    - (screen[b, 1] - screen[a, 1]) * (screen[c, 0] - screen[a, 0]))
            facing = area < 0.0
            lo_x, hi_x, lo_y, hi_y = _pixels(screen, a, b, c, x_start, y_start, x_stop, y_stop)
            for y in range(lo_y, hi_y + 1):
                for x in range(lo_x, hi_x + 1):
                    w0, w1, w2, z, inside = _weights(screen, a, b, c, x + 0.5, y + 0.5,
                                                     orthographic)
                    if not inside or z <= 0.0 or z >= depth[y, x]:
                        continue
                    if facing:
                        thickness[y, x] -= z
                        balance[y - y_start, x - x_start] += 1
                        if z < front[y, x]:
                            front[y, x] = z
                            for ch in range(3):
                                normal[y, x, ch] = (w0 * normals[a, ch] + w1 * normals[b, ch]
                                                    + w2 * normals[c, ch])
                    else:
                        thickness[y, x] += z
                        balance[y - y_start, x - x_start] -= 1
        for y in range(y_start, y_stop):
            for x in range(x_start, x_stop):
                if balance[y - y_start, x - x_start] > 0 and np.isfinite(depth[y, x]):
                    thickness[y, x] += depth[y, x]  # the ray ends inside the water
                thickness[y, x] = max(thickness[y, x], 0.0)


@nb.njit(parallel=True, cache=True, fastmath=FAST)
def composite_water(behind, front, normal, thickness, width, height, focal, orthographic,
                    light, sky_up, sky, extinction, tint, fresnel0, refraction, specular,
                    image):
    """Shade the water over the opaque image ``behind`` into ``image``.

    Schlick's Fresnel term ``F = F0 + (1 − F0)(1 − n·v)^5`` mixes the reflected sky (a
    gradient from ``sky[0]`` at the horizon to ``sky[1]`` at the zenith, ``sky_up`` the
    world's up in camera axes) with the transmitted light: what lies behind, looked up
    ``refraction`` pixels along the surface normal (a screen-space stand-in for Snell's
    bending), attenuated per channel by Beer–Lambert ``exp(−σ d)`` over the thickness d
    and filled with the in-scattered water colour ``tint (1 − exp(−σ d))``; plus a Blinn
    highlight of the light.
    """
    hx, hy, hz = light[0], light[1], light[2]
    for y in nb.prange(height):
        for x in range(width):
            if not np.isfinite(front[y, x]):
                for ch in range(3):
                    image[y, x, ch] = behind[y, x, ch]
                continue
            nx, ny, nz = normal[y, x, 0], normal[y, x, 1], normal[y, x, 2]
            length = np.sqrt(nx * nx + ny * ny + nz * nz) + 1e-30
            nx, ny, nz = nx / length, ny / length, nz / length
            vx, vy, vz = _view(x + 0.5, y + 0.5, width, height, focal, orthographic)
            cos = nx * vx + ny * vy + nz * vz
            if cos < 0.0:
                nx, ny, nz, cos = -nx, -ny, -nz, -cos
            f = fresnel0 + (1.0 - fresnel0) * (1.0 - cos) ** 5
            rx, ry, rz = 2.0 * cos * nx - vx, 2.0 * cos * ny - vy, 2.0 * cos * nz - vz
            up = max(0.0, min(1.0, rx * sky_up[0] + ry * sky_up[1] + rz * sky_up[2]))
            d = thickness[y, x] * np.sqrt(1.0 + ((x + 0.5 - 0.5 * width) ** 2
                                                 + (y + 0.5 - 0.5 * height) ** 2)
                                          / (focal * focal)) if not orthographic \
                else thickness[y, x]
            bend = refraction * min(1.0, d * extinction[1])
            sx = min(max(int(x + 0.5 + bend * nx), 0), width - 1)
            sy = min(max(int(y + 0.5 - bend * ny), 0), height - 1)
            hlx, hly, hlz = hx + vx, hy + vy, hz + vz
            hn = np.sqrt(hlx * hlx + hly * hly + hlz * hlz) + 1e-30
            s1 = max(0.0, (nx * hlx + ny * hly + nz * hlz) / hn)
            s8 = (s1 * s1) ** 4
            s32 = (s8 * s8) ** 2
            highlight = specular * s32 * s32 * s32  # Blinn exponent 192
            for ch in range(3):
                transmit = np.exp(-extinction[ch] * d)
                through = behind[sy, sx, ch] * transmit + tint[ch] * (1.0 - transmit)
                reflected = sky[0, ch] + (sky[1, ch] - sky[0, ch]) * np.sqrt(up)
                image[y, x, ch] = (1.0 - f) * through + f * reflected + highlight
