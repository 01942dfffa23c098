"""Motion validation: is the straight joint-space motion between two configurations free?

Every planner's steps go through one :class:`MotionValidator`.  A motion is accepted at once
when the clearances at its two ends exceed the sweep bound sum_i |dq_i| L_i
(:func:`repro.robot.kinematics.sweep_arms`: no arm point moves farther than that); otherwise
it is sampled densely and accepted only when every sample's clearance exceeds half the sweep
between samples.  Both tests are sound: an accepted motion is free.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from ..robot.kinematics import sweep_arms
from ..robot.model import PUMA560, Robot
from ..world.base import World
from ..world.collision import arm_clearance
from ..world.obstacles import ball_arrays

Array = npt.NDArray[np.float64]


def motion_steps(qa: Array, qb: Array, max_joint_step: float) -> Array:
    """Configurations from qa to qb (exclusive of qa, inclusive of qb), at most
    ``max_joint_step`` apart in every joint, shape (n, len(qa))."""
    n = max(1, math.ceil(float(np.max(np.abs(qb - qa))) / max_joint_step - 1e-9))
    s = np.arange(1, n + 1)[:, None] / n
    return qa + s * (qb - qa)


MAX_MOTION_SAMPLES = 20000
"""A motion is never split into more samples than this (guards tiny steps)."""


def motion_free(world: World, qa: Array, qb: Array, max_joint_step: float, arms: Array) -> bool:
    """True when the straight joint-space motion qa -> qb provably stays out of collision.

    The motion is sampled at most ``max_joint_step`` apart per joint; between two samples
    any arm point moves at most sum_i |dq_i| L_i / n (:func:`sweep_arms`), so the motion is
    free when every sample's clearance exceeds half that (and the start's is the caller's).
    """
    span = float(np.max(np.abs(qb - qa)))
    step = max(max_joint_step, span / MAX_MOTION_SAMPLES)
    samples = motion_steps(qa, qb, step)
    between = float(np.abs(qb - qa) @ arms) / len(samples)
    clear = np.asarray(world.clearance(np.vstack([qa, samples])), dtype=float).reshape(-1)
    return bool(np.all(clear > 0.5 * between))


class MotionValidator:
    """The motion check every planner uses on one world.

    ``max_joint_step`` is the dense sampling resolution, rad per joint (lambda / 10 for the
    paper's planners).  :meth:`step_free` remembers the clearance of the configuration the
    last accepted step ended at, since the next step starts there.
    """

    def __init__(self, world: World, max_joint_step: float, robot: Robot = PUMA560) -> None:
        self.world = world
        self.dense = max_joint_step
        self.arms = sweep_arms(robot)
        self.centers, self.radii = ball_arrays(world.balls)
        self.link_radius = world.link_radius
        self._clear_at: tuple[Array, float] | None = None  # (joints, clearance)

    def forget(self) -> None:
        """Drop the remembered clearance (as at a fresh start)."""
        self._clear_at = None

    def clearance(self, points: Array) -> Array:
        """Analytic capsule clearance of arm points (..., 4, 3), m."""
        return arm_clearance(points, self.centers, self.radii, self.link_radius)

    def step_free(self, T: Array, q: Array, pts_T: Array, pts_q: Array) -> bool:
        """Is the straight joint motion T -> q free?  Proven at once when the clearances at
        both ends exceed the sweep bound sum_i |dq_i| L_i; else by :meth:`free`."""
        sweep = float(np.abs(q - T) @ self.arms)
        if self._clear_at is None or not np.array_equal(self._clear_at[0], T):
            self._clear_at = (T.copy(), float(self.clearance(pts_T)))
        c_q = float(self.clearance(pts_q))
        ok = self._clear_at[1] + c_q > sweep or self.free(T, q)
        if ok:
            self._clear_at = (q.copy(), c_q)  # the next step starts here
        return ok

    def free(self, qa: Array, qb: Array) -> bool:
        """:func:`motion_free` on this world at this resolution."""
        return motion_free(self.world, qa, qb, self.dense, self.arms)
