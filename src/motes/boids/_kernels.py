"""Numba kernels of the flocking models: one gather per boid over the CSR neighbour lists.

Arrays are padded to three columns (z = 0 in 2-D) so the inner loops stay scalar.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from motes.neighbors.images import minimum_image, nearest_image

# Slots of the packed steering parameters (see motes.boids.flock.Flock._parameters).
RADIUS, COS_HALF_FOV, SEPARATION_RADIUS, MAX_SPEED, MAX_ACCEL = 0, 1, 2, 3, 4
W_AVOID, W_SEPARATION, W_ALIGNMENT, W_COHESION, W_GOAL, W_MIGRATE, W_WANDER = range(5, 12)
LOOKAHEAD, MARGIN, LEADER_WEIGHT, WANDER_RATE, PRIORITY, DIM = range(12, 18)
MIGRATE_X, MIGRATE_Y, MIGRATE_Z, SEED = 18, 19, 20, 21
PARAMETER_COUNT = 22

GOAL_SEEK, GOAL_ARRIVE, GOAL_FLEE = 0, 1, 2


@nb.njit(inline="always")
def _mix(state):
    """SplitMix64's finaliser: a counter-based hash (randomness without stored state)."""
    z = state + np.uint64(0x9E3779B97F4A7C15)
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return z ^ (z >> np.uint64(31))


@nb.njit(inline="always")
def hash_uniform(seed, identity, counter, lane):
    """A uniform number in [0, 1) fixed by ``(seed, identity, counter, lane)``.

    The same draw on every thread count and after a resume: the number is a function of
    the particle's id and the step, not of a generator's position.
    """
    h = _mix(np.uint64(seed))
    h = _mix(h ^ np.uint64(identity))
    h = _mix(h ^ np.uint64(counter))
    h = _mix(h ^ np.uint64(lane))
    return float(h >> np.uint64(11)) * (1.0 / 9007199254740992.0)


@nb.njit(inline="always")
def _clip(x, y, z, limit):
    """``(x, y, z)`` scaled down to length ``limit`` if longer."""
    norm = math.sqrt(x * x + y * y + z * z)
    if norm > limit > 0.0:
        scale = limit / norm
        return x * scale, y * scale, z * scale
    return x, y, z


@nb.njit(cache=True)
def _allocate(a0, a1, a2, budget, r0, r1, r2, priority):
    """Add one acceleration request; in priority mode trim it to the budget left.

    Reynolds 1987, "prioritized acceleration allocation": requests in priority order add
    into an accumulator while their magnitudes use up the maximum acceleration; the request
    that would overflow it is trimmed and later ones get nothing.
    """
    if not priority:
        return a0 + r0, a1 + r1, a2 + r2, budget
    if budget <= 0.0:
        return a0, a1, a2, 0.0
    size = math.sqrt(r0 * r0 + r1 * r1 + r2 * r2)
    if size > budget:
        scale = budget / size
        return a0 + r0 * scale, a1 + r1 * scale, a2 + r2 * scale, 0.0
    return a0 + r0, a1 + r1, a2 + r2, budget - size


@nb.njit(inline="always")
def _perpendicular(x, y, z, h0, h1, h2):
    """The part of ``(x, y, z)`` perpendicular to the unit heading ``h``, made unit length.

    When ``(x, y, z)`` is parallel to the heading any perpendicular will do; pick one from
    the smallest heading component so the choice is deterministic.
    """
    along = x * h0 + y * h1 + z * h2
    p0, p1, p2 = x - along * h0, y - along * h1, z - along * h2
    norm = math.sqrt(p0 * p0 + p1 * p1 + p2 * p2)
    if norm > 1e-9:
        return p0 / norm, p1 / norm, p2 / norm
    if abs(h0) <= abs(h1) and abs(h0) <= abs(h2):
        p0, p1, p2 = 0.0, -h2, h1
    elif abs(h1) <= abs(h2):
        p0, p1, p2 = -h2, 0.0, h0
    else:
        p0, p1, p2 = -h1, h0, 0.0
    norm = math.sqrt(p0 * p0 + p1 * p1 + p2 * p2)
    return p0 / norm, p1 / norm, p2 / norm


@nb.njit(cache=True)
def _avoid(x0, x1, x2, h0, h1, h2, reach, margin, spheres, planes, boxes, walls, dim):
    """Steer-to-avoid (Reynolds 1987): the most urgent obstacle ahead within ``reach``.

    Returns a direction of unit length or less times its urgency ``1 − distance/reach``.
    Spheres: the ray along the heading against the sphere grown by ``margin``; steer
    perpendicular to the heading, away from the centre (toward the nearest silhouette
    edge). Planes (solid behind, normal toward the free side) and boxes (solid inside):
    push along the normal of the face the ray meets. Walls (a box the flock stays in):
    push inward from each face nearer than ``reach``.
    """
    best = 0.0
    u0, u1, u2 = 0.0, 0.0, 0.0
    for k in range(spheres.shape[0]):
        c0 = spheres[k, 0] - x0
        c1 = spheres[k, 1] - x1
        c2 = spheres[k, 2] - x2
        radius = spheres[k, 3] + margin
        along = c0 * h0 + c1 * h1 + c2 * h2
        distance_sq = c0 * c0 + c1 * c1 + c2 * c2
        if distance_sq < radius * radius:
            distance = math.sqrt(distance_sq)
            urgency = 1.0
            if distance > 1e-12:
                d0, d1, d2 = -c0 / distance, -c1 / distance, -c2 / distance
            else:
                d0, d1, d2 = -h0, -h1, -h2
        else:
            if along <= 0.0:
                continue
            l0, l1, l2 = c0 - along * h0, c1 - along * h1, c2 - along * h2
            miss_sq = l0 * l0 + l1 * l1 + l2 * l2
            if miss_sq >= radius * radius:
                continue
            hit = along - math.sqrt(radius * radius - miss_sq)
            if hit >= reach:
                continue
            urgency = 1.0 - hit / reach
            d0, d1, d2 = _perpendicular(-c0, -c1, -c2, h0, h1, h2)
        if urgency > best:
            best, u0, u1, u2 = urgency, d0, d1, d2
    for k in range(planes.shape[0]):
        n0, n1, n2 = planes[k, 3], planes[k, 4], planes[k, 5]
        gap = ((x0 - planes[k, 0]) * n0 + (x1 - planes[k, 1]) * n1
               + (x2 - planes[k, 2]) * n2 - margin)
        closing = -(h0 * n0 + h1 * n1 + h2 * n2)
        if gap <= 0.0:
            urgency = 1.0
        elif closing > 0.0 and gap < reach * closing:
            urgency = 1.0 - gap / (reach * closing)
        else:
            continue
        if urgency > best:
            best, u0, u1, u2 = urgency, n0, n1, n2
    for k in range(boxes.shape[0]):
        # Slab test of the ray against the box grown by the margin.
        t_near, t_far, axis, side = -1e300, 1e300, 0, 0.0
        inside = True
        for a in range(dim):
            x = x0 if a == 0 else (x1 if a == 1 else x2)
            h = h0 if a == 0 else (h1 if a == 1 else h2)
            low, high = boxes[k, a] - margin, boxes[k, 3 + a] + margin
            if x < low or x > high:
                inside = False
            if abs(h) < 1e-12:
                if x < low or x > high:
                    t_near, t_far = 1.0, -1.0  # parallel and outside this slab: no hit
                continue
            t_low, t_high = (low - x) / h, (high - x) / h
            face = -1.0
            if t_low > t_high:
                t_low, t_high, face = t_high, t_low, 1.0
            if t_low > t_near:
                t_near, axis, side = t_low, a, face
            t_far = min(t_far, t_high)
        if inside:
            # Already within the margin: leave through the nearest face.
            nearest = 1e300
            for a in range(dim):
                x = x0 if a == 0 else (x1 if a == 1 else x2)
                low, high = boxes[k, a] - margin, boxes[k, 3 + a] + margin
                if x - low < nearest:
                    nearest, axis, side = x - low, a, -1.0
                if high - x < nearest:
                    nearest, axis, side = high - x, a, 1.0
            urgency = 1.0
        elif t_near <= t_far and 0.0 <= t_near < reach:
            urgency = 1.0 - t_near / reach
        else:
            continue
        if urgency > best:
            best = urgency
            u0 = side if axis == 0 else 0.0
            u1 = side if axis == 1 else 0.0
            u2 = side if axis == 2 else 0.0
    if walls.shape[0]:
        w0, w1, w2 = 0.0, 0.0, 0.0
        for a in range(dim):
            x = x0 if a == 0 else (x1 if a == 1 else x2)
            push = 0.0
            low_gap = x - walls[0, a] - margin
            high_gap = walls[1, a] - x - margin
            if low_gap < reach:
                push += min(1.0, 1.0 - low_gap / reach)
            if high_gap < reach:
                push -= min(1.0, 1.0 - high_gap / reach)
            if a == 0:
                w0 = push
            elif a == 1:
                w1 = push
            else:
                w2 = push
        size = math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)
        if size > best:
            best = min(size, 1.0)
            u0, u1, u2 = w0 / size, w1 / size, w2 / size
    return u0 * best, u1 * best, u2 * best


@nb.njit(inline="always")
def _smooth_random(seed, identity, time, lane):
    """Value noise in [−1, 1]: hashed keys at integer times, smoothstep in between."""
    key = math.floor(time)
    frac = time - key
    weight = frac * frac * (3.0 - 2.0 * frac)
    counter = np.int64(key) & np.int64(0x7FFFFFFFFFFFFFFF)
    a = hash_uniform(seed, identity, counter, lane)
    b = hash_uniform(seed, identity, counter + 1, lane)
    return 2.0 * (a + (b - a) * weight) - 1.0


@nb.njit(parallel=True, fastmath=True, cache=True)
def steer(position, velocity, mass, ids, leader, starts, indices, periodic, box, t, params,
          spheres, planes, boxes, walls, goals, out):
    """Add each boid's steering force ``m a`` into ``out`` (all arrays (n, 3)).

    The acceleration requests, in Reynolds' priority order: obstacle avoidance, separation,
    alignment (velocity matching), cohesion (flock centring), goals, the migratory urge,
    wander. Each is a direction of length ≤ 1 times its weight times the maximum
    acceleration; they are combined by prioritised allocation or, with ``PRIORITY = 0``, as
    a weighted sum clipped to the maximum acceleration.

    Neighbours count when closer than ``RADIUS`` and inside the field of view (the angle
    between the heading and the direction to the neighbour at most half the field of
    view). Separation weighs neighbours by ``(r_s/r)² − 1`` (Reynolds' inverse-square
    sensitivity, zero at the separation radius); alignment and cohesion average over the
    neighbourhood, counting leaders ``LEADER_WEIGHT`` times.
    """
    radius = params[RADIUS]
    radius_sq = radius * radius
    cos_fov = params[COS_HALF_FOV]
    separation_sq = params[SEPARATION_RADIUS] ** 2
    max_speed = params[MAX_SPEED]
    max_accel = params[MAX_ACCEL]
    priority = params[PRIORITY] > 0.5
    dim = int(params[DIM])
    seed = np.int64(params[SEED])
    for i in nb.prange(position.shape[0]):
        x0, x1, x2 = position[i, 0], position[i, 1], position[i, 2]
        v0, v1, v2 = velocity[i, 0], velocity[i, 1], velocity[i, 2]
        speed = math.sqrt(v0 * v0 + v1 * v1 + v2 * v2)
        heading = speed > 1e-12
        if heading:
            h0, h1, h2 = v0 / speed, v1 / speed, v2 / speed
        else:
            h0, h1, h2 = 1.0, 0.0, 0.0
        s0, s1, s2 = 0.0, 0.0, 0.0
        m0, m1, m2 = 0.0, 0.0, 0.0
        c0, c1, c2 = 0.0, 0.0, 0.0
        weight_sum = 0.0
        is_leader = leader[i] > 0.5
        for q in range(starts[i], starts[i + 1]):
            j = indices[q]
            d0 = position[j, 0] - x0
            d1 = position[j, 1] - x1
            d2 = position[j, 2] - x2
            d0, d1, d2 = minimum_image(d0, d1, d2, periodic, box)
            r_sq = d0 * d0 + d1 * d1 + d2 * d2
            if r_sq >= radius_sq or r_sq == 0.0:
                continue
            r = math.sqrt(r_sq)
            if heading and (d0 * h0 + d1 * h1 + d2 * h2) < cos_fov * r:
                continue
            if r_sq < separation_sq:
                push = separation_sq / r_sq - 1.0
                s0 -= push * d0 / r
                s1 -= push * d1 / r
                s2 -= push * d2 / r
            w = params[LEADER_WEIGHT] if leader[j] > 0.5 else 1.0
            weight_sum += w
            m0 += w * velocity[j, 0]
            m1 += w * velocity[j, 1]
            m2 += w * velocity[j, 2]
            c0 += w * d0
            c1 += w * d1
            c2 += w * d2
        a0, a1, a2, budget = 0.0, 0.0, 0.0, max_accel
        scale = params[W_AVOID] * max_accel
        if scale > 0.0:
            reach = params[LOOKAHEAD] * max(speed, 1e-12)
            u0, u1, u2 = _avoid(x0, x1, x2, h0, h1, h2, reach, params[MARGIN], spheres,
                                planes, boxes, walls, dim)
            a0, a1, a2, budget = _allocate(a0, a1, a2, budget, scale * u0, scale * u1,
                                           scale * u2, priority)
        scale = params[W_SEPARATION] * max_accel
        if scale > 0.0:
            u0, u1, u2 = _clip(s0, s1, s2, 1.0)
            a0, a1, a2, budget = _allocate(a0, a1, a2, budget, scale * u0, scale * u1,
                                           scale * u2, priority)
        if weight_sum > 0.0 and not is_leader:
            scale = params[W_ALIGNMENT] * max_accel
            if scale > 0.0:
                u0, u1, u2 = _clip((m0 / weight_sum - v0) / max_speed,
                                   (m1 / weight_sum - v1) / max_speed,
                                   (m2 / weight_sum - v2) / max_speed, 1.0)
                a0, a1, a2, budget = _allocate(a0, a1, a2, budget, scale * u0, scale * u1,
                                               scale * u2, priority)
            scale = params[W_COHESION] * max_accel
            if scale > 0.0:
                u0, u1, u2 = _clip(c0 / weight_sum / radius, c1 / weight_sum / radius,
                                   c2 / weight_sum / radius, 1.0)
                a0, a1, a2, budget = _allocate(a0, a1, a2, budget, scale * u0, scale * u1,
                                               scale * u2, priority)
        scale = params[W_GOAL] * max_accel
        if scale > 0.0 and goals.shape[0]:
            g0, g1, g2 = _goal_velocity(x0, x1, x2, goals, max_speed, dim, periodic, box)
            if g0 != 0.0 or g1 != 0.0 or g2 != 0.0:
                u0, u1, u2 = _clip((g0 - v0) / max_speed, (g1 - v1) / max_speed,
                                   (g2 - v2) / max_speed, 1.0)
                a0, a1, a2, budget = _allocate(a0, a1, a2, budget, scale * u0, scale * u1,
                                               scale * u2, priority)
        scale = params[W_MIGRATE] * max_accel
        if scale > 0.0:
            u0, u1, u2 = _clip(params[MIGRATE_X] - v0 / max_speed,
                               params[MIGRATE_Y] - v1 / max_speed,
                               params[MIGRATE_Z] - v2 / max_speed, 1.0)
            a0, a1, a2, budget = _allocate(a0, a1, a2, budget, scale * u0, scale * u1,
                                           scale * u2, priority)
        scale = params[W_WANDER] * max_accel
        if scale > 0.0:
            time = t * params[WANDER_RATE]
            u0 = _smooth_random(seed, ids[i], time, 0)
            u1 = _smooth_random(seed, ids[i], time, 1)
            u2 = _smooth_random(seed, ids[i], time, 2) if dim == 3 else 0.0
            u0, u1, u2 = _clip(u0, u1, u2, 1.0)
            a0, a1, a2, budget = _allocate(a0, a1, a2, budget, scale * u0, scale * u1,
                                           scale * u2, priority)
        a0, a1, a2 = _clip(a0, a1, a2, max_accel)
        out[i, 0] += mass[i] * a0
        out[i, 1] += mass[i] * a1
        out[i, 2] += mass[i] * a2


@nb.njit(cache=True)
def _goal_velocity(x0, x1, x2, goals, max_speed, dim, periodic, box):
    """The velocity the goals ask for: toward the nearest seek/arrive goal, away from flee ones.

    ``goals`` rows are ``(x, y, z, kind, radius, strength)``; arrive slows linearly within
    its radius (Reynolds 1999), flee acts only within its radius.
    """
    best = 1e300
    g0, g1, g2 = 0.0, 0.0, 0.0
    f0, f1, f2 = 0.0, 0.0, 0.0
    for k in range(goals.shape[0]):
        d0, d1, d2 = goals[k, 0] - x0, goals[k, 1] - x1, goals[k, 2] - x2
        d0, d1, d2 = minimum_image(d0, d1, d2, periodic, box)
        distance = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        if distance < 1e-12:
            continue
        kind, reach, strength = int(goals[k, 3]), goals[k, 4], goals[k, 5]
        if kind == GOAL_FLEE:
            if distance < reach:
                push = strength * max_speed * (1.0 - distance / reach) / distance
                f0 -= push * d0
                f1 -= push * d1
                f2 -= push * d2
            continue
        if distance < best:
            best = distance
            wanted = strength * max_speed
            if kind == GOAL_ARRIVE and distance < reach:
                wanted *= distance / reach
            g0, g1, g2 = wanted * d0 / distance, wanted * d1 / distance, wanted * d2 / distance
    return g0 + f0, g1 + f1, g2 + f2


@nb.njit(parallel=True, fastmath=False, cache=True)
def vicsek_headings(position, velocity, ids, starts, indices, periodic, box, radius, speed,
                    noise, seed, counter, out):
    """Vicsek 1995: ``θ_i ← arg Σ_{|x_j − x_i| < r} e^{iθ_j} + η (u − ½)`` and ``|v_i| = v``.

    The average includes the particle itself; ``u`` is a counter-based uniform draw from
    ``(seed, id, counter)``. 2-D arrays (n, 2); writes the new velocities into ``out``.
    """
    radius_sq = radius * radius
    for i in nb.prange(position.shape[0]):
        sx = velocity[i, 0]
        sy = velocity[i, 1]
        for q in range(starts[i], starts[i + 1]):
            j = indices[q]
            d0 = position[j, 0] - position[i, 0]
            d1 = position[j, 1] - position[i, 1]
            if periodic[0]:
                d0 = nearest_image(d0, box[0])
            if periodic[1]:
                d1 = nearest_image(d1, box[1])
            if d0 * d0 + d1 * d1 < radius_sq:
                sx += velocity[j, 0]
                sy += velocity[j, 1]
        theta = math.atan2(sy, sx) + noise * (hash_uniform(seed, ids[i], counter, 0) - 0.5)
        out[i, 0] = speed * math.cos(theta)
        out[i, 1] = speed * math.sin(theta)
