"""Obstacle modelling by circumscribed balls, Sec. 3.1.

(i) wrap the obstacle in its smallest box; (ii) if the box's long side is less than
3 times its short side, the box's circumscribed ball is the obstacle; otherwise split the
box by the plane through the midpoint of its long side; (iii) treat each half again;
(iv) keep the centre and radius of every ball.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..kernels.geometry import Balls as KernelBalls
from ..kernels.geometry import make_balls

SPLIT_RATIO = 3.0
"""Sec. 3.1 (ii): a box is split while its long side is at least this many times its short side."""


@dataclass(frozen=True)
class Ball:
    """A spherical obstacle: centre in the base frame (m) and radius (m)."""

    center: tuple[float, float, float]
    radius: float

    @property
    def c(self) -> npt.NDArray[np.float64]:
        """The centre as an array, shape (3,)."""
        return np.asarray(self.center, dtype=float)


@dataclass(frozen=True)
class Box:
    """A box obstacle: centre (m), side lengths (m) along its own axes, and the rotation
    matrix whose columns are those axes in the base frame."""

    center: tuple[float, float, float]
    size: tuple[float, float, float]
    rotation: tuple[tuple[float, float, float], ...] = ((1, 0, 0), (0, 1, 0), (0, 0, 1))

    @property
    def R(self) -> npt.NDArray[np.float64]:
        """The rotation as an array, shape (3, 3)."""
        return np.asarray(self.rotation, dtype=float)

    def corners(self) -> npt.NDArray[np.float64]:
        """The eight corners in the base frame, shape (8, 3)."""
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        local = 0.5 * signs * np.asarray(self.size, dtype=float)
        return np.asarray(self.center, dtype=float) + local @ self.R.T


def ball_arrays(balls: Sequence[Ball]) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """The balls' centres (m, 3) and radii (m,), m: the one place balls become arrays."""
    centers = np.array([b.center for b in balls], dtype=float).reshape(-1, 3)
    radii = np.array([b.radius for b in balls], dtype=float)
    return centers, radii


def kernel_balls(balls: Sequence[Ball], link_radius: float) -> KernelBalls:
    """The balls as the compiled kernels take them (:class:`repro.kernels.geometry.Balls`:
    centres, radii, radii inflated by ``link_radius``, m)."""
    return make_balls(*ball_arrays(balls), link_radius)


def rotation_from_rpy(rpy: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """Rotation for roll, pitch, yaw (rad) about fixed x, y, z: Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = np.asarray(rpy, dtype=float)
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def _circumscribed(center: np.ndarray, size: np.ndarray) -> Ball:
    return Ball(tuple(float(v) for v in center), float(0.5 * np.linalg.norm(size)))


def _halvings(size: np.ndarray) -> int:
    """How many times Sec. 3.1 halves a box of ``size`` along some branch (every part of
    one depth has the same size, so one branch tells)."""
    size = size.copy()
    n = 0
    while size.max() >= SPLIT_RATIO * size.min():
        size[int(np.argmax(size))] /= 2.0
        n += 1
    return n


def box_to_balls(box: Box, max_depth: int = 16) -> list[Ball]:
    """Sec. 3.1 applied to a box: one circumscribed ball, or the balls of its two halves.

    Raises ``ValueError``, naming the box's size as given, when the box is so elongated
    that ``max_depth`` halvings (at most 2**max_depth balls) do not bring every part below
    the ratio of Sec. 3.1 (ii).
    """
    size = np.asarray(box.size, dtype=float)
    if size.min() <= 0 or _halvings(size) > max_depth:
        raise ValueError(
            f"box of size {size.tolist()} needs more than {max_depth} halvings to reach "
            f"a side ratio below {SPLIT_RATIO:g} (Sec. 3.1)"
        )
    return _split(np.asarray(box.center, dtype=float), size, box)


def _split(center: np.ndarray, size: np.ndarray, box: Box) -> list[Ball]:
    if size.max() < SPLIT_RATIO * size.min():
        return [_circumscribed(center, size)]
    axis = int(np.argmax(size))
    half = size.copy()
    half[axis] /= 2.0
    offset = box.R[:, axis] * size[axis] / 4.0
    return _split(center - offset, half, box) + _split(center + offset, half, box)


def points_to_balls(
    points: npt.ArrayLike, rotation: npt.ArrayLike | None = None, max_depth: int = 10
) -> list[Ball]:
    """Sec. 3.1 applied to a point set such as a mesh's vertices, shape (n, 3), m.

    Each step wraps the points in their smallest box with the axes of ``rotation`` (default:
    the base frame's axes), keeps that box's circumscribed ball if it is not elongated, and
    otherwise splits the points by the plane through the middle of the long side and wraps
    each half anew ("the wrapped information of the two parts is released").
    """
    pts = np.atleast_2d(np.asarray(points, dtype=float))
    if pts.shape[0] == 0 or pts.shape[1] != 3:
        raise ValueError("a point set needs shape (n, 3) with n >= 1")
    R = np.eye(3) if rotation is None else np.asarray(rotation, dtype=float)
    local = pts @ R  # coordinates along the box axes
    lo, hi = local.min(axis=0), local.max(axis=0)
    size = hi - lo
    mid = 0.5 * (lo + hi)
    if size.max() < SPLIT_RATIO * size.min() or max_depth <= 0 or pts.shape[0] == 1:
        return [_circumscribed(R @ mid, size)]
    axis = int(np.argmax(size))
    below = local[:, axis] <= mid[axis]
    return points_to_balls(pts[below], R, max_depth - 1) + points_to_balls(
        pts[~below], R, max_depth - 1
    )
