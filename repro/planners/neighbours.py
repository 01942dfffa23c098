"""The neighbour search of Sec. 4.3 steps (4)-(7): the 27 joint combinations around the
current arm joints, those within the limits and out of collision, ranked by the selection
rule of step (7), the first whose motion is free taken."""

from __future__ import annotations

import functools
import itertools
import math

import numpy as np
import numpy.typing as npt

from ..kernels.geometry import neighbour_points, offset_trig
from ..kernels.step import (
    AT_ELBOW,
    AT_LINKS,
    AT_WRIST,
    EQ17,
    MIN_FORCE,
    POTENTIAL,
    SCALAR_ABS,
    SCALAR_SUM,
    Neighbours,
    Rule,
    compiled_step,
    rank_neighbours,
    within,
)
from ..kernels.walk import Lattice
from ..robot.kinematics import is_puma_structure
from ..robot.model import PUMA560, Robot
from ..world.base import World
from .field import Field, potential
from .motion import Checker
from .params import PlannerParams

Array = npt.NDArray[np.float64]

OFFSETS = np.array(list(itertools.product((-1.0, 0.0, 1.0), repeat=3)))
"""Sec. 4.3 step (4): the 27 combinations of (theta_i - lambda, theta_i, theta_i + lambda),
as multiples of lambda, shape (27, 3).  Index 13 is the current configuration."""
CURRENT = 13

RULES = {
    "min_force": MIN_FORCE,
    "eq17": EQ17,
    "potential": POTENTIAL,
    "scalar_sum": SCALAR_SUM,
    "scalar_abs": SCALAR_ABS,
}
"""The selection rules of Sec. 4.3 step (7) by name, as kernel codes."""
FORCE_AT = {"wrist": AT_WRIST, "wrist_elbow": AT_ELBOW, "links": AT_LINKS}
"""Where the rules evaluate the force, by name (``PlannerParams.force_at``), as kernel codes."""

FORCE_DIGITS = 12
"""|F| is compared after rounding to this many significant digits, and ties go to the
lower candidate index, so that a difference in the last bits cannot flip a choice."""


@functools.lru_cache(maxsize=16)
def neighbours_of(step: float) -> Neighbours:
    """The :class:`~repro.kernels.step.Neighbours` of the lattice step lambda (rad): the
    offsets ``step`` x :data:`OFFSETS` and their trigonometry, computed once per step
    (shared and never written: the kernels only read them)."""
    offsets = step * OFFSETS
    return Neighbours(offsets, offset_trig(offsets))


def control_points(arm: Array, force_at: str) -> Array:
    """The control points off the end of candidates' arm points ``arm`` (n, 4, 3) for
    ``force_at``: none, the elbow, or the elbow and the upper arm's and forearm's midpoints
    (n, k, 3)."""
    if force_at == "wrist":
        return arm[:, :0]
    elbow = arm[:, 2:3]
    if force_at == "wrist_elbow":
        return elbow
    upper, fore = 0.5 * (arm[:, 1:2] + elbow), 0.5 * (elbow + arm[:, 3:4])
    return np.concatenate([elbow, upper, fore], axis=1)


def _keys(field_: Field, X: Array, Xg: Array, rule: str) -> Array:
    """Each point's key of X (n, 3) towards Xg ((3,), or (n, 3): a target per point; a
    point that is its own target feels only the repulsion)."""
    if rule == "potential":
        f = field_
        return potential(X, Xg, f.centers, f.radii, f.rho0, f.k_att, f.eta)
    F = field_.forces(X, Xg)
    if rule == "scalar_sum":
        return F[:, 0] + F[:, 1] + F[:, 2]
    if rule == "scalar_abs":
        return np.abs(F[:, 0] + F[:, 1] + F[:, 2])
    return (F * F).sum(axis=1)


def selection_keys(
    field_: Field,
    X: Array,
    x_now: Array,
    Xg: Array,
    rule: str,
    l: float,
    arm: Array | None = None,
    force_at: str = "wrist",
) -> Array:
    """Sec. 4.3 step (7)'s key of each candidate end point X (n, 3), smallest preferred.

    ``min_force``: |F|^2 at the candidate's end point (the literal step 7).
    ``eq17``: the squared distance to the point of Eq. (17), x_now + l F/|F| with F at the
    current end.
    ``potential``: U_att + sum U_rep (Eqs. 6, 12) at the candidate's end point.
    ``scalar_sum`` / ``scalar_abs``: F_x + F_y + F_z (Eq. 15 read as a scalar), signed /
    absolute.
    With ``force_at`` other than the wrist, the control points of the candidates' arm
    points ``arm`` (n, 4, 3) add their repulsion's keys (:func:`control_points`).
    """
    if rule == "eq17":
        f_now = field_.forces(x_now[None, :], Xg)[0]
        norm = math.sqrt(float(f_now @ f_now))
        target = x_now + (l * f_now / norm if norm > 1e-12 else 0.0)
        d = X - target
        return (d * d).sum(axis=1)
    key = _keys(field_, X, Xg, rule)
    if force_at != "wrist" and arm is not None:
        c = control_points(arm, force_at)
        for j in range(c.shape[1]):
            key = key + _keys(field_, c[:, j], c[:, j], rule)
    return key


def select(
    field_: Field,
    X: Array,
    x_now: Array,
    Xg: Array,
    rule: str,
    l: float,
    arm: Array | None = None,
    force_at: str = "wrist",
) -> npt.NDArray[np.intp]:
    """Sec. 4.3 step (7): indices of the candidate end points X (n, 3) in order of preference
    by :func:`selection_keys`.  Keys are rounded to :data:`FORCE_DIGITS` significant digits
    and ties go to the lower index, so that last-bit differences cannot flip a choice."""
    key = selection_keys(field_, X, x_now, Xg, rule, l, arm, force_at)
    top = float(np.abs(key).max())
    scale = 1.0  # a key that is not a positive finite number is not scaled (no overflow)
    if 0.0 < top < math.inf:
        scale = 10.0 ** max(-300, math.floor(math.log10(top)))
    return np.argsort(np.round(key / scale, FORCE_DIGITS), kind="stable")


class NeighbourSearch:
    """Sec. 4.3 steps (4)-(7) on a world: the 27 neighbours of the arm joints, those within
    the limits and out of collision, ranked by the force at their end points.

    The arm points, the limits and the ranking are the compiled kernels
    (:mod:`repro.kernels`); the verdicts are the checker's (:class:`Checker`);
    :func:`select` and :class:`~repro.robot.kinematics.NeighbourKinematics` are their
    reference."""

    def __init__(
        self, world: World, field_: Field, params: PlannerParams, robot: Robot = PUMA560
    ) -> None:
        if not is_puma_structure(robot):
            raise ValueError("NeighbourSearch needs the PUMA560 structure of Table 1")
        self.field = field_
        self.params = params
        self.robot = robot
        self.lower = robot.lower[:3]
        self.upper = robot.upper[:3]
        self.checker = Checker(world, robot)
        self._arm = self.checker.geometry.arm
        self._nb = neighbours_of(float(params.step))
        self.offsets = self._nb.offsets
        self._rule = Rule(
            RULES[params.selection],
            float(params.eq17_step),
            FORCE_DIGITS,
            FORCE_AT[params.force_at],
        )
        self._pts = np.empty((len(OFFSETS), 4, 3))

    def best(self, T: Array, x_now: Array, Xg: Array) -> tuple[Array, Array] | None:
        """The chosen neighbour (joints (3,), end point (3,)), or None when none is valid.

        Candidates are ranked by the selection rule; the first whose motion from T is
        provably free (:class:`~repro.planners.motion.Checker`) is taken, so no step passes
        through an obstacle.  Where the checker has the world's compiled balls the whole
        step is one kernel; otherwise the world decides the verdicts (PyBullet).
        """
        pts, f, checker = self._pts, self.field.arrays, self.checker
        if checker.compiled is not None:
            order = compiled_step(
                T,
                self._nb,
                self._arm,
                checker.compiled,
                f,
                Xg,
                x_now,
                self._rule,
                pts,
                checker.counts,
            )
        else:
            valid = self._valid(T, T + self.offsets, pts)
            order = rank_neighbours(valid, pts, f, Xg, x_now, self._rule)
        if len(order) == 0:
            return None
        pts_T = pts[CURRENT]
        for i in order.tolist():  # the candidate's joints T + offsets[i], made when tried
            q = T + self.offsets[i]
            if i == CURRENT or checker.free(T, q, pts_T, pts[i]):
                return q, pts[i, 3].copy()
        return None

    def lattice(self) -> Lattice | None:
        """What the compiled walk's steps need (:class:`~repro.kernels.walk.Lattice`), when
        the checker has the world's compiled balls; else None."""
        checker = self.checker
        if checker.compiled is None:
            return None
        return Lattice(
            self._nb,
            self._arm,
            checker.compiled,
            checker.geometry,
            checker.memo,
            self.field.arrays,
            self._rule,
        )

    def best_towards(
        self, T: Array, x_now: Array, targets: list[Array]
    ) -> list[tuple[Array, Array] | None]:
        """:meth:`best` from the same joints T towards each of several ``targets``: the
        neighbours' points, verdicts and motion certificates are computed once (each
        motion at most once, when a ranking reaches it), only the ranking per target (the
        same kernel)."""
        cand = T + self.offsets
        pts = np.empty((len(OFFSETS), 4, 3))
        valid = self._valid(T, cand, pts)
        free: dict[int, bool] = {CURRENT: True}
        out: list[tuple[Array, Array] | None] = []
        for Xg in targets:
            choice = None
            for i in rank_neighbours(valid, pts, self.field.arrays, Xg, x_now, self._rule):
                if i not in free:
                    free[i] = self.checker.free(T, cand[i], pts[CURRENT], pts[i])
                if free[i]:
                    choice = (cand[i], pts[i, 3].copy())
                    break
            out.append(choice)
        return out

    def _valid(self, T: Array, cand: Array, pts: Array) -> npt.NDArray[np.bool_]:
        """The neighbours' arm points into ``pts`` and which are out of collision (the
        world's verdicts, counted) and within the limits."""
        neighbour_points(T, self._nb.trig, self._arm.consts, pts)
        valid = ~self.checker.in_collision(cand, pts)
        within(T, self.offsets, self.lower, self.upper, valid)  # clears those outside
        return valid
