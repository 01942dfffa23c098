"""The collision checkers: the PUMA560's (:class:`Checker`, its link capsules) and another
arm's (:class:`ArmChecker`, its spheres and self-collision pairs), which every planner on
that arm uses: configuration checks and exact motion validation, both counted; and
:class:`CollisionChecker`, the protocol both keep, with one counting rule
(docs/checker.md).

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

On another arm a configuration collides when some sphere of the arm's model touches a
primitive (:class:`~repro.world.arm_world.ArmWorld`) or a sphere of another of its links
that the arm's self-collision pairs check (:attr:`~repro.robot.chain.Chain.self_pairs`);
the motion test is the same, a sphere in place of a capsule and each self-collision pair
a clearance of its own (:func:`repro.kernels.chain.certify`, its numpy reference
:func:`certify_reference`), with the same verdicts, limits and counts.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Protocol, runtime_checkable

import numpy as np
import numpy.typing as npt

from ..kernels import chain as KC
from ..kernels import checks as K
from ..kernels.geometry import Balls, arm_points_one
from ..kernels.motion import COLLIDES as COLLIDES_CODE
from ..kernels.motion import FREE as FREE_CODE
from ..kernels.motion import UNPROVEN as UNPROVEN_CODE
from ..robot.chain import Chain
from ..robot.kinematics import arm_arrays, arm_points, is_puma_structure
from ..robot.model import PUMA560
from ..world.arm_world import ArmWorld
from ..world.base import World
from ..world.collision import pair_clearance
from ..world.obstacles import kernel_balls
from ..world.primitives import prims_arrays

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
    """The exact adaptive test of qa -> qb in numpy, level by level as the kernels, for
    either model: given the clearances ``ca``, ``cb`` at its ends (the PUMA560's (3, m),
    link by ball; another arm's (s,), one per sphere and self-collision pair), the lever
    arms ``bounds`` (one row per link or sphere, one column per joint) and a function
    giving the clearances of configurations (n, joints) in the same layout.  Returns
    (verdict, clearances computed)."""
    if (ca <= 0.0).any() or (cb <= 0.0).any():
        return COLLIDES, 0
    a, b, ca, cb = qa[None], qb[None], ca[None], cb[None]
    extra = (1,) * (ca.ndim - 2)  # the PUMA560's balls: one bound per link
    used = 0
    while True:
        need = np.abs(b - a) @ bounds.T  # (n, links or spheres)
        open_ = ~(ca + cb > need.reshape(need.shape + extra)).reshape(len(a), -1).all(axis=1)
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

    def __init__(self, world: World, robot: Chain = PUMA560) -> None:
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


class ArmChecker:
    """Every collision question a planner asks of another arm's ``world``, counted in
    :attr:`counts` (checks, motions, unproven motions) by the rule of
    :class:`CollisionChecker`, which it keeps."""

    def __init__(self, world: ArmWorld) -> None:
        self.world = world
        self.chain = world.chain
        self.arm = world.chain.arrays()
        self.prims = prims_arrays(world.obstacles)
        self.counts = np.zeros(3, dtype=np.int64)

    @property
    def checks(self) -> int:
        return int(self.counts[0])

    @property
    def motion_checks(self) -> int:
        return int(self.counts[1])

    @property
    def unproven(self) -> int:
        return int(self.counts[2])

    def colliding(self, q: npt.ArrayLike) -> bool:
        """Does the configuration ``q`` (dof,) collide?"""
        return bool(
            KC.colliding_one(
                np.ascontiguousarray(q, dtype=float), self.arm, self.prims, self.counts
            )
        )

    def in_collision(self, Q: npt.ArrayLike) -> npt.NDArray[np.bool_]:
        """Which of the configurations ``Q`` (n, dof) collide, (n,)."""
        Q = np.ascontiguousarray(np.atleast_2d(Q), dtype=float)
        out = np.empty(len(Q), dtype=np.bool_)
        KC.colliding_many(Q, self.arm, self.prims, self.counts, out)
        return out

    def motion(self, qa: npt.ArrayLike, qb: npt.ArrayLike) -> str:
        """The verdict on the straight joint motion qa -> qb."""
        code = KC.certify(
            np.ascontiguousarray(qa, dtype=float),
            np.ascontiguousarray(qb, dtype=float),
            self.arm,
            self.prims,
            MIN_RESOLUTION,
            MAX_EVALUATIONS,
            self.counts,
        )
        return _VERDICTS.get(code, UNPROVEN)

    def free(self, qa: npt.ArrayLike, qb: npt.ArrayLike) -> bool:
        """Is the straight joint motion qa -> qb provably free?"""
        return self.motion(qa, qb) == FREE


def certify_reference(world: ArmWorld, qa: Array, qb: Array) -> tuple[str, int]:
    """:func:`certify` on another arm's ``world``: (verdict, clearances computed, the ends
    included)."""
    ca, cb = world.clearances(np.stack([qa, qb]))
    verdict, used = certify(qa, qb, ca, cb, world.chain.bounds(), world.clearances)
    return verdict, used + 2
