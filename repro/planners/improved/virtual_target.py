"""Dynamic virtual target X_gg, Sec. 4.2.1.

Treat the end as a point and plan its APF path (Sec. 4.1, Eq. 17 with step l) from the
current end towards the goal.  When that path is short (it reaches the goal within
``vt_threshold``), X_gg is the goal; otherwise X_gg is a random point of the path, at an arc
length drawn uniformly from [vt_range_min, vt_range_max].  Only the first
max(vt_threshold, vt_range_max) of the path are ever needed, so only that much is traced.
The planner traces it with the compiled :func:`repro.kernels.field.point_path`, whose
reference is :func:`point_path` here (plain floats, the same operations in the same order),
and measures it with :func:`repro.kernels.field.arc_point` (reference: :func:`at_arc_length`
and a sum of ``math.dist``).
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from ...kernels.field import arc_point as compiled_arc_point
from ...kernels.field import path_point as compiled_path_point
from ...kernels.field import point_path as compiled_point_path
from ..field import Field
from ..params import PlannerParams

Array = npt.NDArray[np.float64]

FUSED = True
"""Whether X_gg's path and point come from one kernel call
(:func:`repro.kernels.field.path_point`; False: the two calls, the reference; the tests
compare the two)."""


def point_path(
    x: Array, goal: Array, field_: Field, l: float, max_length: float, max_points: int
) -> tuple[list[tuple[float, float, float]], bool]:
    """The point APF path from x towards goal, traced until it reaches the goal (within l),
    passes ``max_length`` of arc length, or has ``max_points`` points.

    Returns the points (the first is x) and whether the goal was reached.
    """
    g = (float(goal[0]), float(goal[1]), float(goal[2]))
    px, py, pz = float(x[0]), float(x[1]), float(x[2])
    pts = [(px, py, pz)]
    length = 0.0
    while len(pts) < max_points and length < max_length:
        dg = math.dist((px, py, pz), g)
        if dg <= l:
            pts.append(g)
            return pts, True
        fx, fy, fz = field_.force_py(px, py, pz, g)
        norm = math.sqrt(fx * fx + fy * fy + fz * fz)
        if norm < 1e-12:
            break
        px, py, pz = px + l * fx / norm, py + l * fy / norm, pz + l * fz / norm
        pts.append((px, py, pz))
        length += l
    return pts, False


def at_arc_length(pts: list[tuple[float, float, float]], s: float) -> Array:
    """The point at arc length s along the polyline ``pts`` (the last when s is beyond it);
    the reference of :func:`repro.kernels.field.arc_point`."""
    acc = 0.0
    for a, b in zip(pts, pts[1:], strict=False):
        seg = math.dist(a, b)
        if acc + seg >= s and seg > 0:
            t = (s - acc) / seg
            return np.array([a[i] + t * (b[i] - a[i]) for i in range(3)])
        acc += seg
    return np.array(pts[-1])


def virtual_target(
    x: Array, goal: Array, field_: Field, params: PlannerParams, rng: np.random.Generator
) -> Array:
    """X_gg for the current end point x (m)."""
    limit = max(params.vt_threshold, params.vt_range_max)
    step = params.vt_point_step
    x, goal = np.asarray(x, dtype=float), np.asarray(goal, dtype=float)
    if FUSED:  # the draw does not depend on the path: drawn first, path and point in one call
        s = rng.uniform(params.vt_range_min, params.vt_range_max)
        reached, length, point = compiled_path_point(
            x, goal, field_.arrays, step, limit + step, params.vt_max_points, s
        )
    else:
        arr, n, reached = compiled_point_path(
            x, goal, field_.arrays, step, limit + step, params.vt_max_points
        )
        s = rng.uniform(params.vt_range_min, params.vt_range_max)
        length, point = compiled_arc_point(arr, n, s)
    if reached and (length <= params.vt_threshold or s >= length):
        return np.asarray(goal, dtype=float)
    return point
