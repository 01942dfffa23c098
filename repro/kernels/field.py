"""The resultant force of Eq. (16), the potential of Eqs. (6) and (12) and the point-APF
path of Sec. 4.2.1, compiled.

The field is :class:`FieldArrays`: ``centers`` (m, 3), ``radii`` (m,) and influence
distances ``rho0`` (m,) with gains ``k_att`` and ``eta`` (:class:`repro.planners.field.Field`).
The operations run in the order of ``Field.force_py`` and ``point_path``, so the point path
is the same to the last bit as the plain-float reference.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .jit import kernel


class FieldArrays(NamedTuple):
    """The potential field of Sec. 4.1 as the kernels take it: the repelling balls'
    ``centers`` (m, 3), ``radii`` (m,) and influence distances ``rho0`` (m,), m, and the
    gains ``k_att`` of Eq. (6) and ``eta`` of Eq. (12)."""

    centers: np.ndarray
    radii: np.ndarray
    rho0: np.ndarray
    k_att: float
    eta: float


@kernel
def force(x, y, z, gx, gy, gz, f):
    """Eq. (16) of the field ``f`` at one point towards the target (gx, gy, gz):
    (fx, fy, fz)."""
    centers, radii, rho0, k_att, eta = f.centers, f.radii, f.rho0, f.k_att, f.eta
    fx, fy, fz = k_att * (gx - x), k_att * (gy - y), k_att * (gz - z)
    for j in range(centers.shape[0]):
        dx, dy, dz = x - centers[j, 0], y - centers[j, 1], z - centers[j, 2]
        dist = math.sqrt(dx * dx + dy * dy + dz * dz)
        rho = max(abs(dist - radii[j]), 1e-12)
        if rho <= rho0[j]:
            mag = eta * (1.0 / rho - 1.0 / rho0[j]) / (rho * rho) / max(dist, 1e-12)
            fx += mag * dx
            fy += mag * dy
            fz += mag * dz
    return fx, fy, fz


@kernel
def potential(x, y, z, gx, gy, gz, f):
    """U_att + sum_i U_rep of Eqs. (6) and (12) of the field ``f`` at one point towards
    (gx, gy, gz) (reference: :func:`repro.planners.field.potential`)."""
    centers, radii, rho0, k_att, eta = f.centers, f.radii, f.rho0, f.k_att, f.eta
    ex, ey, ez = x - gx, y - gy, z - gz
    u = 0.5 * k_att * (ex * ex + ey * ey + ez * ez)
    for j in range(centers.shape[0]):
        dx, dy, dz = x - centers[j, 0], y - centers[j, 1], z - centers[j, 2]
        dist = math.sqrt(dx * dx + dy * dy + dz * dz)
        rho = max(abs(dist - radii[j]), 1e-12)
        if rho <= rho0[j]:
            d = 1.0 / rho - 1.0 / rho0[j]
            u += 0.5 * eta * d * d
    return u


@kernel
def point_path(x, goal, f, l, max_length, max_points):
    """The point APF path of the field ``f`` from x towards goal (Eq. 17 with step l) until
    it reaches the goal (within l), passes ``max_length`` of arc length, or has
    ``max_points`` points.

    Returns (points (max_points + 1, 3), how many are filled, whether the goal was reached).
    """
    pts = np.empty((max_points + 1, 3))
    gx, gy, gz = goal[0], goal[1], goal[2]
    px, py, pz = x[0], x[1], x[2]
    pts[0, 0], pts[0, 1], pts[0, 2] = px, py, pz
    n = 1
    length = 0.0
    while n < max_points and length < max_length:
        ex, ey, ez = px - gx, py - gy, pz - gz
        if math.sqrt(ex * ex + ey * ey + ez * ez) <= l:
            pts[n, 0], pts[n, 1], pts[n, 2] = gx, gy, gz
            return pts, n + 1, True
        fx, fy, fz = force(px, py, pz, gx, gy, gz, f)
        norm = math.sqrt(fx * fx + fy * fy + fz * fz)
        if norm < 1e-12:
            break
        px, py, pz = px + l * fx / norm, py + l * fy / norm, pz + l * fz / norm
        pts[n, 0], pts[n, 1], pts[n, 2] = px, py, pz
        n += 1
        length += l
    return pts, n, False


@kernel
def arc_point(pts, n, s):
    """The length of the polyline of the first n points (k, 3), and its point at arc length
    min(s, length) (the last point when no segment reaches it).  Segment lengths are
    summed in order, so the result does not depend on the Python version's ``sum``."""
    length = 0.0
    for i in range(n - 1):
        dx, dy, dz = pts[i + 1, 0] - pts[i, 0], pts[i + 1, 1] - pts[i, 1], pts[i + 1, 2] - pts[i, 2]
        length += math.sqrt(dx * dx + dy * dy + dz * dz)
    target = min(s, length)
    out = pts[n - 1].copy()
    acc = 0.0
    for i in range(n - 1):
        dx, dy, dz = pts[i + 1, 0] - pts[i, 0], pts[i + 1, 1] - pts[i, 1], pts[i + 1, 2] - pts[i, 2]
        seg = math.sqrt(dx * dx + dy * dy + dz * dz)
        if acc + seg >= target and seg > 0:
            t = (target - acc) / seg
            out[0] = pts[i, 0] + t * dx
            out[1] = pts[i, 1] + t * dy
            out[2] = pts[i, 2] + t * dz
            return length, out
        acc += seg
    return length, out


@kernel
def path_point(x, goal, f, l, max_length, max_points, s):
    """:func:`point_path` and then :func:`arc_point` at ``s`` in one call: (whether the
    goal was reached, the path's length, its point at arc length min(s, length))."""
    pts, n, reached = point_path(x, goal, f, l, max_length, max_points)
    length, point = arc_point(pts, n, s)
    return reached, length, point
