"""The analytic world: DH kinematics (Eq. 2) and the Table 2 collision test.

Its verdicts come from the compiled kernels (:mod:`repro.kernels.geometry`); the numpy
functions of :mod:`.collision` and :func:`repro.robot.kinematics.arm_points` are the
reference they are tested against.  Its clearances are numpy (used for reports and tests,
not in planning loops).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from ..kernels.geometry import Balls as KernelBalls
from ..kernels.geometry import arm_constants, arms_hit, config_hits, configs_hit, make_balls
from ..robot.chain import Chain
from ..robot.kinematics import arm_points, is_puma_structure
from ..robot.model import DEFAULT_LINK_RADIUS, PUMA560
from .collision import arm_clearance, arm_hits_balls
from .obstacles import Ball, ball_arrays


class AnalyticWorld:
    """The analytic world: DH kinematics and the Table 2 collision test, compiled."""

    name = "analytic"

    def __init__(
        self,
        balls: Sequence[Ball],
        link_radius: float = DEFAULT_LINK_RADIUS,
        robot: Chain = PUMA560,
    ) -> None:
        self.balls = tuple(balls)
        self.link_radius = float(link_radius)
        self.robot = robot
        self.centers, self.radii = ball_arrays(self.balls)
        self.inflated = self.radii + self.link_radius
        self._compiled = is_puma_structure(robot)
        self._consts = arm_constants(robot)
        self._kernel_balls = make_balls(self.centers, self.radii, self.link_radius)

    def link_points(self, q: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """Base, shoulder-offset end, elbow and wrist centre, m, shape (..., 4, 3)."""
        return arm_points(q, self.robot)

    def in_collision(
        self, q: npt.ArrayLike, points: npt.NDArray[np.float64] | None = None
    ) -> npt.NDArray[np.bool_]:
        """Table 2 verdict for each configuration (``points``: its arm points, if known)."""
        if not self._compiled:
            pts = self.link_points(q) if points is None else points
            return arm_hits_balls(pts, self.centers, self.radii, self.link_radius)
        if points is not None:
            pts = np.asarray(points, dtype=float)
            single = pts.ndim == 2
            out = arms_hit(pts.reshape(-1, 4, 3), self.centers, self.inflated)
        else:
            qa = np.asarray(q, dtype=float)
            single = qa.ndim == 1
            out = configs_hit(
                np.atleast_2d(qa)[:, :3].copy(), self._consts, self.centers, self.inflated
            )
        return out[0] if single else out

    def colliding(self, q: npt.ArrayLike) -> bool:
        """The Table 2 verdict for one configuration (compiled, no batch machinery)."""
        if not self._compiled:
            return bool(self.in_collision(q))
        return bool(
            config_hits(np.asarray(q, dtype=float), self._consts, self.centers, self.inflated)
        )

    def clearance(self, q: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """Signed distance from the link capsules to the nearest ball surface, m."""
        return arm_clearance(self.link_points(q), self.centers, self.radii, self.link_radius)

    def compiled_balls(self) -> KernelBalls | None:
        """The balls for the compiled Table 2 test, which is this world's verdict, unless a
        subclass answers :meth:`in_collision` itself or the arm is not Table 1's
        structure."""
        own = type(self).in_collision is AnalyticWorld.in_collision
        return self._kernel_balls if own and self._compiled else None
