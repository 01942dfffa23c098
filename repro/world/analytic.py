"""The numpy world: DH kinematics (Eq. 2) and the Table 2 collision test, batched."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from ..robot.kinematics import arm_points, arm_points_floats, is_puma_structure
from ..robot.model import DEFAULT_LINK_RADIUS, PUMA560, Robot
from .collision import arm_clearance, arm_hits_balls, segments_hit_balls
from .obstacles import Ball, ball_arrays


class AnalyticWorld:
    """The numpy world: DH kinematics and the Table 2 collision test."""

    name = "analytic"

    def __init__(
        self,
        balls: Sequence[Ball],
        link_radius: float = DEFAULT_LINK_RADIUS,
        robot: Robot = PUMA560,
    ) -> None:
        self.balls = tuple(balls)
        self.link_radius = float(link_radius)
        self.robot = robot
        self.centers, self.radii = ball_arrays(self.balls)
        self._inflated = tuple(
            (float(c[0]), float(c[1]), float(c[2]), float(r + self.link_radius) ** 2)
            for c, r in zip(self.centers, self.radii, strict=True)
        )
        self._floats = is_puma_structure(robot)

    def link_points(self, q: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """Base, shoulder-offset end, elbow and wrist centre, m, shape (..., 4, 3)."""
        return arm_points(q, self.robot)

    def in_collision(
        self, q: npt.ArrayLike, points: npt.NDArray[np.float64] | None = None
    ) -> npt.NDArray[np.bool_]:
        """Table 2 verdict for each configuration (``points``: its arm points, if known)."""
        pts = self.link_points(q) if points is None else points
        return arm_hits_balls(pts, self.centers, self.radii, self.link_radius)

    def colliding(self, q: npt.ArrayLike) -> bool:
        """The Table 2 verdict for one configuration, in plain floats (no batch machinery)."""
        if not self._floats:
            return bool(self.in_collision(q))
        p = arm_points_floats(q, self.robot)
        segments = tuple((*p[k], *p[k + 1]) for k in range(3))
        return segments_hit_balls(segments, self._inflated)

    def clearance(self, q: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """Signed distance from the link capsules to the nearest ball surface, m."""
        return arm_clearance(self.link_points(q), self.centers, self.radii, self.link_radius)
