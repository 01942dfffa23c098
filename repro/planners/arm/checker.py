"""The one collision checker of the arm planners: configuration checks and the exact
motion test for sphere models, counted.

A configuration collides when some sphere of the arm's model touches a primitive
(:class:`~repro.world.arm_world.ArmWorld`) or a sphere of another of its links that the
arm's self-collision pairs check (:attr:`~repro.robot.chain.Chain.self_pairs`).  A motion
is Schwarzer, Saha and Latombe's exact adaptive test, with a sphere in place of the PUMA's
link capsules and each self-collision pair a clearance of its own (:mod:`repro.kernels.
chain`): it ends FREE (proved), COLLIDES (a configuration on it
collides) or UNPROVEN (a half shorter than :data:`~repro.planners.motion.MIN_RESOLUTION`
or :data:`~repro.planners.motion.MAX_EVALUATIONS` clearances), and only FREE is accepted.
``checks`` counts configurations whose verdict or clearances were computed,
``motion_checks`` motion validations, ``unproven`` those left UNPROVEN: the same costs, in
the same sense, as :class:`repro.planners.motion.Checker` reports for the PUMA560.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ...kernels import chain as KC
from ...kernels.motion import COLLIDES as COLLIDES_CODE
from ...kernels.motion import FREE as FREE_CODE
from ...world.arm_world import ArmWorld
from ...world.primitives import prims_arrays
from ..motion import COLLIDES, FREE, MAX_EVALUATIONS, MIN_RESOLUTION, UNPROVEN

Array = npt.NDArray[np.float64]

_VERDICTS = {FREE_CODE: FREE, COLLIDES_CODE: COLLIDES}


class ArmChecker:
    """Every collision question an arm planner asks of ``world``, counted in
    :attr:`counts` (checks, motions, unproven motions) by the rule of
    :class:`~repro.planners.motion.CollisionChecker`, which it keeps."""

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
    """The exact adaptive test in numpy, level by level as the kernel: (verdict,
    clearances computed, the ends included)."""
    bounds = world.chain.bounds()
    ca, cb = world.clearances(np.stack([qa, qb]))
    used = 2
    if (ca <= 0).any() or (cb <= 0).any():
        return COLLIDES, used
    a, b, ca, cb = qa[None], qb[None], ca[None], cb[None]
    evaluated = 0
    while True:
        need = np.abs(b - a) @ bounds.T  # (n, spheres)
        open_ = ~np.all(ca + cb > need, axis=1)
        if not open_.any():
            return FREE, used
        a, b, ca, cb = a[open_], b[open_], ca[open_], cb[open_]
        shortest = np.max(np.abs(b - a), axis=1).min()
        if shortest <= MIN_RESOLUTION or evaluated + len(a) > MAX_EVALUATIONS:
            return UNPROVEN, used
        mid = 0.5 * (a + b)
        cm = world.clearances(mid)
        used += len(mid)
        evaluated += len(mid)
        if (cm <= 0).any():
            return COLLIDES, used
        a, b = np.concatenate([a, mid]), np.concatenate([mid, b])
        ca, cb = np.concatenate([ca, cm]), np.concatenate([cm, cb])
