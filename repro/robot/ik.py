"""Position inverse kinematics of the wrist centre (joints 1-3), by bounded least squares.

One routine serves both users: the reach check of scenario validation
(:func:`reach_residual`) and the goal configurations of RRT-Connect
(:func:`goal_configurations`).  Each solve starts from a fixed configuration, so the answers
are deterministic.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator

import numpy as np
import numpy.typing as npt
from scipy.optimize import least_squares

from .kinematics import wrist_centre
from .model import PUMA560, Joints, Robot


def solve_from(
    goal: npt.ArrayLike, starts: Iterable[Joints], robot: Robot = PUMA560
) -> Iterator[tuple[float, Joints]]:
    """For each start configuration (3,), the bounded least-squares solution of
    wrist_centre(q) = goal within Table 1's limits: yields (residual in m, q of shape (3,))."""
    goal = np.asarray(goal, dtype=float)
    lo, hi = robot.lower[:3], robot.upper[:3]
    for x0 in starts:
        sol = least_squares(lambda q: wrist_centre(q, robot) - goal, x0, bounds=(lo, hi))
        yield float(np.linalg.norm(sol.fun)), sol.x


def _grid_starts(fractions: Iterable[tuple[float, float]], robot: Robot) -> Iterator[Joints]:
    """Starts with joint 1 at five points of its range and joints 2, 3 at the given fractions
    of theirs (fractions outer, joint 1 inner)."""
    lo, hi = robot.lower[:3], robot.upper[:3]
    for f2, f3 in fractions:
        for q1 in np.linspace(lo[0], hi[0], 5):
            yield np.array([q1, lo[1] + f2 * (hi[1] - lo[1]), lo[2] + f3 * (hi[2] - lo[2])])


def reach_residual(goal: npt.ArrayLike, robot: Robot = PUMA560) -> tuple[float, Joints]:
    """Distance from ``goal`` to the nearest wrist centre reachable within the joint limits.

    Returns (residual in m, the best joints of shape (3,)); stops at the first exact solve.
    """
    best = (np.inf, np.zeros(3))
    starts = _grid_starts(((f, f) for f in (0.25, 0.5, 0.75)), robot)
    for res, q in solve_from(goal, starts, robot):
        if res < best[0]:
            best = (res, q)
        if res < 1e-9:
            break
    return best


def goal_configurations(
    goal: npt.ArrayLike,
    in_collision: Callable[[Joints], bool],
    robot: Robot = PUMA560,
    tol: float = 1e-4,
) -> npt.NDArray[np.float64]:
    """Distinct collision-free joint solutions (k, 3) whose wrist centre is at ``goal``."""
    found: list[Joints] = []
    fractions = ((f2, f3) for f2 in (0.3, 0.7) for f3 in (0.3, 0.7))
    for res, q in solve_from(goal, _grid_starts(fractions, robot), robot):
        if res > tol or any(np.max(np.abs(q - other)) < 1e-3 for other in found):
            continue
        if not in_collision(q):
            found.append(q)
    return np.array(found).reshape(-1, 3)
