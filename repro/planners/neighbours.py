"""The neighbour search of Sec. 4.3 steps (4)-(7): the joint combinations around the
current lattice joints, those within the limits and out of collision, ranked by the
selection rule of step (7), the first whose motion is free taken.

Two searches keep the same questions (``best``, ``field``, ``checker``, ``lower``,
``upper``), each what its arm's model offers: :class:`NeighbourSearch`, the PUMA560's 27
neighbours of joints 1-3 compiled for Table 1's structure and its link capsules (with the
fused walk and jump-out of :mod:`repro.kernels`), and :class:`ChainSearch`, the 3^k
neighbours of joints 1..k of any serial arm of spheres, steering its control point
(:meth:`~repro.robot.chain.Chain.control_point`).
"""

from __future__ import annotations

import functools
import itertools
import math

import numpy as np
import numpy.typing as npt

from ..kernels import chain as KC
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
from ..robot.chain import Chain
from ..robot.kinematics import is_puma_structure
from ..robot.model import PUMA560
from ..world.base import World
from .field import Field, potential
from .motion import ArmChecker, Checker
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
        self, world: World, field_: Field, params: PlannerParams, robot: Chain = PUMA560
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

    @property
    def fused(self) -> bool:
        """Whether the walk and the jump-out may run fused (the world's compiled balls)."""
        return self.checker.compiled is not None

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


class ChainSearch:
    """Sec. 4.3 steps (4)-(7) on another arm: the 3^k neighbours of the lattice joints
    1..k (the current one among them, the others at :attr:`rest`), those within the
    limits and out of collision, ranked by the selection rule at their control points,
    the first whose motion from the current configuration is free (the checker's exact
    test, :class:`~repro.planners.motion.ArmChecker`).  The field is set by the walk's
    set-up (it needs the start's control point)."""

    fused = False
    """Nothing of this search is fused: its kernels are the chain's, called one by one."""

    def __init__(self, checker: ArmChecker, params: PlannerParams, k: int, start: Array):
        chain = self.chain = checker.chain
        self.checker, self.params, self.k = checker, params, k
        self.field: Field | None = None
        grid = np.array(list(itertools.product((-1.0, 0.0, 1.0), repeat=k)))
        self.offsets = params.step * grid
        self.current = (len(grid) - 1) // 2
        self.lower, self.upper = chain.lower[:k], chain.upper[:k]
        self.rest = np.array(start[k:], dtype=float)
        """The joints off the lattice (their start values, or their goal values after the
        walk's first move)."""

    def full(self, T: Array) -> Array:
        """The configurations of lattice joints T ((k,) or (n, k)) with :attr:`rest`."""
        T = np.asarray(T, dtype=float)
        rest = np.broadcast_to(self.rest, (*T.shape[:-1], len(self.rest)))
        return np.concatenate([T, rest], axis=-1)

    def point(self, q: Array) -> Array:
        """The control point (3,) of the configuration q (dof,) (compiled; the tip, for a
        lattice of every joint, in numpy)."""
        return self.points(np.asarray(q, dtype=float)[None])[0]

    def point_of(self, T: Array) -> Array:
        """The control point (3,) of the lattice joints T (k,)."""
        return self.point(self.full(T))

    def points(self, Q: Array) -> Array:
        """The control points (n, 3) of the configurations Q (n, dof), m."""
        Q = np.ascontiguousarray(Q, dtype=float)
        if self.k >= self.chain.dof:
            return self.chain.control_point(Q, self.k)
        out = np.empty((len(Q), 3))
        KC.frame_origins(Q, self.checker.arm, self.k + 1, out)
        return out

    def path(self, trace, start: Array) -> Array:
        """The configurations (p, dof) of the trace's rows: the start, then each row's
        lattice joints with :attr:`rest`."""
        rows = np.array(trace.joints, dtype=float)
        return np.concatenate([start[None], self.full(rows[1:])]) if len(rows) > 1 else start[None]

    def best(self, T: Array, x: Array, Xg: Array) -> tuple[Array, Array] | None:
        """The chosen neighbour (lattice joints (k,), control point (3,)), or None when
        none is valid."""
        q = self.full(T)
        cand = np.repeat(q[None], len(self.offsets), axis=0)
        cand[:, : self.k] += self.offsets
        lattice = cand[:, : self.k]
        inside = np.all((lattice >= self.lower) & (lattice <= self.upper), axis=1)
        valid = inside.copy()
        valid[inside] = ~self.checker.in_collision(cand[inside])
        X = self.points(cand)
        p = self.params
        for i in select(self.field, X, x, Xg, p.selection, p.eq17_step).tolist():
            if valid[i] and (i == self.current or self.checker.free(q, cand[i])):
                return cand[i, : self.k].copy(), X[i]
        return None

    def bqga_fitness(self, T: Array, Xg: Array, lam: Array) -> Array:
        """|F| at the control point of each displacement ``lam`` (n, k) of T (inf where it
        leaves the limits or collides)."""
        Q = self.full(T + lam)
        fit = np.full(len(lam), np.inf)
        ok = np.all((Q[:, : self.k] >= self.lower) & (Q[:, : self.k] <= self.upper), axis=1)
        ok[ok] = ~self.checker.in_collision(Q[ok])
        if ok.any():
            F = self.field.forces(self.points(Q[ok]), Xg)
            fit[ok] = np.sqrt((F * F).sum(axis=1))
        return fit


REACH_STARTS = 16
"""Starts of the search for the control point's reach (:func:`control_reach`)."""


@functools.lru_cache(maxsize=32)
def control_reach(chain: Chain, k: int) -> float:
    """The control point's greatest distance from joint 1, m (the radius of the workspace
    RRT's samples; for the PUMA560 the ``Chain.reach`` of Table 1's closed form): joint 1
    turns the point about an axis through joint 1, so only joints 2..k change the
    distance; it is maximised over all their angles (their limits aside, as the PUMA's
    closed form) by bounded quasi-Newton descents from :data:`REACH_STARTS` fixed starts,
    the best kept (never below the best start)."""
    arrays = chain.arrays()
    shoulder = chain.shoulder
    frames = np.empty((chain.dof + 1, 4, 4))
    lo, hi = np.full(k - 1, -math.pi), np.full(k - 1, math.pi)

    def negative(x: Array) -> float:
        q = np.zeros(chain.dof)
        q[1:k] = x
        KC.chain_frames(q, arrays, frames)
        point = (frames[-1] @ chain.tip_offset)[:3, 3] if k >= chain.dof else frames[k + 1, :3, 3]
        return -float(np.linalg.norm(point - shoulder))

    if k == 1:
        return -negative(np.zeros(0))
    from scipy.optimize import minimize  # here: importing it costs every command 0.3 s

    starts = lo + (hi - lo) * (np.arange(REACH_STARTS)[:, None] + 0.5) / REACH_STARTS
    best = min(negative(x) for x in starts)
    for x in starts:
        res = minimize(negative, x, method="L-BFGS-B", bounds=list(zip(lo, hi, strict=True)))
        best = min(best, float(res.fun))
    return -best
