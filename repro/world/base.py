"""What a planner may ask of a world, whichever backend answers.

Two backends answer the same questions, so planners run on either and the two cross-check
each other: :class:`repro.world.analytic.AnalyticWorld` (numpy kinematics, Eq. 2, and the
Table 2 test, batched) and :class:`repro.world.bullet.BulletWorld` (a headless PyBullet
client).  Both take joint configurations of shape (6,), (3,), (n, 6) or (n, 3) (missing
wrist joints are zero) and return per-configuration answers of shape () or (n,).
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
import numpy.typing as npt

from ..kernels.geometry import Balls as KernelBalls
from ..robot.chain import Chain
from .obstacles import Ball


class World(Protocol):
    """What a planner may ask of a world."""

    name: str
    balls: tuple[Ball, ...]
    link_radius: float
    robot: Chain

    def link_points(self, q: npt.ArrayLike) -> npt.NDArray[np.float64]: ...

    def in_collision(self, q: npt.ArrayLike, points=None) -> npt.NDArray[np.bool_]: ...

    def colliding(self, q: npt.ArrayLike) -> bool:
        """The verdict for one configuration, by the backend's fastest single path."""
        ...

    def clearance(self, q: npt.ArrayLike) -> npt.NDArray[np.float64]: ...

    def compiled_balls(self) -> KernelBalls | None:
        """A capability: the balls as the compiled kernels take them, when this world's
        configuration verdicts are exactly the compiled Table 2 test of them (so a checker
        may compute them in its compiled searches); None when they are not (PyBullet)."""
        ...
