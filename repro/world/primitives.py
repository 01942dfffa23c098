"""Exact obstacle primitives beside the balls: oriented boxes and cylinders, as
MotionBenchMaker's scenes give them (a MoveIt PlanningScene's ``box`` and ``cylinder``),
and the signed distance of points from them, for arms whose collision model is spheres
(:mod:`repro.robot.chain`).  A test holds the distances to PyBullet's on the same shapes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..kernels.chain import Prims
from .obstacles import Ball, Box, box_to_balls

Array = npt.NDArray[np.float64]

KINDS = ("box", "cylinder", "sphere")
MAX_SIZE = 100.0
"""m: the largest dimension and centre coordinate an obstacle may have (a bound on the
ball cover's work; a scene around an arm is a few metres across)."""
"""The primitives: a box of full sizes (x, y, z), a cylinder of (length, radius) along
its local z, a sphere of (radius,)."""


def rotation_of(quat_xyzw: npt.ArrayLike) -> Array:
    """The 3x3 rotation of the unit quaternion (x, y, z, w) (normalised first)."""
    x, y, z, w = np.asarray(quat_xyzw, dtype=float) / np.linalg.norm(quat_xyzw)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def quaternion_of(R: npt.ArrayLike) -> tuple[float, float, float, float]:
    """The unit quaternion (x, y, z, w) of the rotation matrix ``R`` (Shepperd's method:
    from the largest of the four squared components; :func:`rotation_of`'s inverse)."""
    m = np.asarray(R, dtype=float)
    t = np.trace(m)
    cases = [t, m[0, 0], m[1, 1], m[2, 2]]
    i = int(np.argmax(cases))
    if i == 0:
        w = 0.5 * np.sqrt(1.0 + t)
        x, y, z = (
            (m[2, 1] - m[1, 2]) / (4 * w),
            (m[0, 2] - m[2, 0]) / (4 * w),
            (m[1, 0] - m[0, 1]) / (4 * w),
        )
    elif i == 1:
        x = 0.5 * np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        w, y, z = (
            (m[2, 1] - m[1, 2]) / (4 * x),
            (m[0, 1] + m[1, 0]) / (4 * x),
            (m[0, 2] + m[2, 0]) / (4 * x),
        )
    elif i == 2:
        y = 0.5 * np.sqrt(1.0 - m[0, 0] + m[1, 1] - m[2, 2])
        w, x, z = (
            (m[0, 2] - m[2, 0]) / (4 * y),
            (m[0, 1] + m[1, 0]) / (4 * y),
            (m[1, 2] + m[2, 1]) / (4 * y),
        )
    else:
        z = 0.5 * np.sqrt(1.0 - m[0, 0] - m[1, 1] + m[2, 2])
        w, x, y = (
            (m[1, 0] - m[0, 1]) / (4 * z),
            (m[0, 2] + m[2, 0]) / (4 * z),
            (m[1, 2] + m[2, 1]) / (4 * z),
        )
    return float(x), float(y), float(z), float(w)


@dataclass(frozen=True, eq=False)
class Primitive:
    """An obstacle: its ``kind`` (:data:`KINDS`), ``center`` (m), orientation
    ``quat_xyzw`` and ``dims`` (m: a box's full sizes, a cylinder's length and radius, a
    sphere's radius); ``name`` as its scene calls it."""

    kind: str
    center: tuple[float, float, float]
    quat_xyzw: tuple[float, float, float, float]
    dims: tuple[float, ...]
    name: str = ""

    def __post_init__(self) -> None:
        sizes = {"box": 3, "cylinder": 2, "sphere": 1}
        if self.kind not in sizes:
            raise ValueError(f"unknown primitive {self.kind!r}; use one of {', '.join(KINDS)}")
        if len(self.center) != 3 or len(self.quat_xyzw) != 4:
            raise ValueError(f"a {self.kind} has a centre of 3 numbers and a quaternion of 4")
        values = (*self.center, *self.quat_xyzw, *self.dims)
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"a {self.kind}'s centre, quaternion and dimensions must be finite")
        if len(self.dims) != sizes[self.kind] or not all(d > 0 for d in self.dims):
            raise ValueError(f"a {self.kind} has {sizes[self.kind]} positive dimensions")
        if max(self.dims) > MAX_SIZE or max(map(abs, self.center)) > MAX_SIZE:
            raise ValueError(
                f"a {self.kind}'s dimensions and centre are within {MAX_SIZE:g} m (an arm "
                "reaches about a metre)"
            )
        if math.hypot(*self.quat_xyzw) < 1e-9:
            raise ValueError(f"a {self.kind}'s quaternion has no length")

    def distance(self, points: npt.ArrayLike) -> Array:
        """The signed distance (n,) of ``points`` (n, 3) from the surface, m: negative
        inside."""
        p = np.asarray(points, dtype=float).reshape(-1, 3)
        local = (p - np.asarray(self.center)) @ rotation_of(self.quat_xyzw)  # R^T (p - c)
        if self.kind == "sphere":
            return np.linalg.norm(local, axis=1) - self.dims[0]
        if self.kind == "box":
            q = np.abs(local) - np.asarray(self.dims) / 2
            outside = np.linalg.norm(np.maximum(q, 0.0), axis=1)
            return outside + np.minimum(q.max(axis=1), 0.0)
        length, radius = self.dims
        q = np.stack(
            [np.hypot(local[:, 0], local[:, 1]) - radius, np.abs(local[:, 2]) - length / 2], axis=1
        )
        outside = np.linalg.norm(np.maximum(q, 0.0), axis=1)
        return outside + np.minimum(q.max(axis=1), 0.0)


def spheres_clearance(
    primitives: tuple[Primitive, ...], centers: npt.ArrayLike, radii: npt.ArrayLike
) -> float:
    """The smallest gap between spheres (``centers`` (m, 3), ``radii`` (m,)) and the
    primitives, m; negative where one overlaps (inf without primitives)."""
    c = np.asarray(centers, dtype=float).reshape(-1, 3)
    r = np.asarray(radii, dtype=float).reshape(-1)
    if not primitives:
        return float("inf")
    return float(min(np.min(p.distance(c) - r) for p in primitives))


class PrimitiveSet:
    """Primitives grouped by kind as arrays, so that the signed distances of many points
    from all of them are a handful of numpy operations (the same formulas as
    :meth:`Primitive.distance`, which is their reference)."""

    def __init__(self, primitives: tuple[Primitive, ...]) -> None:
        self.primitives = tuple(primitives)
        groups: dict[str, list[Primitive]] = {k: [] for k in KINDS}
        for p in self.primitives:
            groups[p.kind].append(p)
        self._groups = []
        for kind in KINDS:
            ps = groups[kind]
            if not ps:
                continue
            centers = np.array([p.center for p in ps], dtype=float)
            rot = np.array([rotation_of(p.quat_xyzw) for p in ps])  # (k, 3, 3)
            dims = np.array([p.dims for p in ps], dtype=float)
            self._groups.append((kind, centers, rot, dims))

    def __len__(self) -> int:
        return len(self.primitives)

    def distances(self, points: npt.ArrayLike) -> Array:
        """The signed distance (n, k) of each of ``points`` (n, 3) from each primitive
        (grouped by kind, boxes first, then cylinders, then spheres), m."""
        p = np.asarray(points, dtype=float).reshape(-1, 3)
        out = []
        for kind, centers, rot, dims in self._groups:
            # local coordinates R^T (p - c) of every point in every primitive: (n, k, 3)
            local = np.einsum("nkj,kji->nki", p[:, None, :] - centers[None], rot)
            if kind == "sphere":
                out.append(np.linalg.norm(local, axis=2) - dims[None, :, 0])
                continue
            if kind == "box":
                q = np.abs(local) - dims[None] / 2
            else:
                radial = np.hypot(local[..., 0], local[..., 1]) - dims[None, :, 1]
                q = np.stack([radial, np.abs(local[..., 2]) - dims[None, :, 0] / 2], axis=2)
            outside = np.linalg.norm(np.maximum(q, 0.0), axis=2)
            out.append(outside + np.minimum(q.max(axis=2), 0.0))
        if not out:
            return np.full((len(p), 0), np.inf)
        return np.concatenate(out, axis=1)

    def nearest(self, points: npt.ArrayLike) -> Array:
        """The signed distance (n,) of each point from the nearest primitive, m (inf
        without primitives)."""
        d = self.distances(points)
        return d.min(axis=1) if d.shape[1] else np.full(len(d), np.inf)


def cover_balls(primitives: tuple[Primitive, ...]) -> list[Ball]:
    """Sec. 3.1 applied to the primitives, as the paper's planners see obstacles: a box by
    :func:`~.obstacles.box_to_balls`, a cylinder by the balls of its smallest box (its
    diameter across, its length along its axis), a sphere as itself."""
    balls: list[Ball] = []
    for p in primitives:
        if p.kind == "sphere":
            balls.append(Ball(tuple(float(v) for v in p.center), float(p.dims[0])))
            continue
        size = p.dims if p.kind == "box" else (2 * p.dims[1], 2 * p.dims[1], p.dims[0])
        R = rotation_of(p.quat_xyzw)
        box = Box(p.center, tuple(float(s) for s in size), tuple(map(tuple, R.tolist())))
        balls.extend(box_to_balls(box))
    return balls


def prims_arrays(primitives: tuple[Primitive, ...]) -> Prims:
    """The primitives as the compiled kernels take them (:class:`~repro.kernels.chain.
    Prims`)."""

    def group(kind: str, n_dims: int):
        ps = [p for p in primitives if p.kind == kind]
        c = np.array([p.center for p in ps], dtype=float).reshape(-1, 3)
        r = np.array([rotation_of(p.quat_xyzw) for p in ps]).reshape(-1, 3, 3)
        d = np.array([p.dims for p in ps], dtype=float).reshape(-1, n_dims)
        return np.ascontiguousarray(c), np.ascontiguousarray(r), np.ascontiguousarray(d)

    bc, br, bd = group("box", 3)
    cc, cr, cd = group("cylinder", 2)
    sc, _, sd = group("sphere", 1)
    return Prims(
        bc,
        br,
        np.ascontiguousarray(bd / 2),
        cc,
        cr,
        np.ascontiguousarray(cd[:, 0] / 2),
        np.ascontiguousarray(cd[:, 1]),
        sc,
        np.ascontiguousarray(sd[:, 0]),
    )
