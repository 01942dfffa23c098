"""The collision checker of the PUMA560, which every planner on it uses: configuration
checks and exact motion validation, both counted; and :class:`CollisionChecker`, the
protocol it and another arm's checker (:class:`repro.planners.arm.checker.ArmChecker`)
keep, with one counting rule (docs/checker.md).

Motion validation is Schwarzer, Saha and Latombe's exact adaptive test ("Exact collision
checking of robot paths", 2002; IEEE T-RO 2005).  Along the straight joint motion
qa -> qb no point of link k travels farther than sum_i |dq_i| L_ki
(:func:`repro.robot.kinematics.link_sweep_bounds`), so when, for every link k and ball j,
the capsule-to-ball clearances at the two ends satisfy

    c_kj(qa) + c_kj(qb) > sum_i |dq_i| L_ki,

no point of the link can reach the ball in between: the motion is free.  Otherwise the
motion is bisected and both halves are tested the same way (all open halves of one level
in one batch).  The test ends with one of three verdicts: :data:`FREE` (proved),
:data:`COLLIDES` (a configuration on the motion is in collision), or :data:`UNPROVEN` when
a half shorter than :data:`MIN_RESOLUTION` (or :data:`MAX_EVALUATIONS` clearances) still
cannot be decided, as when the motion grazes a ball.  Only :data:`FREE` is accepted, so an
accepted motion is free.  Clearances are the exact capsule distances of the Table 2
geometry on either backend.  The checker runs the test compiled
(:func:`repro.kernels.motion.certify`); :func:`certify` here is its numpy reference.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Protocol, runtime_checkable

import numpy as np
import numpy.typing as npt

from ..kernels import checks as K
from ..kernels.geometry import Balls, arm_points_one
from ..kernels.motion import COLLIDES as COLLIDES_CODE
from ..kernels.motion import FREE as FREE_CODE
from ..kernels.motion import UNPROVEN as UNPROVEN_CODE
from ..robot.kinematics import arm_arrays, arm_points, is_puma_structure
from ..robot.model import PUMA560, Robot
from ..world.base import World
from ..world.collision import pair_clearance
from ..world.obstacles import kernel_balls

Array = npt.NDArray[np.float64]

FREE, COLLIDES, UNPROVEN = "free", "in collision", "not provably free"
"""The three verdicts of a motion validation."""
_VERDICTS = {FREE_CODE: FREE, COLLIDES_CODE: COLLIDES, UNPROVEN_CODE: UNPROVEN}

MIN_RESOLUTION = 1e-9
"""Halves shorter than this in every joint (rad) are not split further: UNPROVEN."""

MAX_EVALUATIONS = 20_000
"""A validation computes at most this many intermediate clearances, then says UNPROVEN."""

MOTION_BACKEND = "analytic"
"""What answers every motion validation, on either backend: the exact capsule clearances of
the Table 2 geometry (PyBullet has no exact swept test)."""


def motion_steps(qa: Array, qb: Array, max_joint_step: float) -> Array:
    """Configurations from qa to qb (exclusive of qa, inclusive of qb), at most
    ``max_joint_step`` apart in every joint, shape (n, len(qa))."""
    n = max(1, math.ceil(float(np.max(np.abs(qb - qa))) / max_joint_step - 1e-9))
    s = np.arange(1, n + 1)[:, None] / n
    return qa + s * (qb - qa)


def certify(
    qa: Array,
    qb: Array,
    ca: Array,
    cb: Array,
    bounds: Array,
    clearances: Callable[[Array], Array],
) -> tuple[str, int]:
    """The exact adaptive test of qa -> qb (3 joints each) given the link-ball clearances
    ``ca``, ``cb`` (3, m) at its ends, the lever arms ``bounds`` (3, 3) and a function giving
    the clearances (n, 3, m) of configurations (n, 3).  Returns (verdict, clearances
    computed)."""
    if (ca <= 0.0).any() or (cb <= 0.0).any():
        return COLLIDES, 0
    a, b, ca, cb = qa[None], qb[None], ca[None], cb[None]
    used = 0
    while True:
        need = np.abs(b - a) @ bounds.T  # (n, 3 links)
        open_ = ~np.all(ca + cb > need[:, :, None], axis=(1, 2))
        if not open_.any():
            return FREE, used
        a, b, ca, cb = a[open_], b[open_], ca[open_], cb[open_]
        if np.max(np.abs(b - a), axis=1).min() <= MIN_RESOLUTION or used + len(a) > MAX_EVALUATIONS:
            return UNPROVEN, used
        mid = 0.5 * (a + b)
        cm = clearances(mid)
        used += len(mid)
        if (cm <= 0.0).any():
            return COLLIDES, used
        a, b = np.concatenate([a, mid]), np.concatenate([mid, b])
        ca, cb = np.concatenate([ca, cm]), np.concatenate([cm, cb])


def _joints3(q: Array) -> Array:
    """The first three joints of q as a contiguous float array (q itself when it is one)."""
    if type(q) is np.ndarray and q.shape == (3,) and q.dtype == np.float64 and q.flags.c_contiguous:
        return q
    return np.ascontiguousarray(q, dtype=float)[:3]


FUSED_MOTION = True
"""Whether :meth:`Checker.motion` looks up or computes the ends' clearances and runs the test
in one kernel (:func:`repro.kernels.checks.motion_memo`; False: three calls, the reference;
the tests compare the two)."""


@runtime_checkable
class CollisionChecker(Protocol):
    """The questions every planner asks of its arm's checker, counted by one rule: a check
    is a configuration whose verdict or clearances were computed, a motion check a motion
    validated, and ``unproven`` counts the motions that ended :data:`UNPROVEN` (only
    :data:`FREE` is accepted).  OMPL's validators, the plug-ins' toolkit and the judges
    ask only these."""

    @property
    def checks(self) -> int: ...

    @property
    def motion_checks(self) -> int: ...

    @property
    def unproven(self) -> int: ...

    def colliding(self, q: Array) -> bool:
        """Does the arm at the configuration ``q`` touch an obstacle?  One check."""
        ...

    def in_collision(self, q: Array) -> npt.NDArray[np.bool_]:
        """The verdicts of configurations (n, joints).  One check each."""
        ...

    def motion(self, qa: Array, qb: Array) -> str:
        """:data:`FREE`, :data:`COLLIDES` or :data:`UNPROVEN` for the straight motion
        qa -> qb.  One motion check, and one check per configuration it computes."""
        ...

    def free(self, qa: Array, qb: Array) -> bool:
        """Is the straight motion qa -> qb provably free (:meth:`motion` is FREE)?"""
        ...


class Checker:
    """Every question a planner asks about collisions on one world of the PUMA560, counted
    (:class:`CollisionChecker`).

    ``checks`` counts configurations whose verdict or clearance was computed (the batches of
    the lattice planners and BQGA count each configuration; a clearance the checker still
    remembers is not computed again and not counted); ``motion_checks`` counts motion
    validations and ``unproven`` those that ended :data:`UNPROVEN`.  These are the
    machine-independent costs every result reports, kept in one array, :attr:`counts`
    (:mod:`repro.kernels.checks`'s slots), that the compiled searches add to directly.

    :attr:`geometry` is the analytic geometry of the world's balls (the motion test's, on
    either backend); :attr:`compiled` the world's compiled balls when the world offers its
    configuration verdicts as the compiled Table 2 test, else None.
    """

    def __init__(self, world: World, robot: Robot = PUMA560) -> None:
        if not is_puma_structure(robot):
            raise ValueError("the checker's compiled motion test needs the PUMA560 structure")
        self.world = world
        self.robot = robot
        balls = kernel_balls(world.balls, world.link_radius)
        self.geometry = K.Geometry(arm_arrays(robot), balls, MIN_RESOLUTION, MAX_EVALUATIONS)
        self.compiled: Balls | None = world.compiled_balls()
        self.counts = K.new_counts()
        self.memo = K.new_memo(len(balls.radii))
        """The clearances of the last :data:`~repro.kernels.checks.MEMO_SLOTS` motion ends
        (:class:`~repro.kernels.checks.Memo`), which the compiled walk shares."""
        self._scratch = (np.empty((4, 3)), np.empty((4, 3)))

    @property
    def checks(self) -> int:
        return int(self.counts[K.CHECKS])

    @property
    def motion_checks(self) -> int:
        return int(self.counts[K.MOTIONS])

    @property
    def unproven(self) -> int:
        return int(self.counts[K.UNPROVEN_MOTIONS])

    def describe(self) -> str:
        """Which geometry answered what, for the result: the world's name for the
        configurations, :data:`MOTION_BACKEND` for the motions."""
        return f"configurations: {self.world.name}; motions: {MOTION_BACKEND} (exact)"

    def forget(self) -> None:
        """Drop the remembered clearances (as at a fresh start)."""
        self.memo.state[:] = 0

    def in_collision(self, q: Array, points: Array | None = None) -> npt.NDArray[np.bool_]:
        """The world's verdicts for configurations (n, 3) (``points``: their arm points)."""
        out = np.asarray(self.world.in_collision(q, points), dtype=bool).reshape(-1)
        self.counts[K.CHECKS] += len(out)
        return out

    def colliding(self, q: Array) -> bool:
        """The world's verdict for one configuration, by its fastest single path."""
        self.counts[K.CHECKS] += 1
        return self.world.colliding(q)

    def clearances(self, q: Array, points: Array | None = None) -> Array:
        """Link-ball clearances (n, 3, m) of configurations (n, 3), m (the numpy reference;
        the motion test itself runs compiled)."""
        pts = arm_points(q, self.robot) if points is None else points
        self.counts[K.CHECKS] += len(pts)
        b = self.geometry.balls
        return pair_clearance(pts, b.centers, b.radii, b.link_radius)

    def _at(self, q: Array, points: Array | None) -> Array:
        """Clearances (3, m) of one configuration, remembered as the compiled
        :func:`~repro.kernels.checks.memo_clearances` remembers them (its reference: keys
        compared by their bytes)."""
        memo = self.memo
        filled, oldest = int(memo.state[0]), int(memo.state[1])
        key = q.tobytes()
        for s in range(filled):
            if memo.keys[s].tobytes() == key:
                return memo.clear[s].copy()
        if points is None:
            points = np.empty((4, 3))
            arm_points_one(q, self.geometry.arm.consts, points)
        c = np.empty((3, len(self.geometry.balls.radii)))
        K.clearances(points, self.geometry.balls, c, self.counts)
        if filled < K.MEMO_SLOTS:
            s, memo.state[0] = filled, filled + 1
        else:
            s, memo.state[1] = oldest, (oldest + 1) % K.MEMO_SLOTS
        memo.keys[s], memo.clear[s] = q, c
        return c

    def motion(
        self, qa: Array, qb: Array, pts_a: Array | None = None, pts_b: Array | None = None
    ) -> str:
        """The verdict on the straight joint motion qa -> qb (arm points of the ends
        optional): :data:`FREE`, :data:`COLLIDES` or :data:`UNPROVEN`."""
        qa, qb = _joints3(qa), _joints3(qb)
        if not FUSED_MOTION:
            ca, cb = self._at(qa, pts_a), self._at(qb, pts_b)
            return _VERDICTS[K.motion(qa, qb, ca, cb, self.geometry, self.counts)]
        code = K.motion_memo(
            qa,
            qb,
            self._scratch[0] if pts_a is None else np.ascontiguousarray(pts_a, dtype=float),
            self._scratch[1] if pts_b is None else np.ascontiguousarray(pts_b, dtype=float),
            pts_a is not None,
            pts_b is not None,
            self.memo,
            self.geometry,
            self.counts,
        )
        return _VERDICTS[code]

    def free(
        self, qa: Array, qb: Array, pts_a: Array | None = None, pts_b: Array | None = None
    ) -> bool:
        """Is the straight joint motion qa -> qb provably free?"""
        return self.motion(qa, qb, pts_a, pts_b) == FREE
