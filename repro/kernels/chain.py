"""Any serial arm among exact primitives, compiled: forward kinematics of a chain of
revolute joints (any number), its collision spheres' clearances from boxes, cylinders and
spheres, and the exact adaptive motion test for spheres.

The arm comes as :class:`ChainArrays` (from :func:`repro.robot.chain.Chain`'s joints and
spheres), the obstacles as :class:`Prims`.  The references are numpy:
:meth:`repro.robot.chain.Chain.sphere_centres`, :meth:`repro.world.primitives.PrimitiveSet.
distances` and :func:`repro.planners.motion.certify_reference`; the tests compare them.

The motion test is Schwarzer, Saha and Latombe's, as for the PUMA560
(:mod:`.motion`), with a sphere in place of a link: along the straight joint motion
qa -> qb the centre of sphere s moves at most sum_i |dq_i| L_si, where L_si bounds its
distance from joint i's axis (``bounds``), and a sphere's clearance is 1-Lipschitz in its
centre, so c_s(qa) + c_s(qb) > sum_i |dq_i| L_si for every sphere proves the motion free.
Open halves are split level by level, each level's midpoints computed before any is
inspected, so the number of clearances computed is that of the reference.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .jit import kernel
from .motion import COLLIDES, FREE, UNPROVEN


class ChainArrays(NamedTuple):
    """A serial arm as the kernels take it: the ``base`` transform (4, 4); each joint's
    fixed ``origins`` (dof, 4, 4) and unit ``axes`` (dof, 3); the spheres' link frames
    ``frames`` (m,) int64 (0 the base, k the link of joint k), centres in them ``local``
    (m, 3) and ``radii`` (m,), m; the rate bounds of every clearance ``bounds``
    (m + p, dof), m/rad (the spheres' lever arms, then the self-collision pairs'); the
    joint limits ``lower``, ``upper`` (dof,), rad; and the self-collision ``pairs``
    (p, 2) int64 of sphere indices."""

    base: np.ndarray
    origins: np.ndarray
    axes: np.ndarray
    frames: np.ndarray
    local: np.ndarray
    radii: np.ndarray
    bounds: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    pairs: np.ndarray


class Prims(NamedTuple):
    """Exact obstacles as the kernels take them, by kind: boxes (centres (b, 3), rotations
    (b, 3, 3) with the local axes as columns, half sizes (b, 3)); cylinders (centres,
    rotations, half lengths (c,) along local z, radii (c,)); spheres (centres (s, 3),
    radii (s,)); m."""

    box_c: np.ndarray
    box_r: np.ndarray
    box_h: np.ndarray
    cyl_c: np.ndarray
    cyl_r: np.ndarray
    cyl_h: np.ndarray
    cyl_rad: np.ndarray
    sph_c: np.ndarray
    sph_rad: np.ndarray


@kernel
def chain_frames(q, arm, out):
    """The world frames of the base and of each joint's link at joints q (dof,) into
    ``out`` (dof + 1, 4, 4)."""
    dof = q.shape[0]
    out[0] = arm.base
    rot = np.empty((4, 4))
    tmp = np.empty((4, 4))
    for k in range(dof):
        x, y, z = arm.axes[k, 0], arm.axes[k, 1], arm.axes[k, 2]
        c, s = math.cos(q[k]), math.sin(q[k])
        t = 1.0 - c
        rot[0, 0], rot[0, 1], rot[0, 2] = t * x * x + c, t * x * y - s * z, t * x * z + s * y
        rot[1, 0], rot[1, 1], rot[1, 2] = t * x * y + s * z, t * y * y + c, t * y * z - s * x
        rot[2, 0], rot[2, 1], rot[2, 2] = t * x * z - s * y, t * y * z + s * x, t * z * z + c
        rot[0, 3] = rot[1, 3] = rot[2, 3] = 0.0
        rot[3, 0] = rot[3, 1] = rot[3, 2] = 0.0
        rot[3, 3] = 1.0
        for i in range(4):
            for j in range(4):
                acc = 0.0
                for m in range(4):
                    acc += out[k, i, m] * arm.origins[k, m, j]
                tmp[i, j] = acc
        for i in range(4):
            for j in range(4):
                acc = 0.0
                for m in range(4):
                    acc += tmp[i, m] * rot[m, j]
                out[k + 1, i, j] = acc


@kernel
def sphere_centres(frames, arm, out):
    """The spheres' world centres (m, 3) into ``out`` from the frames of
    :func:`chain_frames`."""
    for s in range(arm.frames.shape[0]):
        f = arm.frames[s]
        for i in range(3):
            out[s, i] = (
                frames[f, i, 0] * arm.local[s, 0]
                + frames[f, i, 1] * arm.local[s, 1]
                + frames[f, i, 2] * arm.local[s, 2]
                + frames[f, i, 3]
            )


@kernel
def nearest(x, y, z, prims):
    """The signed distance of the point (x, y, z) from the nearest primitive, m (inf
    without primitives): the formulas of :meth:`~repro.world.primitives.Primitive.
    distance`."""
    best = np.inf
    for b in range(prims.box_c.shape[0]):
        px, py, pz = x - prims.box_c[b, 0], y - prims.box_c[b, 1], z - prims.box_c[b, 2]
        out2, inside = 0.0, -np.inf
        for i in range(3):
            u = px * prims.box_r[b, 0, i] + py * prims.box_r[b, 1, i] + pz * prims.box_r[b, 2, i]
            d = abs(u) - prims.box_h[b, i]
            if d > 0.0:
                out2 += d * d
            inside = max(inside, d)
        best = min(best, math.sqrt(out2) + min(inside, 0.0))
    for c in range(prims.cyl_c.shape[0]):
        px, py, pz = x - prims.cyl_c[c, 0], y - prims.cyl_c[c, 1], z - prims.cyl_c[c, 2]
        u = px * prims.cyl_r[c, 0, 0] + py * prims.cyl_r[c, 1, 0] + pz * prims.cyl_r[c, 2, 0]
        v = px * prims.cyl_r[c, 0, 1] + py * prims.cyl_r[c, 1, 1] + pz * prims.cyl_r[c, 2, 1]
        w = px * prims.cyl_r[c, 0, 2] + py * prims.cyl_r[c, 1, 2] + pz * prims.cyl_r[c, 2, 2]
        dr = math.hypot(u, v) - prims.cyl_rad[c]
        dz = abs(w) - prims.cyl_h[c]
        out2 = max(dr, 0.0) ** 2 + max(dz, 0.0) ** 2
        best = min(best, math.sqrt(out2) + min(max(dr, dz), 0.0))
    for s in range(prims.sph_c.shape[0]):
        dx, dy, dz = x - prims.sph_c[s, 0], y - prims.sph_c[s, 1], z - prims.sph_c[s, 2]
        best = min(best, math.sqrt(dx * dx + dy * dy + dz * dz) - prims.sph_rad[s])
    return best


@kernel
def pair_gap(centres, arm, t):
    """Self-collision pair t's clearance: its spheres' distance less their radii, m."""
    i, j = arm.pairs[t, 0], arm.pairs[t, 1]
    dx = centres[i, 0] - centres[j, 0]
    dy = centres[i, 1] - centres[j, 1]
    dz = centres[i, 2] - centres[j, 2]
    return math.sqrt(dx * dx + dy * dy + dz * dz) - arm.radii[i] - arm.radii[j]


@kernel
def clearances_one(q, arm, prims, frames, centres, out):
    """Every clearance (m + p,) at joints q into ``out``: each sphere's from the nearest
    primitive, then each self-collision pair's; ``frames`` (dof + 1, 4, 4) and
    ``centres`` (m, 3) are scratch."""
    chain_frames(q, arm, frames)
    sphere_centres(frames, arm, centres)
    m = centres.shape[0]
    for s in range(m):
        out[s] = nearest(centres[s, 0], centres[s, 1], centres[s, 2], prims) - arm.radii[s]
    for t in range(arm.pairs.shape[0]):
        out[m + t] = pair_gap(centres, arm, t)


@kernel
def colliding_one(q, arm, prims, counts):
    """Whether joints q (dof,) collide (some sphere's clearance from the primitives or
    some self-collision pair's is not positive), counted in ``counts[0]``."""
    counts[0] += 1
    frames = np.empty((q.shape[0] + 1, 4, 4))
    centres = np.empty((arm.radii.shape[0], 3))
    chain_frames(q, arm, frames)
    sphere_centres(frames, arm, centres)
    for s in range(centres.shape[0]):
        if nearest(centres[s, 0], centres[s, 1], centres[s, 2], prims) <= arm.radii[s]:
            return True
    for t in range(arm.pairs.shape[0]):
        if pair_gap(centres, arm, t) <= 0.0:
            return True
    return False


@kernel
def colliding_many(Q, arm, prims, counts, out):
    """:func:`colliding_one` for each row of Q (n, dof) into ``out`` (n,)."""
    for i in range(Q.shape[0]):
        out[i] = colliding_one(Q[i], arm, prims, counts)


@kernel
def clearances_many(Q, arm, prims, out):
    """Every clearance (n, m + p) at the configurations Q (n, dof) into ``out``
    (:func:`clearances_one`)."""
    frames = np.empty((Q.shape[1] + 1, 4, 4))
    centres = np.empty((arm.radii.shape[0], 3))
    for i in range(Q.shape[0]):
        clearances_one(Q[i], arm, prims, frames, centres, out[i])


@kernel
def _open(a, b, ca, cb, bounds):
    """Whether the half a -> b is not proved free by its ends' clearances ``ca``, ``cb``."""
    for s in range(bounds.shape[0]):
        need = 0.0
        for i in range(a.shape[0]):
            need += abs(b[i] - a[i]) * bounds[s, i]
        if not ca[s] + cb[s] > need:
            return True
    return False


@kernel
def certify(qa, qb, arm, prims, min_res, max_eval, counts):
    """The exact adaptive test of the straight motion qa -> qb: FREE, COLLIDES or
    UNPROVEN (:mod:`.motion`'s codes), counted (``counts``: checks, motions, unproven).
    Its buffers start at :data:`FIRST_ROWS` halves and double as the bisection needs them,
    up to ``max_eval`` + 2 and at most :data:`MAX_BUFFER` clearances each (a short motion
    allocates little; an arm of very many spheres and pairs is UNPROVEN sooner)."""
    counts[1] += 1
    dof, m = qa.shape[0], arm.bounds.shape[0]  # the clearances: spheres, then pairs
    frames = np.empty((dof + 1, 4, 4))
    centres = np.empty((arm.radii.shape[0], 3))
    most = min(max_eval + 2, max(FIRST_ROWS, MAX_BUFFER // max(m, 1)))
    cap = min(most, FIRST_ROWS)
    A, B = np.empty((cap, dof)), np.empty((cap, dof))
    CA, CB = np.empty((cap, m)), np.empty((cap, m))
    A[0], B[0] = qa, qb
    clearances_one(qa, arm, prims, frames, centres, CA[0])
    clearances_one(qb, arm, prims, frames, centres, CB[0])
    counts[0] += 2
    for s in range(m):
        if CA[0, s] <= 0.0 or CB[0, s] <= 0.0:
            return COLLIDES
    n, used = 1, 0
    NA, NB = np.empty((cap, dof)), np.empty((cap, dof))
    NCA, NCB = np.empty((cap, m)), np.empty((cap, m))
    mid = np.empty(dof)
    cm = np.empty(m)
    while True:
        keep = 0
        shortest = np.inf
        for h in range(n):
            if _open(A[h], B[h], CA[h], CB[h], arm.bounds):
                span = 0.0
                for i in range(dof):
                    span = max(span, abs(B[h, i] - A[h, i]))
                shortest = min(shortest, span)
                A[keep], B[keep], CA[keep], CB[keep] = A[h], B[h], CA[h], CB[h]
                keep += 1
        if keep == 0:
            return FREE
        if shortest <= min_res or used + keep > max_eval or 2 * keep > most:
            counts[2] += 1
            return UNPROVEN
        if 2 * keep > cap:  # the next level's halves need more rows
            cap = min(most, max(2 * cap, 2 * keep))
            A, B = _grown(A, keep, cap), _grown(B, keep, cap)
            CA, CB = _grown(CA, keep, cap), _grown(CB, keep, cap)
            NA, NB = np.empty((cap, dof)), np.empty((cap, dof))
            NCA, NCB = np.empty((cap, m)), np.empty((cap, m))
        hit = False
        for h in range(keep):
            for i in range(dof):
                mid[i] = 0.5 * (A[h, i] + B[h, i])
            clearances_one(mid, arm, prims, frames, centres, cm)
            for s in range(m):
                if cm[s] <= 0.0:
                    hit = True
            NA[h], NB[h], NCA[h], NCB[h] = A[h], mid, CA[h], cm
            NA[keep + h], NB[keep + h], NCA[keep + h], NCB[keep + h] = mid, B[h], cm, CB[h]
        used += keep
        counts[0] += keep
        if hit:
            return COLLIDES
        n = 2 * keep
        A, NA = NA, A
        B, NB = NB, B
        CA, NCA = NCA, CA
        CB, NCB = NCB, CB


FIRST_ROWS = 64
"""The halves :func:`certify`'s buffers hold at first."""
MAX_BUFFER = 1 << 25
"""The most clearances one of :func:`certify`'s four clearance buffers holds (256 MB):
every shipped arm's 20,002 halves fit (the Panda's 749 clearances a configuration: 15
million)."""


@kernel
def _grown(X, rows, cap):
    """A (cap, columns) copy of X holding its first ``rows`` rows."""
    out = np.empty((cap, X.shape[1]))
    out[:rows] = X[:rows]
    return out


@kernel
def frame_origins(Q, arm, frame, out):
    """The world origin of link frame ``frame`` (0 the base, k the link of joint k) at
    each configuration of Q (n, dof) into ``out`` (n, 3): with ``frame`` = k + 1 a point
    that only joints 1..k move."""
    frames = np.empty((Q.shape[1] + 1, 4, 4))
    for i in range(Q.shape[0]):
        chain_frames(Q[i], arm, frames)
        for j in range(3):
            out[i, j] = frames[frame, j, 3]
