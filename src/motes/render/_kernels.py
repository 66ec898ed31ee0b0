"""Numba kernels of the particle renderer: projection, tile binning and three splatters.

Particles are binned into square screen tiles (counting sort); each tile is drawn by one
thread from its own list, in a fixed order, so there are no write races and the image
does not depend on the thread count.
"""

from __future__ import annotations

import numba as nb
import numpy as np

TILE = 32


@nb.njit(parallel=True, cache=True, fastmath=True)
def project(points, radius, basis, eye, focal, width, height, orthographic, out):
    """Screen x, y, depth and pixel radius of each point into ``out`` (n, 4); x = NaN: hidden."""
    cx, cy = 0.5 * width, 0.5 * height
    for i in nb.prange(points.shape[0]):
        dx, dy, dz = points[i, 0] - eye[0], points[i, 1] - eye[1], points[i, 2] - eye[2]
        xc = dx * basis[0, 0] + dy * basis[0, 1] + dz * basis[0, 2]
        yc = dx * basis[1, 0] + dy * basis[1, 1] + dz * basis[1, 2]
        zc = dx * basis[2, 0] + dy * basis[2, 1] + dz * basis[2, 2]
        if orthographic:
            scale = focal
        elif zc > 1e-6:
            scale = focal / zc
        else:
            out[i, 0] = np.nan  # behind a perspective camera: hidden
            continue
        out[i, 0] = cx + scale * xc
        out[i, 1] = cy - scale * yc
        out[i, 2] = zc
        out[i, 3] = scale * radius[i]


@nb.njit(cache=True, inline="always")
def _tile_range(screen, i, extent, tiles_x, tiles_y):
    """First and last tile column and row touched by particle ``i`` (clipped to the image)."""
    r = max(screen[i, 3] * extent, 0.75)
    x0 = max(int((screen[i, 0] - r) // TILE), 0)
    x1 = min(int((screen[i, 0] + r) // TILE), tiles_x - 1)
    y0 = max(int((screen[i, 1] - r) // TILE), 0)
    y1 = min(int((screen[i, 1] + r) // TILE), tiles_y - 1)
    return x0, x1, y0, y1


@nb.njit(cache=True)
def bin_ranges(ranges, width, height):
    """CSR lists of the items (in index order) touching each tile, from each item's tile
    range ``ranges`` (k, 4) = first and last tile column and row (empty when x0 > x1)."""
    tiles_x = (width + TILE - 1) // TILE
    tiles_y = (height + TILE - 1) // TILE
    counts = np.zeros(tiles_x * tiles_y + 1, dtype=np.int64)
    for q in range(ranges.shape[0]):
        for ty in range(ranges[q, 2], ranges[q, 3] + 1):
            for tx in range(ranges[q, 0], ranges[q, 1] + 1):
                counts[ty * tiles_x + tx + 1] += 1
    offsets = np.cumsum(counts)
    fill = offsets[:-1].copy()
    items = np.empty(offsets[-1], dtype=np.int64)
    for q in range(ranges.shape[0]):
        for ty in range(ranges[q, 2], ranges[q, 3] + 1):
            for tx in range(ranges[q, 0], ranges[q, 1] + 1):
                t = ty * tiles_x + tx
                items[fill[t]] = q
                fill[t] += 1
    return offsets, items


@nb.njit(cache=True)
def bin_tiles(screen, order, width, height, extent):
    """CSR lists of the particles (in ``order``) touching each tile; ``extent`` scales radius."""
    tiles_x = (width + TILE - 1) // TILE
    tiles_y = (height + TILE - 1) // TILE
    ranges = np.empty((order.shape[0], 4), dtype=np.int64)
    for q in range(order.shape[0]):
        i = order[q]
        if np.isnan(screen[i, 0]):
            ranges[q, 0], ranges[q, 1], ranges[q, 2], ranges[q, 3] = 1, 0, 1, 0
        else:
            x0, x1, y0, y1 = _tile_range(screen, i, extent, tiles_x, tiles_y)
            ranges[q, 0], ranges[q, 1], ranges[q, 2], ranges[q, 3] = x0, x1, y0, y1
    offsets, items = bin_ranges(ranges, width, height)
    return offsets, order[items]


@nb.njit(parallel=True, cache=True, fastmath=True)
def splat_shaded(screen, colors, radius, specular, offsets, items, width, height, light,
                 depth, image):
    """Lit spheres with the depth buffer ``depth`` (h, w) (Lambert + ambient + Blinn
    specular of per-particle strength ``specular``), antialiased rims."""
    tiles_x = (width + TILE - 1) // TILE
    tiles = offsets.shape[0] - 1
    for t in nb.prange(tiles):
        x_start, y_start = (t % tiles_x) * TILE, (t // tiles_x) * TILE
        x_stop, y_stop = min(x_start + TILE, width), min(y_start + TILE, height)
        near = np.full((TILE, TILE), np.inf)  # the tile's depths, in cache while it draws
        for q in range(offsets[t], offsets[t + 1]):
            i = items[q]
            px, py, z, r = screen[i, 0], screen[i, 1], screen[i, 2], max(screen[i, 3], 0.75)
            for y in range(max(y_start, int(py - r)), min(y_stop, int(py + r) + 1)):
                for x in range(max(x_start, int(px - r)), min(x_stop, int(px + r) + 1)):
                    u = (x + 0.5 - px) / r
                    v = (y + 0.5 - py) / r
                    d2 = u * u + v * v
                    if d2 >= 1.0:
                        continue
                    nz = np.sqrt(1.0 - d2)
                    zz = z - nz * radius[i]
                    if zz >= near[y - y_start, x - x_start]:
                        continue
                    near[y - y_start, x - x_start] = zz
                    lambert = max(0.0, u * light[0] - v * light[1] + nz * light[2])
                    hx, hy, hz = light[0], light[1], light[2] + 1.0
                    hn = np.sqrt(hx * hx + hy * hy + hz * hz)
                    s1 = max(0.0, (u * hx - v * hy + nz * hz) / hn)
                    s8 = (s1 * s1) ** 4
                    spec = s8 * s8 * s8  # Blinn exponent 24
                    rim = min(1.0, (1.0 - np.sqrt(d2)) * r * 1.5)  # fade the last pixel
                    shade = 0.22 + 0.78 * lambert
                    for c in range(3):
                        value = colors[i, c] * shade + specular[i] * spec
                        image[y, x, c] = rim * value + (1.0 - rim) * image[y, x, c]
        for y in range(y_start, y_stop):
            for x in range(x_start, x_stop):
                depth[y, x] = near[y - y_start, x - x_start]


@nb.njit(parallel=True, cache=True, fastmath=True)
def splat_additive(screen, colors, intensity, offsets, items, width, height, image):
    """Soft point lights added per channel (Reeves 1983); clamping happens afterwards."""
    tiles_x = (width + TILE - 1) // TILE
    tiles = offsets.shape[0] - 1
    for t in nb.prange(tiles):
        x_start, y_start = (t % tiles_x) * TILE, (t // tiles_x) * TILE
        x_stop, y_stop = min(x_start + TILE, width), min(y_start + TILE, height)
        for q in range(offsets[t], offsets[t + 1]):
            i = items[q]
            px, py = screen[i, 0], screen[i, 1]
            r = max(screen[i, 3], 0.6)
            # Below 0.6 px the splat keeps its size and dims with its area instead.
            weight = intensity[i] * (screen[i, 3] / r) ** 2
            reach = 1.5 * r
            for y in range(max(y_start, int(py - reach)), min(y_stop, int(py + reach) + 1)):
                for x in range(max(x_start, int(px - reach)), min(x_stop, int(px + reach) + 1)):
                    u = (x + 0.5 - px) / r
                    v = (y + 0.5 - py) / r
                    d2 = u * u + v * v
                    if d2 >= 2.25:
                        continue
                    bump = 1.0 - d2 / 2.25  # compact, smooth stand-in for a Gaussian
                    falloff = weight * bump * bump
                    for c in range(3):
                        image[y, x, c] += colors[i, c] * falloff


@nb.njit(parallel=True, cache=True, fastmath=True)
def splat_alpha(screen, colors, alpha, offsets, items, width, height, image):
    """Soft discs composited back to front with the over operator, sorted per tile."""
    tiles_x = (width + TILE - 1) // TILE
    tiles = offsets.shape[0] - 1
    for t in nb.prange(tiles):
        x_start, y_start = (t % tiles_x) * TILE, (t // tiles_x) * TILE
        x_stop, y_stop = min(x_start + TILE, width), min(y_start + TILE, height)
        members = items[offsets[t] : offsets[t + 1]]
        depth = np.empty(members.shape[0])
        for q in range(members.shape[0]):
            depth[q] = -screen[members[q], 2]
        for q in np.argsort(depth, kind="mergesort"):  # far to near, ties in index order
            i = members[q]
            px, py = screen[i, 0], screen[i, 1]
            r = max(screen[i, 3], 0.6)
            reach = 1.5 * r
            for y in range(max(y_start, int(py - reach)), min(y_stop, int(py + reach) + 1)):
                for x in range(max(x_start, int(px - reach)), min(x_stop, int(px + reach) + 1)):
                    u = (x + 0.5 - px) / r
                    v = (y + 0.5 - py) / r
                    d2 = u * u + v * v
                    if d2 >= 2.25:
                        continue
                    bump = 1.0 - d2 / 2.25
                    a = alpha[i] * bump * bump
                    for c in range(3):
                        image[y, x, c] = image[y, x, c] * (1.0 - a) + colors[i, c] * a


@nb.njit(parallel=True, cache=True)
def keep_hue(image):
    """Scale every pixel whose brightest channel passes 1 down to 1 there, in place: the
    hue and saturation of over-bright light are kept where clipping would whiten them."""
    for y in nb.prange(image.shape[0]):
        for x in range(image.shape[1]):
            top = max(image[y, x, 0], image[y, x, 1], image[y, x, 2])
            if top > 1.0:
                for c in range(3):
                    image[y, x, c] /= top


@nb.njit(parallel=True, cache=True)
def to_uint8(image, out):
    """Clamp each channel to [0, 1] and quantise to 8 bits (rounding to nearest)."""
    for y in nb.prange(image.shape[0]):
        for x in range(image.shape[1]):
            for c in range(3):
                value = min(max(image[y, x, c], 0.0), 1.0)
                out[y, x, c] = np.uint8(value * 255.0 + 0.5)


@nb.njit(cache=True)
def draw_segments(
    segments, basis, eye, focal, width, height, orthographic, color, opacity, image
):
    """Thin lines between projected world points (``segments`` (m, 2, 3)), blended in."""
    cx, cy = 0.5 * width, 0.5 * height
    for s in range(segments.shape[0]):
        screen = np.empty((2, 2))
        visible = True
        for e in range(2):
            d0 = segments[s, e, 0] - eye[0]
            d1 = segments[s, e, 1] - eye[1]
            d2 = segments[s, e, 2] - eye[2]
            xc = d0 * basis[0, 0] + d1 * basis[0, 1] + d2 * basis[0, 2]
            yc = d0 * basis[1, 0] + d1 * basis[1, 1] + d2 * basis[1, 2]
            zc = d0 * basis[2, 0] + d1 * basis[2, 1] + d2 * basis[2, 2]
            if not orthographic and zc <= 1e-6:
                visible = False
                break
            scale = focal if orthographic else focal / zc
            screen[e, 0] = cx + scale * xc
            screen[e, 1] = cy - scale * yc
        if not visible:
            continue
        length = np.hypot(screen[1, 0] - screen[0, 0], screen[1, 1] - screen[0, 1])
        samples = int(length * 2.0) + 2
        for k in range(samples):
            f = k / (samples - 1)
            x = int(screen[0, 0] + f * (screen[1, 0] - screen[0, 0]))
            y = int(screen[0, 1] + f * (screen[1, 1] - screen[0, 1]))
            if 0 <= x < width and 0 <= y < height:
                for c in range(3):
                    image[y, x, c] = (1.0 - opacity) * image[y, x, c] + opacity * color[c]
