"""The path as a lattice planner executes it (:class:`Trace`): the lattice joints and end
points of every move so far in buffers a compiled walk can fill, the repeat test of Sec. 4.3 step
(9), and which moves were the jump-out's."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import numpy.typing as npt

from ..kernels.geometry import any_within, arm_points_one
from ..robot.chain import Chain
from ..robot.kinematics import arm_arrays
from ..robot.model import PUMA560

Array = npt.NDArray[np.float64]


class Trace:
    """The path as it is executed: lattice joints (the PUMA560's 3 arm joints, another
    arm's k) and end points (the wrist centre, another arm's control point), and which
    moves were the jump-out's (``jumpout_moves``: the s of each move joints[s-1] ->
    joints[s] added with ``jumpout=True``)."""

    def __init__(
        self,
        robot: Chain = PUMA560,
        point: Callable[[Array], Array] | None = None,
        width: int = 3,
    ) -> None:
        self.robot = robot
        self.point = point
        """The end point of ``width`` lattice joints (None: the PUMA560's wrist centre)."""
        self.joints: list[Array] = []
        self.points: list[Array] = []
        self.jumpout_moves: list[int] = []
        self._q = np.empty((64, width))
        self._pts = np.empty((64, 3))

    def add(self, q: Array, x: Array | None = None, jumpout: bool = False) -> None:
        """Append joints q (3,) and their end point x (when None, the compiled kinematics
        of one configuration, bit for bit the reference :func:`wrist_centre`); ``jumpout``
        marks the move to them as a jump-out move (Sec. 4.2.4)."""
        if jumpout:
            self.jumpout_moves.append(len(self.joints))
        if x is None and self.point is not None:
            x = self.point(np.asarray(q, dtype=float))
        elif x is None:
            pts = np.empty((4, 3))
            arm_points_one(np.ascontiguousarray(q, dtype=float), arm_arrays(self.robot).consts, pts)
            x = pts[3]
        else:
            x = np.array(x, dtype=float)
        n = len(self.points)
        if n == len(self._pts):
            self.grow()
        self._q[n] = q
        self._pts[n] = x
        self.joints.append(np.array(q, dtype=float))
        self.points.append(x)

    def buffers(self) -> tuple[Array, Array]:
        """The rows behind :attr:`joints` and :attr:`points` (capacity, 3): the first
        ``len(joints)`` filled, the rest free for a compiled walk to fill before it calls
        :meth:`filled`."""
        return self._q, self._pts

    def grow(self, rows: int = 0) -> None:
        """Double the capacity of :meth:`buffers` (until it holds ``rows``)."""
        while True:
            self._q = np.concatenate([self._q, np.empty_like(self._q)])
            self._pts = np.concatenate([self._pts, np.empty_like(self._pts)])
            if len(self._q) >= rows:
                return

    def filled(self, n: int) -> None:
        """Take rows up to n of :meth:`buffers`, written by a compiled walk, as executed
        steps (none of them a jump-out move)."""
        self.joints.extend(self._q[len(self.joints) : n])
        self.points.extend(self._pts[len(self.points) : n])

    @property
    def steps(self) -> int:
        """Steps executed so far."""
        return len(self.joints) - 1

    def repeats(self, x: Array, tol: float, window: int = 0) -> bool:
        """Sec. 4.3 step (9): is x within tol of a position passed before (of the last
        ``window`` ones; 0: of all)?  (Compiled; the reference is
        ``((points[-window:] - x) ** 2).sum(axis=1) <= tol ** 2``.)"""
        n = len(self.points)
        first = max(0, n - window) if window > 0 else 0
        return bool(any_within(self._pts[first:], n - first, x, tol * tol))
