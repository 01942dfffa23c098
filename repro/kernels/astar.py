"""A* over the lambda-lattice of Sec. 4.3 steps (4)-(6), compiled.

The lattice is ``lat = (origin, step, kmin, shape)``: node n = (i0 * shape1 + i1) * shape2
+ i2 with 0 <= i < shape stands for joints 1-3 q = origin + step * (kmin + i) (the box of
lattice points within the joint limits).  Moves are the 26 non-zero offsets d in
{-1, 0, 1}^3 (:data:`MOVES`).  The world is ``world = (consts, centers, radii, inflated,
link_radius, bounds, min_res, max_eval)``: the arm constants, the balls (radii, and radii
inflated by the link radius), the lever arms of the exact motion test and its limits.

The search keeps dense arrays over the box, ``state = (flags, g, h, parent, heap, pos,
counts)``: flags (uint8), g, h (float64), the move that reached the node (int8), the binary
heap (int32) and each node's slot in it (int32), 26 bytes per node; ``counts`` (int64)
holds the slots :data:`EXPANDED` ... :data:`UNPROVEN_MOTIONS`.  Imports nothing from the
rest of the package.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from numba import njit

from .geometry import arm_hits, arm_points_one, distance, pair_clearances
from .motion import FREE, UNPROVEN, certify

MOVES = np.array([d for d in itertools.product((-1, 0, 1), repeat=3) if any(d)], dtype=np.int64)
"""Sec. 4.3 step (4) less "stay": the 26 moves, shape (26, 3)."""
NONZERO = np.abs(MOVES).sum(axis=1).astype(np.float64)
"""The joints each move changes: its Sum |dtheta_i| in units of lambda."""
KNOWN, COLLIDES, GOAL, OPEN, CLOSED = 1, 2, 4, 8, 16
"""Node flags: verdict computed, in collision, within the goal tolerance, open, settled."""
DTHETA, STEPS, DX = 0, 1, 2
"""Move costs: Eqs. (18)-(19) (in units of lambda), s_sum, Eqs. (20)-(21) (m)."""
FOUND, EXHAUSTED, BUDGET, START_COLLIDES = 0, 1, 2, 3
EXPANDED, GENERATED, CHECKS, MOTION_CHECKS, UNPROVEN_MOTIONS = 0, 1, 2, 3, 4
"""Search outcomes; slots of ``counts``."""


@njit(cache=True)
def node_config(n, lat, q):
    """Joints 1-3 of node n into q (3,)."""
    origin, step, kmin, shape = lat
    i0, i1, i2 = n // (shape[2] * shape[1]), (n // shape[2]) % shape[1], n % shape[2]
    q[0] = origin[0] + step * (kmin[0] + i0)
    q[1] = origin[1] + step * (kmin[1] + i1)
    q[2] = origin[2] + step * (kmin[2] + i2)


@njit(cache=True)
def goal_nodes(lat, consts, goal, tol, flags, dist):
    """Mark :data:`GOAL` on the nodes whose wrist centre (:func:`arm_points_one`'s
    expressions, each sine once) is within ``tol`` of ``goal`` (distance <= tol), each
    node's distance to the goal into ``dist``.  Returns the number of goal nodes."""
    origin, step, kmin, shape = lat
    a2, a3, d2, d4 = consts[0], consts[1], consts[2], consts[3]
    c1, s1 = np.empty(shape[0]), np.empty(shape[0])
    for i0 in range(shape[0]):
        t = origin[0] + step * (kmin[0] + i0)
        c1[i0], s1[i0] = math.cos(t), math.sin(t)
    r_w, z_w = np.empty((shape[1], shape[2])), np.empty((shape[1], shape[2]))
    for i1 in range(shape[1]):
        t2 = origin[1] + step * (kmin[1] + i1)
        c2, s2 = math.cos(t2), math.sin(t2)
        for i2 in range(shape[2]):
            t23 = t2 + (origin[2] + step * (kmin[2] + i2))
            c23, s23 = math.cos(t23), math.sin(t23)
            r_w[i1, i2] = a2 * c2 + a3 * c23 - d4 * s23
            z_w[i1, i2] = -a2 * s2 - a3 * s23 - d4 * c23
    found, n = 0, 0
    for i0 in range(shape[0]):
        sx, sy = -s1[i0] * d2, c1[i0] * d2
        for i1 in range(shape[1]):
            for i2 in range(shape[2]):
                r = r_w[i1, i2]
                dx = c1[i0] * r + sx - goal[0]
                dy = s1[i0] * r + sy - goal[1]
                dz = z_w[i1, i2] - goal[2]
                d = math.sqrt(dx * dx + dy * dy + dz * dz)
                dist[n] = d
                if d <= tol:
                    flags[n] |= GOAL
                    found += 1
                n += 1
    return found


@njit(cache=True)
def l1_distance(flags, shape, out):
    """The L1 index distance to the nearest :data:`GOAL` node over the whole box,
    obstacles ignored, into ``out`` (inf when there is none): separable, two sweeps of
    d = min(d, d_neighbour + 1) along each axis."""
    for n in range(flags.shape[0]):
        out[n] = 0.0 if flags[n] & GOAL else np.inf
    d = out.reshape((shape[0], shape[1], shape[2]))
    # per axis the forward and backward sweeps, interleaved (updates only lower bounds)
    for i in range(1, shape[0]):
        j = shape[0] - 1 - i
        d[i] = np.minimum(d[i], d[i - 1] + 1.0)
        d[j] = np.minimum(d[j], d[j + 1] + 1.0)
    for i in range(1, shape[1]):
        j = shape[1] - 1 - i
        d[:, i] = np.minimum(d[:, i], d[:, i - 1] + 1.0)
        d[:, j] = np.minimum(d[:, j], d[:, j + 1] + 1.0)
    for i in range(1, shape[2]):
        j = shape[2] - 1 - i
        d[:, :, i] = np.minimum(d[:, :, i], d[:, :, i - 1] + 1.0)
        d[:, :, j] = np.minimum(d[:, :, j], d[:, :, j + 1] + 1.0)


@njit(cache=True)
def before(a, b, g, h):
    """Heap order: smaller f = g + h first, ties to the larger g (the deeper node)."""
    fa, fb = g[a] + h[a], g[b] + h[b]
    if fa != fb:
        return fa < fb
    return g[a] > g[b]


@njit(cache=True)
def sift_up(heap, pos, i, g, h):
    """Move heap slot i up to its place."""
    n = heap[i]
    while i > 0:
        p = (i - 1) // 2
        if not before(n, heap[p], g, h):
            break
        heap[i] = heap[p]
        pos[heap[i]] = i
        i = p
    heap[i] = n
    pos[n] = i


@njit(cache=True)
def pop(heap, pos, size, g, h):
    """Remove and return the heap's first node; ``size`` is the size before."""
    top = heap[0]
    size -= 1
    if size == 0:
        return top
    n = heap[size]
    i = 0
    while True:
        c = 2 * i + 1
        if c >= size:
            break
        if c + 1 < size and before(heap[c + 1], heap[c], g, h):
            c += 1
        if not before(heap[c], n, g, h):
            break
        heap[i] = heap[c]
        pos[heap[i]] = i
        i = c
    heap[i] = n
    pos[n] = i
    return top


@njit(cache=True)
def config_free(v, pv, world, flags, counts):
    """The Table 2 verdict on node v (arm points pv), computed once and counted as one
    configuration check."""
    centers, inflated = world[1], world[3]
    if not flags[v] & KNOWN:
        counts[CHECKS] += 1
        flags[v] |= KNOWN
        if arm_hits(pv, centers, inflated):
            flags[v] |= COLLIDES
    return not flags[v] & COLLIDES


@njit(cache=True)
def ends_decide(qa, qb, ca, cb, bounds):
    """The first level of ``certify`` without its allocations: are the end clearances
    ``ca``, ``cb`` (3, m), all positive, larger in sum than every link's sweep bound?  Then
    ``certify`` returns FREE having computed no clearance."""
    for k in range(3):
        need = 0.0
        for i in range(3):
            need += abs(qb[i] - qa[i]) * bounds[k, i]
        for j in range(ca.shape[1]):
            if ca[k, j] <= 0.0 or cb[k, j] <= 0.0 or not ca[k, j] + cb[k, j] > need:
                return False
    return True


@njit(cache=True)
def linf_distance(flags, shape, out):
    """The L-infinity index distance to the nearest :data:`GOAL` node over the whole box,
    obstacles ignored, into ``out`` (inf when there is none): the two raster passes of the
    chamfer transform with the 3 x 3 x 3 unit mask, exact for this metric (tested)."""
    total, s1, s2 = flags.shape[0], shape[1], shape[2]
    for n in range(total):
        out[n] = 0.0 if flags[n] & GOAL else np.inf
    for sign in (1, -1):
        for t in range(total):
            n = t if sign == 1 else total - 1 - t
            i0, i1, i2 = n // (s1 * s2), (n // s2) % s1, n % s2
            best = out[n]
            for k in range(13):  # the moves before (0, 0, 0) in raster order (after, reversed)
                j0 = i0 + sign * MOVES[k, 0]
                j1 = i1 + sign * MOVES[k, 1]
                j2 = i2 + sign * MOVES[k, 2]
                if 0 <= j0 < shape[0] and 0 <= j1 < s1 and 0 <= j2 < s2:
                    best = min(best, out[(j0 * s1 + j1) * s2 + j2] + 1.0)
            out[n] = best


@njit(cache=True)
def motion_free(qu, qv, cu, pv, cv, world, counts):
    """The checker's exact motion test qu -> qv, counted as the checker counts it: one
    motion check, one check for qv's clearances, one per clearance computed in between."""
    consts, centers, radii, _, link_radius, bounds, min_res, max_eval = world
    pair_clearances(pv, centers, radii, link_radius, cv)
    counts[CHECKS] += 1
    counts[MOTION_CHECKS] += 1
    if ends_decide(qu, qv, cu, cv, bounds):
        return True
    code, used = certify(
        qu, qv, cu, cv, bounds, consts, centers, radii, link_radius, min_res, max_eval
    )
    counts[CHECKS] += used
    if code == UNPROVEN:
        counts[UNPROVEN_MOTIONS] += 1
    return code == FREE


@njit(cache=True)
def expand(u, size, lat, world, state, cost):
    """Relax the 26 moves from node u; returns the new heap size.  A move is tested (its
    target's verdict, then its motion) only when it would lower the target's g-cost."""
    flags, g, h, parent, heap, pos, counts = state
    shape = lat[3]
    consts, centers, radii, link_radius = world[0], world[1], world[2], world[4]
    qu, qv, pu, pv = np.empty(3), np.empty(3), np.empty((4, 3)), np.empty((4, 3))
    cu, cv = np.empty((3, centers.shape[0])), np.empty((3, centers.shape[0]))
    node_config(u, lat, qu)
    arm_points_one(qu, consts, pu)
    pair_clearances(pu, centers, radii, link_radius, cu)
    counts[CHECKS] += 1
    s1, s2 = shape[1], shape[2]
    i0, i1, i2 = u // (s1 * s2), (u // s2) % s1, u % s2
    for k in range(26):
        j0, j1, j2 = i0 + MOVES[k, 0], i1 + MOVES[k, 1], i2 + MOVES[k, 2]
        if j0 < 0 or j1 < 0 or j2 < 0 or j0 >= shape[0] or j1 >= s1 or j2 >= s2:
            continue
        v = (j0 * s1 + j1) * s2 + j2
        if flags[v] & CLOSED:
            continue
        node_config(v, lat, qv)
        arm_points_one(qv, consts, pv)
        if cost == DX:  # Eqs. (20)-(21): the wrist centres' distance, m
            gv = g[u] + distance(pu[3], pv[3])
        else:  # Eqs. (18)-(19) in units of lambda, or one step
            gv = g[u] + (NONZERO[k] if cost == DTHETA else 1.0)
        if flags[v] & OPEN and gv >= g[v]:
            continue
        if not config_free(v, pv, world, flags, counts):
            continue
        if not motion_free(qu, qv, cu, pv, cv, world, counts):
            continue
        g[v] = gv
        parent[v] = k
        if not flags[v] & OPEN:
            flags[v] |= OPEN
            heap[size], pos[v] = v, size
            size += 1
            counts[GENERATED] += 1
        sift_up(heap, pos, pos[v], g, h)
    return size


@njit(cache=True)
def search(start, lat, world, state, cost, max_expansions):
    """A* from node ``start`` to the nearest :data:`GOAL` node (Dijkstra when h = 0).
    ``g`` must be inf and ``flags`` hold only the goal bits.  Returns (outcome, the goal
    node reached or -1)."""
    flags, g, h, parent, heap, pos, counts = state
    q, pts = np.empty(3), np.empty((4, 3))
    node_config(start, lat, q)
    arm_points_one(q, world[0], pts)
    if not config_free(start, pts, world, flags, counts):
        return START_COLLIDES, -1
    g[start], parent[start], heap[0], pos[start] = 0.0, -1, start, 0
    flags[start] |= OPEN
    counts[GENERATED] += 1
    size = 1
    while size > 0:
        u = pop(heap, pos, size, g, h)
        size -= 1
        flags[u] = (flags[u] | CLOSED) & ~OPEN
        if flags[u] & GOAL:
            return FOUND, u
        if counts[EXPANDED] >= max_expansions:
            return BUDGET, -1
        counts[EXPANDED] += 1
        size = expand(u, size, lat, world, state, cost)
    return EXHAUSTED, -1
