"""The lambda-lattice of Sec. 4.3 steps (4)-(6) as the compiled A* sees it: nodes, moves,
goal nodes and the obstacle-free distance transforms of its heuristics.

The lattice is a :class:`Grid`: node n = (i0 * shape1 + i1) * shape2 + i2 with
0 <= i < shape stands for joints 1-3 q = origin + step * (kmin + i) (the box of lattice
points within the joint limits).  Moves are the 26 non-zero offsets d in {-1, 0, 1}^3
(:data:`MOVES`).  Imports nothing from the rest of the package.
"""

from __future__ import annotations

import itertools
import math
from typing import NamedTuple

import numpy as np

from .jit import kernel

MOVES = np.array([d for d in itertools.product((-1, 0, 1), repeat=3) if any(d)], dtype=np.int64)
"""Sec. 4.3 step (4) less "stay": the 26 moves, shape (26, 3)."""
NONZERO = np.abs(MOVES).sum(axis=1).astype(np.float64)
"""The joints each move changes: its Sum |dtheta_i| in units of lambda."""
KNOWN, COLLIDES, GOAL, OPEN, CLOSED = 1, 2, 4, 8, 16
"""Node flags: verdict computed, in collision, within the goal tolerance, open, settled."""


class Grid(NamedTuple):
    """The lattice q = origin + step * (kmin + i), 0 <= i < shape, of joints 1-3: ``origin``
    (3,) rad, ``step`` rad, ``kmin`` and ``shape`` (3,) int64."""

    origin: np.ndarray
    step: float
    kmin: np.ndarray
    shape: np.ndarray


@kernel
def decode(n, shape):
    """The box indices (i0, i1, i2) of node n."""
    return n // (shape[2] * shape[1]), (n // shape[2]) % shape[1], n % shape[2]


@kernel
def node_config(n, lat, q):
    """Joints 1-3 of node n into q (3,)."""
    i0, i1, i2 = decode(n, lat.shape)
    q[0] = lat.origin[0] + lat.step * (lat.kmin[0] + i0)
    q[1] = lat.origin[1] + lat.step * (lat.kmin[1] + i1)
    q[2] = lat.origin[2] + lat.step * (lat.kmin[2] + i2)


@kernel
def goal_nodes(lat, consts, goal, tol, flags, dist):
    """Mark :data:`GOAL` on the nodes whose wrist centre (:func:`arm_points_one`'s
    expressions, each sine once) is within ``tol`` of ``goal`` (distance <= tol), each
    node's distance to the goal into ``dist``.  Returns the number of goal nodes."""
    origin, step, kmin, shape = lat.origin, lat.step, lat.kmin, lat.shape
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


@kernel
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


@kernel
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
            i0, i1, i2 = decode(n, shape)
            best = out[n]
            for k in range(13):  # the moves before (0, 0, 0) in raster order (after, reversed)
                j0 = i0 + sign * MOVES[k, 0]
                j1 = i1 + sign * MOVES[k, 1]
                j2 = i2 + sign * MOVES[k, 2]
                if 0 <= j0 < shape[0] and 0 <= j1 < s1 and 0 <= j2 < s2:
                    best = min(best, out[(j0 * s1 + j1) * s2 + j2] + 1.0)
            out[n] = best
