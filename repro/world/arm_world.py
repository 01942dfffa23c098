"""A serial arm among exact primitives: the world the shipped arms plan in.

The arm is a :class:`~repro.robot.chain.Chain` whose collision model is spheres (a
spherized URDF, :mod:`repro.robot.arms`); the obstacles are MotionBenchMaker's boxes,
cylinders and spheres, exact (:mod:`.primitives`).  A configuration collides when some
sphere's clearance, the signed distance of its centre from the nearest primitive less its
radius, is not positive.  Only the arm against the obstacles is checked: the spherized
models come without a list of the link pairs that may touch, so self-collision is not.

This is the only geometry the arm's planners see for their verdicts; the paper's planners
see the obstacles through their Sec. 3.1 ball cover in the potential only
(:func:`~.primitives.cover_balls`).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..robot.chain import Chain
from .obstacles import Ball
from .primitives import Primitive, PrimitiveSet, cover_balls

Array = npt.NDArray[np.float64]


class ArmWorld:
    """The arm ``chain`` among the exact ``obstacles``."""

    name = "exact primitives"

    def __init__(self, chain: Chain, obstacles: tuple[Primitive, ...]) -> None:
        self.chain = chain
        self.obstacles = tuple(obstacles)
        self.primitives = PrimitiveSet(self.obstacles)
        self.radii = chain.radii

    def sphere_clearances(self, q: npt.ArrayLike) -> Array:
        """Each collision sphere's clearance (n, m) at the configurations ``q`` (n, dof),
        m: the signed distance of its centre from the nearest primitive less its radius."""
        centres = self.chain.sphere_centres(np.atleast_2d(np.asarray(q, dtype=float)))
        n, m = centres.shape[:2]
        return self.primitives.nearest(centres.reshape(-1, 3)).reshape(n, m) - self.radii

    def self_clearances(self, q: npt.ArrayLike) -> Array:
        """Each self-collision pair's clearance (n, p) at the configurations ``q`` (n, dof):
        the distance of its two spheres less their radii, m
        (:attr:`~repro.robot.chain.Chain.self_pairs`)."""
        centres = self.chain.sphere_centres(np.atleast_2d(np.asarray(q, dtype=float)))
        return self.chain.self_clearances(centres)

    def clearances(self, q: npt.ArrayLike) -> Array:
        """Every clearance (n, m + p): the spheres' from the obstacles, then the
        self-collision pairs' (the rows of :meth:`~repro.robot.chain.Chain.bounds`)."""
        return np.hstack([self.sphere_clearances(q), self.self_clearances(q)])

    def clearance(self, q: npt.ArrayLike) -> Array:
        """The arm's clearance (n,) at each configuration, m: from the obstacles and from
        itself (inf with neither obstacles nor self-collision pairs)."""
        every = self.clearances(q)
        if every.shape[1] == 0:
            return np.full(len(every), np.inf)
        return every.min(axis=1)

    def in_collision(self, q: npt.ArrayLike) -> npt.NDArray[np.bool_]:
        """Which configurations (n, dof) collide (n,)."""
        return self.clearance(q) <= 0.0

    def colliding(self, q: npt.ArrayLike) -> bool:
        """Does the one configuration ``q`` (dof,) collide?"""
        return bool(self.clearance(q)[0] <= 0.0)

    def field_balls(self) -> tuple[Ball, ...]:
        """The obstacles as the paper's potential sees them: their Sec. 3.1 ball cover."""
        return tuple(cover_balls(self.obstacles))
