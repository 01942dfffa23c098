"""Exact obstacle primitives beside the balls: oriented boxes and cylinders, as
MotionBenchMaker's scenes give them (a MoveIt PlanningScene's ``box`` and ``cylinder``),
and the signed distance of points from them, for arms whose collision model is spheres
(:mod:`repro.robot.chain`).  A test holds the distances to PyBullet's on the same shapes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

Array = npt.NDArray[np.float64]

KINDS = ("box", "cylinder", "sphere")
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
        if len(self.dims) != sizes[self.kind] or not all(d > 0 for d in self.dims):
            raise ValueError(f"a {self.kind} has {sizes[self.kind]} positive dimensions")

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
