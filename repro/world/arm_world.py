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

    def clearance(self, q: npt.ArrayLike) -> Array:
        """The arm's clearance (n,) at each configuration, m (inf without obstacles)."""
        return self.sphere_clearances(q).min(axis=1)

    def in_collision(self, q: npt.ArrayLike) -> npt.NDArray[np.bool_]:
        """Which configurations (n, dof) collide (n,)."""
        return self.clearance(q) <= 0.0

    def colliding(self, q: npt.ArrayLike) -> bool:
        """Does the one configuration ``q`` (dof,) collide?"""
        return bool(self.clearance(q)[0] <= 0.0)

    def field_balls(self) -> tuple[Ball, ...]:
        """The obstacles as the paper's potential sees them: their Sec. 3.1 ball cover."""
        return tuple(cover_balls(self.obstacles))
