"""Arm points, the Table 2 test and capsule clearances, compiled.

``consts`` is (a2, a3, d2, d4) of Table 1 (:func:`arm_constants`); balls are ``centers``
(m, 3) with ``radii`` (m,) already inflated by the link radius.  The kernels that take the
arm or the balls whole take them bundled: :class:`Arm` and :class:`Balls`.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .jit import kernel


class Arm(NamedTuple):
    """The arm as the kernels take it: ``consts`` (a2, a3, d2, d4) of Table 1, m; the lever
    arms ``bounds`` (3, 3) of the exact motion test (row k: how far link k's points can
    travel per radian of joints 1-3, m/rad); the joint limits ``lower``, ``upper`` (3,) rad."""

    consts: np.ndarray
    bounds: np.ndarray
    lower: np.ndarray
    upper: np.ndarray


class Balls(NamedTuple):
    """The obstacle balls as the kernels take them: ``centers`` (m, 3) and ``radii`` (m,),
    m; ``inflated`` (m,), the radii plus the link radius (the Table 2 test's balls); and
    ``link_radius``, m (the clearances' capsules)."""

    centers: np.ndarray
    radii: np.ndarray
    inflated: np.ndarray
    link_radius: float


def make_balls(centers: np.ndarray, radii: np.ndarray, link_radius: float) -> Balls:
    """:class:`Balls` from centres (m, 3), radii (m,) and the link radius, m."""
    centers = np.ascontiguousarray(centers, dtype=float).reshape(-1, 3)
    radii = np.ascontiguousarray(radii, dtype=float).reshape(-1)
    return Balls(centers, radii, radii + float(link_radius), float(link_radius))


@kernel
def arm_points_one(q, consts, out):
    """The four arm points of joints q (3,) into ``out`` (4, 3): base, shoulder-offset end,
    elbow, wrist centre (the closed form of ``arm_points``)."""
    a2, a3, d2, d4 = consts[0], consts[1], consts[2], consts[3]
    c1, s1 = math.cos(q[0]), math.sin(q[0])
    c2, s2 = math.cos(q[1]), math.sin(q[1])
    c23, s23 = math.cos(q[1] + q[2]), math.sin(q[1] + q[2])
    r_e, z_e = a2 * c2, -a2 * s2
    r_w, z_w = r_e + a3 * c23 - d4 * s23, z_e - a3 * s23 - d4 * c23
    sx, sy = -s1 * d2, c1 * d2
    out[0, 0] = 0.0
    out[0, 1] = 0.0
    out[0, 2] = 0.0
    out[1, 0] = sx
    out[1, 1] = sy
    out[1, 2] = 0.0
    out[2, 0] = c1 * r_e + sx
    out[2, 1] = s1 * r_e + sy
    out[2, 2] = z_e
    out[3, 0] = c1 * r_w + sx
    out[3, 1] = s1 * r_w + sy
    out[3, 2] = z_w


@kernel
def end_points(q, consts):
    """The wrist centres (n, 3) of configurations q (n, 3): :func:`arm_points_one`'s last
    point, row by row."""
    out = np.empty((q.shape[0], 3))
    pts = np.empty((4, 3))
    for i in range(q.shape[0]):
        arm_points_one(q[i], consts, pts)
        out[i] = pts[3]
    return out


def offset_trig(offsets):
    """cos and sin of the neighbours' offsets of joint 1, joint 2 and joints 2 + 3, (n, 6):
    the fixed half of the angle addition in :func:`neighbour_points`."""
    d = np.asarray(offsets, dtype=float)
    a = np.stack([d[:, 0], d[:, 1], d[:, 1] + d[:, 2]], axis=1)
    out = np.empty((len(d), 6))
    for n in range(len(d)):
        for k in range(3):
            out[n, 2 * k], out[n, 2 * k + 1] = math.cos(a[n, k]), math.sin(a[n, k])
    return out


@kernel
def neighbour_points(T, trig, consts, out):
    """Arm points (n, 4, 3) of the neighbours T + offsets into ``out``, by angle addition
    from the cosines and sines of T and of the offsets (``trig``, :func:`offset_trig`), as
    ``NeighbourKinematics`` does."""
    a2, a3, d2, d4 = consts[0], consts[1], consts[2], consts[3]
    c1, s1 = math.cos(T[0]), math.sin(T[0])
    c2, s2 = math.cos(T[1]), math.sin(T[1])
    c3, s3 = math.cos(T[1] + T[2]), math.sin(T[1] + T[2])
    for n in range(trig.shape[0]):
        k1, e1, k2, e2, k3, e3 = (
            trig[n, 0],
            trig[n, 1],
            trig[n, 2],
            trig[n, 3],
            trig[n, 4],
            trig[n, 5],
        )
        C1, S1 = c1 * k1 - s1 * e1, s1 * k1 + c1 * e1
        C2, S2 = c2 * k2 - s2 * e2, s2 * k2 + c2 * e2
        C3, S3 = c3 * k3 - s3 * e3, s3 * k3 + c3 * e3
        r_e, z_e = a2 * C2, -a2 * S2
        r_w, z_w = r_e + a3 * C3 - d4 * S3, z_e - a3 * S3 - d4 * C3
        sx, sy = -S1 * d2, C1 * d2
        out[n, 0, 0] = 0.0
        out[n, 0, 1] = 0.0
        out[n, 0, 2] = 0.0
        out[n, 1, 0] = sx
        out[n, 1, 1] = sy
        out[n, 1, 2] = 0.0
        out[n, 2, 0] = C1 * r_e + sx
        out[n, 2, 1] = S1 * r_e + sy
        out[n, 2, 2] = z_e
        out[n, 3, 0] = C1 * r_w + sx
        out[n, 3, 1] = S1 * r_w + sy
        out[n, 3, 2] = z_w


@kernel
def segment_ball_gap(p, q, c):
    """Distance from the segment p -> q (3,) to the point c (3,), m."""
    dx, dy, dz = q[0] - p[0], q[1] - p[1], q[2] - p[2]
    wx, wy, wz = c[0] - p[0], c[1] - p[1], c[2] - p[2]
    dd = dx * dx + dy * dy + dz * dz
    t = (wx * dx + wy * dy + wz * dz) / dd if dd > 0.0 else 0.0
    t = min(max(t, 0.0), 1.0)
    gx, gy, gz = wx - t * dx, wy - t * dy, wz - t * dz
    return math.sqrt(gx * gx + gy * gy + gz * gz)


@kernel
def segment_hits(p, q, centers, radii):
    """Table 2 for the segment p -> q (3,) against the (inflated) balls, in the quadratic
    form of ``repro.world.collision.segment_hits_ball``: a root of a t^2 + b t + c = 0 in
    [0, 1], or the segment inside the ball.  A zero-length segment is a point."""
    dx, dy, dz = q[0] - p[0], q[1] - p[1], q[2] - p[2]
    a = dx * dx + dy * dy + dz * dz
    for j in range(centers.shape[0]):
        wx, wy, wz = p[0] - centers[j, 0], p[1] - centers[j, 1], p[2] - centers[j, 2]
        half_b = wx * dx + wy * dy + wz * dz
        c = wx * wx + wy * wy + wz * wz - radii[j] ** 2
        if a == 0.0:
            if c <= 0.0:
                return True
            continue
        disc = half_b * half_b - a * c
        if disc >= 0.0:
            sq = math.sqrt(disc)
            if (-half_b - sq) / a <= 1.0 and (-half_b + sq) / a >= 0.0:
                return True
    return False


@kernel
def arm_hits(pts, centers, radii):
    """Table 2 for one configuration's arm points (4, 3): does a link segment meet a ball
    inflated by the link radius?"""
    for k in range(3):
        if segment_hits(pts[k], pts[k + 1], centers, radii):
            return True
    return False


@kernel
def config_hits(q, consts, centers, radii):
    """The single-configuration check: Table 2 for joints q (3,)."""
    pts = np.empty((4, 3))
    arm_points_one(q, consts, pts)
    return arm_hits(pts, centers, radii)


@kernel
def arms_hit(pts, centers, radii):
    """Table 2 for many configurations' arm points (n, 4, 3): (n,) bool."""
    out = np.empty(pts.shape[0], dtype=np.bool_)
    for i in range(pts.shape[0]):
        out[i] = arm_hits(pts[i], centers, radii)
    return out


@kernel
def configs_hit(q, consts, centers, radii):
    """Table 2 for many configurations q (n, >= 3): (n,) bool."""
    out = np.empty(q.shape[0], dtype=np.bool_)
    pts = np.empty((4, 3))
    for i in range(q.shape[0]):
        arm_points_one(q[i], consts, pts)
        out[i] = arm_hits(pts, centers, radii)
    return out


@kernel
def pair_clearances(pts, centers, radii, link_radius, out):
    """Capsule-ball clearances (3, m) of arm points (4, 3) into ``out``: the segment's
    distance to the centre, minus the ball's radius (``radii``, not inflated), minus the
    link radius (the order of ``repro.world.collision.pair_clearance``)."""
    for k in range(3):
        for j in range(centers.shape[0]):
            out[k, j] = segment_ball_gap(pts[k], pts[k + 1], centers[j]) - radii[j] - link_radius


@kernel
def any_within(points, n, x, tol2):
    """Is any of the first n points (k, 3) within squared distance ``tol2`` of x (3,)?"""
    for i in range(n):
        dx, dy, dz = points[i, 0] - x[0], points[i, 1] - x[1], points[i, 2] - x[2]
        if dx * dx + dy * dy + dz * dz <= tol2:
            return True
    return False


@kernel
def distance(a, b):
    """|a - b| of two points (3,), m."""
    dx, dy, dz = a[0] - b[0], a[1] - b[1], a[2] - b[2]
    return math.sqrt(dx * dx + dy * dy + dz * dz)


def arm_constants(robot) -> np.ndarray:
    """(a2, a3, d2, d4) of Table 1's structure, m."""
    return np.array([robot.dh[2].a, robot.dh[3].a, robot.dh[1].d, robot.dh[3].d])


@kernel
def path_clearance(path, max_step, arm, balls, prune):
    """The smallest link-ball clearance, m, along the straight joint motions between the
    configurations of ``path`` (n, 3), sampled at most ``max_step`` rad apart in every joint
    (the samples of ``repro.planners.motion.motion_steps``, the start included), for the
    :class:`Arm`; inf without balls.  Not a planning check: a measure of the executed path.

    With ``prune``, only the samples that can hold the minimum are computed: a sample is
    skipped when the lever-arm bound of the exact motion test (link k's points move at most
    sum_i |dq_i| bounds[k, i] from the last computed sample's) puts every clearance of it
    above the smallest found so far by more than :data:`SKIP_MARGIN`.  The same minimum, bit
    for bit, as every sample computed (``prune`` false, the reference): a skipped sample's
    computed clearances are larger than it."""
    m = balls.centers.shape[0]
    best = np.inf
    if m == 0:
        return best
    consts, bounds = arm.consts, arm.bounds
    pts, c, q = np.empty((4, 3)), np.empty((3, m)), np.empty(3)
    anchor, low = np.zeros(3), np.full(3, -np.inf)  # last computed sample, its link minima
    for s in range(path.shape[0]):
        a = path[s]
        if s == 0:
            n, b = 1, a
        else:
            a, b = path[s - 1], path[s]
            span = 0.0
            for i in range(3):
                span = max(span, abs(b[i] - a[i]))
            n = max(1, math.ceil(span / max_step - 1e-9))
        for k in range(1, n + 1):
            t = k / n
            for i in range(3):
                q[i] = a[i] + t * (b[i] - a[i])
            bound = np.inf
            for kk in range(3):
                move = 0.0
                for i in range(3):
                    move += abs(q[i] - anchor[i]) * bounds[kk, i]
                bound = min(bound, low[kk] - move)
            if prune and bound > best + SKIP_MARGIN:
                continue
            arm_points_one(q, consts, pts)
            pair_clearances(pts, balls.centers, balls.radii, balls.link_radius, c)
            anchor[:] = q
            for kk in range(3):
                low[kk] = np.inf
                for j in range(m):
                    low[kk] = min(low[kk], c[kk, j])
                best = min(best, low[kk])
    return best


SKIP_MARGIN = 1e-9
"""m: how far above the smallest clearance found :func:`path_clearance`'s bound must put a
sample to skip it (far above the clearances' rounding errors)."""
