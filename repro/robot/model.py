"""The PUMA560 as data: Table 1's modified (Craig) DH rows with their joint limits.

The robot lives here once.  Every other module (kinematics, the URDF generator, the worlds,
the planners) reads :data:`PUMA560`.  Units: metres and radians throughout; Table 1 gives
angles in degrees and lengths in mm.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

Joints = npt.NDArray[np.float64]
"""Joint angles in rad, shape (6,), (3,), (n, 6) or (n, 3)."""
Point = npt.NDArray[np.float64]
"""A point or points in the base frame, m, shape (3,) or (n, 3)."""


@dataclass(frozen=True)
class DHLink:
    """One row of Table 1 (modified DH): alpha_{i-1} [rad], a_{i-1} [m], d_i [m], joint range."""

    alpha: float
    a: float
    d: float
    lower: float
    upper: float


@dataclass(frozen=True)
class Robot:
    """A serial arm described by modified DH rows, one per joint."""

    name: str
    links: tuple[DHLink, ...]

    @property
    def lower(self) -> Joints:
        """Lower joint limits, rad, shape (6,)."""
        return np.array([link.lower for link in self.links])

    @property
    def upper(self) -> Joints:
        """Upper joint limits, rad, shape (6,)."""
        return np.array([link.upper for link in self.links])

    @functools.cached_property
    def reach(self) -> float:
        """Largest distance of the wrist centre from the base origin, m.

        The shoulder offset d2 is perpendicular to the plane of the upper arm and
        forearm, so the reach is sqrt(d2^2 + (a2 + |(a3, d4)|)^2).
        """
        l2, l3, l4 = self.links[1], self.links[2], self.links[3]
        return float(np.hypot(l2.d, l3.a + np.hypot(l4.a, l4.d)))


A2, A3, D2, D4 = 0.4318, 0.02032, 0.14909, 0.43307
"""Table 1's lengths, m: a2 = 431.8 mm, a3 = 20.32 mm, d2 = 149.09 mm, d4 = 433.07 mm."""

_deg = np.deg2rad
PUMA560 = Robot(
    name="puma560",
    links=(
        DHLink(alpha=0.0, a=0.0, d=0.0, lower=_deg(-160), upper=_deg(160)),
        DHLink(alpha=_deg(-90), a=0.0, d=D2, lower=_deg(-225), upper=_deg(45)),
        DHLink(alpha=0.0, a=A2, d=0.0, lower=_deg(-45), upper=_deg(225)),
        DHLink(alpha=_deg(-90), a=A3, d=D4, lower=_deg(-110), upper=_deg(170)),
        DHLink(alpha=_deg(90), a=0.0, d=0.0, lower=_deg(-100), upper=_deg(100)),
        DHLink(alpha=_deg(-90), a=0.0, d=0.0, lower=_deg(-266), upper=_deg(266)),
    ),
)
"""The PUMA560 of Table 1.  The base frame is at the shoulder (d1 = 0)."""


DEFAULT_LINK_RADIUS = 0.05
"""Radius of the links' enveloping cylinders, m (Sec. 3.2; the paper gives no value)."""


def as_batch(q: npt.ArrayLike, n_joints: int) -> tuple[Joints, bool]:
    """Return q as an (n, n_joints) array padded with zeros, and whether q was a single vector."""
    q = np.asarray(q, dtype=float)
    single = q.ndim == 1
    q = np.atleast_2d(q)
    if q.shape[1] > n_joints:
        raise ValueError(f"expected at most {n_joints} joint angles, got {q.shape[1]}")
    if q.shape[1] < n_joints:
        q = np.concatenate([q, np.zeros((q.shape[0], n_joints - q.shape[1]))], axis=1)
    return q, single


def within_limits(q: npt.ArrayLike, robot: Robot = PUMA560, tol: float = 1e-12) -> np.ndarray:
    """True where every joint lies inside Table 1's range (shape () or (n,))."""
    qb, single = as_batch(q, len(robot.links))
    ok = np.all((qb >= robot.lower - tol) & (qb <= robot.upper + tol), axis=1)
    return ok[0] if single else ok


