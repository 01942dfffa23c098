"""A* over the lambda-lattice of Sec. 4.3 steps (4)-(6), compiled.

The lattice, its moves and goal nodes are :mod:`.lattice`'s.  Every verdict is the
checker's compiled one (:mod:`.checks`), counted in the checker's ``counts`` array, with
its :class:`~.checks.Geometry` (the arm, the balls and the motion test's limits).

The search keeps dense arrays over the box, a :class:`SearchState`: flags (uint8), g, h
(float64), the move that reached the node (int8), the binary heap (int32) and each node's
slot in it (int32), 26 bytes per node; ``tally`` (int64) holds the search's own counts
(:data:`EXPANDED`, :data:`GENERATED`) and the heap's size, so that the search runs in
chunks (:func:`begin`, then :func:`resume` until it ends) with the same result as one
call.  Imports nothing from the rest of the package.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .checks import clearances, config_free, motion
from .geometry import arm_points_one, distance
from .jit import kernel
from .lattice import CLOSED, COLLIDES, GOAL, KNOWN, MOVES, NONZERO, OPEN, decode, node_config
from .motion import FREE

DTHETA, STEPS, DX = 0, 1, 2
"""Move costs: Eqs. (18)-(19) (in units of lambda), s_sum, Eqs. (20)-(21) (m)."""
FOUND, EXHAUSTED, BUDGET, START_COLLIDES, PAUSED = 0, 1, 2, 3, 4
"""Search outcomes (:data:`PAUSED`: a chunk of expansions done, :func:`resume` goes on)."""
EXPANDED, GENERATED, SIZE = 0, 1, 2
"""Slots of ``tally`` (:data:`SIZE`: the heap's size between chunks)."""
CHUNK = 5_000
"""Expansions per call of :func:`resume`, about 0.1 s on a loaded two-core machine (the
walled-off goal of the tests at Table 3's lambda: 3.3 million in 84 s): between calls
Python runs, so Ctrl-C and SIGTERM stop a long search within a fraction of a second."""
NOT_OPEN = 0xFF ^ OPEN
"""The flags but :data:`~.lattice.OPEN`, as a uint8 mask (``~OPEN`` is negative, which a
plain-Python run, ``NUMBA_DISABLE_JIT=1``, cannot and into uint8)."""


class SearchState(NamedTuple):
    """The search's dense arrays over the box (see the module docstring)."""

    flags: np.ndarray
    g: np.ndarray
    h: np.ndarray
    parent: np.ndarray
    heap: np.ndarray
    pos: np.ndarray
    tally: np.ndarray


@kernel
def before(a, b, g, h):
    """Heap order: smaller f = g + h first, ties to the larger g (the deeper node)."""
    fa, fb = g[a] + h[a], g[b] + h[b]
    if fa != fb:
        return fa < fb
    return g[a] > g[b]


@kernel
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


@kernel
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


@kernel
def node_free(v, pv, geo, flags, counts):
    """The checker's Table 2 verdict on node v (arm points pv), computed once per node."""
    if not flags[v] & KNOWN:
        flags[v] |= KNOWN
        if not config_free(pv, geo.balls, counts):
            flags[v] |= COLLIDES
    return not flags[v] & COLLIDES


@kernel
def expand(u, size, lat, geo, state, counts, cost):
    """Relax the 26 moves from node u; returns the new heap size.  A move is tested (its
    target's verdict, then its motion) only when it would lower the target's g-cost; u's
    clearances are computed once for all its motions."""
    flags, g, h, parent, heap, pos, tally = state
    shape, consts, balls = lat.shape, geo.arm.consts, geo.balls
    m = balls.centers.shape[0]
    qu, qv, pu, pv = np.empty(3), np.empty(3), np.empty((4, 3)), np.empty((4, 3))
    cu, cv = np.empty((3, m)), np.empty((3, m))
    node_config(u, lat, qu)
    arm_points_one(qu, consts, pu)
    clearances(pu, balls, cu, counts)
    s1, s2 = shape[1], shape[2]
    i0, i1, i2 = decode(u, shape)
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
        if not node_free(v, pv, geo, flags, counts):
            continue
        clearances(pv, balls, cv, counts)
        if motion(qu, qv, cu, cv, geo, counts) != FREE:
            continue
        g[v] = gv
        parent[v] = k
        if not flags[v] & OPEN:
            flags[v] |= OPEN
            heap[size], pos[v] = v, size
            size += 1
            tally[GENERATED] += 1
        sift_up(heap, pos, pos[v], g, h)
    return size


@kernel
def begin(start, lat, geo, state, counts):
    """Open node ``start`` of an A* to the nearest :data:`~.lattice.GOAL` node, its verdict
    counted in the checker's ``counts``.  ``g`` must be inf and ``flags`` hold only the goal
    bits.  Returns :data:`PAUSED` (go on with :func:`resume`) or :data:`START_COLLIDES`."""
    flags, g, h, parent, heap, pos, tally = state
    q, pts = np.empty(3), np.empty((4, 3))
    node_config(start, lat, q)
    arm_points_one(q, geo.arm.consts, pts)
    if not node_free(start, pts, geo, flags, counts):
        return START_COLLIDES
    g[start], parent[start], heap[0], pos[start] = 0.0, -1, start, 0
    flags[start] |= OPEN
    tally[GENERATED] += 1
    tally[SIZE] = 1
    return PAUSED


@kernel
def resume(lat, geo, state, counts, cost, max_expansions, chunk):
    """Go on with the A* :func:`begin` started (Dijkstra when h = 0) for at most ``chunk``
    settled nodes, every verdict counted in the checker's ``counts``.  Returns (outcome,
    the goal node reached or -1); :data:`PAUSED` when the chunk is done."""
    flags, g, h, parent, heap, pos, tally = state
    size = tally[SIZE]
    for _ in range(chunk):
        if size == 0:
            return EXHAUSTED, -1
        u = pop(heap, pos, size, g, h)
        size -= 1
        flags[u] = (flags[u] | CLOSED) & NOT_OPEN
        if flags[u] & GOAL:
            return FOUND, u
        if tally[EXPANDED] >= max_expansions:
            return BUDGET, -1
        tally[EXPANDED] += 1
        size = expand(u, size, lat, geo, state, counts, cost)
        tally[SIZE] = size
    return PAUSED, -1


def search(start, lat, geo, state, counts, cost, max_expansions, chunk=CHUNK):
    """A* from node ``start`` (:func:`begin`), then :func:`resume` in chunks of ``chunk``
    settled nodes until it ends (Python runs between chunks: a signal stops it there).
    Returns (outcome, the goal node reached or -1)."""
    if begin(start, lat, geo, state, counts) == START_COLLIDES:
        return START_COLLIDES, -1
    outcome, reached = PAUSED, -1
    while outcome == PAUSED:
        outcome, reached = resume(lat, geo, state, counts, cost, max_expansions, chunk)
    return outcome, reached
