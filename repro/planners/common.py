"""Pieces both planners share: the neighbour search of Sec. 4.3 steps (4)-(7), the field,
the dense motion check, and the result record with the metrics of Eqs. (18)-(21)."""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from ..collision import arm_clearance
from ..kinematics import PUMA560, NeighbourKinematics, Robot, wrist_centre
from ..obstacles import Ball
from ..params import PlannerParams
from ..potential import influence_distances

Array = npt.NDArray[np.float64]

OFFSETS = np.array(list(itertools.product((-1.0, 0.0, 1.0), repeat=3)))
"""Sec. 4.3 step (4): the 27 combinations of (theta_i - lambda, theta_i, theta_i + lambda),
as multiples of lambda, shape (27, 3).  Index 13 is the current configuration."""
CURRENT = 13

FORCE_DIGITS = 12
"""|F| is compared after rounding to this many significant digits, and ties go to the
lower candidate index, so that a difference in the last bits cannot flip a choice."""


class Field:
    """The obstacles as the potential sees them: balls plus any invisible obstacle, with
    their influence distances rho0_i = b r_i (Sec. 4.2.2)."""

    def __init__(self, balls: tuple[Ball, ...], params: PlannerParams, invisible: Ball | None):
        extra = (invisible,) if invisible is not None else ()
        every = tuple(balls) + extra
        self.centers = np.array([b.center for b in every], dtype=float).reshape(-1, 3)
        self.radii = np.array([b.radius for b in every], dtype=float)
        self.rho0 = influence_distances(self.radii, params.b)
        self.inv_rho0 = 1.0 / self.rho0
        self.k_att = params.k_att
        self.eta = params.eta
        # plain-float copies for the one-point-at-a-time path of Sec. 4.2.1
        self._py = [
            (float(c[0]), float(c[1]), float(c[2]), float(r), float(r0))
            for c, r, r0 in zip(self.centers, self.radii, self.rho0, strict=True)
        ]

    def forces(self, X: Array, Xg: Array) -> Array:
        """Resultant force vectors at points X (n, 3) for target Xg (3,), Eq. (16)."""
        F = self.k_att * (Xg - X)
        if len(self.radii):
            diff = X[:, None, :] - self.centers  # (n, m, 3)
            dist = np.sqrt((diff * diff).sum(axis=2))
            rho = np.maximum(np.abs(dist - self.radii), 1e-12)
            w = (self.eta * (1.0 / rho - self.inv_rho0) / (rho * rho)) / np.maximum(dist, 1e-12)
            w[rho > self.rho0] = 0.0
            F += (w[:, None, :] @ diff)[:, 0, :]
        return F

    def force_py(self, x: float, y: float, z: float, g: tuple[float, float, float]):
        """The same resultant at one point in plain floats (fast for one point)."""
        k = self.k_att
        fx, fy, fz = k * (g[0] - x), k * (g[1] - y), k * (g[2] - z)
        eta = self.eta
        for cx, cy, cz, r, r0 in self._py:
            dx, dy, dz = x - cx, y - cy, z - cz
            dist = math.sqrt(dx * dx + dy * dy + dz * dz)
            rho = max(abs(dist - r), 1e-12)
            if rho <= r0:
                mag = eta * (1.0 / rho - 1.0 / r0) / (rho * rho) / max(dist, 1e-12)
                fx += mag * dx
                fy += mag * dy
                fz += mag * dz
        return fx, fy, fz


def select(
    field_: Field, X: Array, x_now: Array, Xg: Array, rule: str, l: float
) -> npt.NDArray[np.intp]:
    """Sec. 4.3 step (7): indices of the candidate end points X (n, 3) in order of preference.

    ``min_force``: smallest |F| at the candidate's end point (the literal step 7).
    ``eq17``: nearest to the point of Eq. (17), x_now + l F/|F| with F at the current end.
    Keys are rounded to :data:`FORCE_DIGITS` significant digits and ties go to the lower
    index, so that last-bit differences cannot flip a choice.
    """
    if rule == "min_force":
        F = field_.forces(X, Xg)
        key = (F * F).sum(axis=1)
    else:
        f_now = field_.forces(x_now[None, :], Xg)[0]
        norm = math.sqrt(float(f_now @ f_now))
        target = x_now + (l * f_now / norm if norm > 1e-12 else 0.0)
        d = X - target
        key = (d * d).sum(axis=1)
    top = float(key.max())
    scale = 10.0 ** math.floor(math.log10(top)) if top > 0 else 1.0
    return np.argsort(np.round(key / scale, FORCE_DIGITS), kind="stable")


def motion_steps(qa: Array, qb: Array, max_joint_step: float) -> Array:
    """Configurations from qa to qb (exclusive of qa, inclusive of qb), at most
    ``max_joint_step`` apart in every joint, shape (n, len(qa))."""
    n = max(1, math.ceil(float(np.max(np.abs(qb - qa))) / max_joint_step - 1e-9))
    s = np.arange(1, n + 1)[:, None] / n
    return qa + s * (qb - qa)


def sweep_arms(robot: Robot = PUMA560) -> Array:
    """Upper bounds L_i on the distance of any arm point from the axes of joints 1, 2 and 3,
    m: turning joint i by phi moves a point of the arm at most |phi| L_i (Table 1's
    structure: joint 1's axis passes through the base, joint 2's through the shoulder-offset
    end, joint 3's through the elbow)."""
    forearm = float(np.hypot(robot.links[3].a, robot.links[3].d))
    return np.array([robot.reach, robot.links[2].a + forearm, forearm])


MAX_MOTION_SAMPLES = 20000
"""A motion is never split into more samples than this (guards tiny steps)."""


def motion_free(world, qa: Array, qb: Array, max_joint_step: float, arms: Array) -> bool:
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


class Trace:
    """The path as it is executed: joints (3 arm joints) and wrist-centre points."""

    def __init__(self, robot: Robot = PUMA560) -> None:
        self.robot = robot
        self.joints: list[Array] = []
        self.points: list[Array] = []
        self._pts = np.empty((64, 3))

    def add(self, q: Array, x: Array | None = None) -> None:
        x = wrist_centre(q, self.robot) if x is None else np.array(x, dtype=float)
        n = len(self.points)
        if n == len(self._pts):
            self._pts = np.concatenate([self._pts, np.empty_like(self._pts)])
        self._pts[n] = x
        self.joints.append(np.array(q, dtype=float))
        self.points.append(x)

    @property
    def steps(self) -> int:
        """Steps executed so far."""
        return len(self.joints) - 1

    def repeats(self, x: Array, tol: float) -> bool:
        """Sec. 4.3 step (9): is x within tol of a position passed before?"""
        d = self._pts[: len(self.points)] - x
        return bool(((d * d).sum(axis=1) <= tol * tol).any())


@dataclass
class PlanResult:
    """What a planner returns.  ``joints`` (s_sum + 1, 6) rad and ``end_points``
    (s_sum + 1, 3) m start with the start configuration."""

    success: bool
    reason: str
    planner: str
    seed: int
    backend: str
    scenario: str
    joints: Array
    end_points: Array
    extreme_points: list[int]
    params: PlannerParams
    warnings: list[str] = field(default_factory=list)
    final_distance: float = float("nan")
    extra: dict[str, Any] = field(default_factory=dict)
    timing: dict[str, float] = field(default_factory=dict)

    @property
    def s_sum(self) -> int:
        """Steps executed (Sec. 5)."""
        return len(self.joints) - 1

    @property
    def dtheta_sum(self) -> float:
        """Eqs. (18)-(19): summed absolute changes of joints 1-3, rad."""
        return float(np.sum(np.abs(np.diff(self.joints[:, :3], axis=0))))

    @property
    def dx_sum(self) -> float:
        """Eqs. (20)-(21): summed end-point displacements, m."""
        return float(np.sum(np.linalg.norm(np.diff(self.end_points, axis=0), axis=1)))

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict; everything but ``timing`` is a function of the inputs."""
        return {
            "success": self.success,
            "reason": self.reason,
            "planner": self.planner,
            "scenario": self.scenario,
            "seed": self.seed,
            "backend": self.backend,
            "s_sum": self.s_sum,
            "dtheta_sum": self.dtheta_sum,
            "dx_sum": self.dx_sum,
            "extreme_points": list(self.extreme_points),
            "link_radius": self.params.link_radius,
            "goal_tolerance": self.params.goal_tolerance,
            "final_distance": self.final_distance,
            "warnings": list(self.warnings),
            "params": self.params.as_dict(),
            "joints": self.joints.tolist(),
            "end_points": self.end_points.tolist(),
            "extra": dict(self.extra),
            "timing": dict(self.timing),
        }


def goal_warnings(balls: tuple[Ball, ...], goal: Array, params: PlannerParams) -> list[str]:
    """Sec. 4.2.2 check: a goal inside an influence zone is no longer the potential's minimum."""
    out = []
    for i, b in enumerate(balls):
        gap = float(np.linalg.norm(goal - b.c)) - b.radius
        rho0 = params.b * b.radius
        if gap <= rho0:
            out.append(
                f"goal lies inside the influence zone of ball {i} ({gap:.3f} m from its surface, "
                f"rho0 = b*r = {rho0:.3f} m): the goal is not the potential's minimum there"
            )
    return out


class NeighbourSearch:
    """Sec. 4.3 steps (4)-(7) on a world: the 27 neighbours of the arm joints, those within
    the limits and out of collision, ranked by the force at their end points."""

    def __init__(self, world, field_: Field, params: PlannerParams, robot: Robot = PUMA560):
        self.world = world
        self.field = field_
        self.params = params
        self.robot = robot
        self.offsets = params.step * OFFSETS
        self.lower = robot.lower[:3]
        self.upper = robot.upper[:3]
        self.dense = params.step / 10.0
        self.centers = np.array([b.center for b in world.balls], dtype=float).reshape(-1, 3)
        self.radii = np.array([b.radius for b in world.balls], dtype=float)
        self.arms = sweep_arms(robot)
        self.kin = NeighbourKinematics(self.offsets, robot)
        self._clear_at: tuple[Array, float] | None = None  # (joints, clearance) cache

    def clearance(self, points: Array) -> Array:
        """Analytic capsule clearance of arm points (..., 4, 3), m."""
        return arm_clearance(points, self.centers, self.radii, self.params.link_radius)

    def motion_ok(self, T: Array, q: Array, pts_T: Array, pts_q: Array) -> bool:
        """Is the straight joint motion T -> q free?  Proven at once when the clearances at
        both ends exceed the sweep bound sum_i |dq_i| L_i; else by :func:`motion_free`."""
        sweep = float(np.abs(q - T) @ self.arms)
        if self._clear_at is None or not np.array_equal(self._clear_at[0], T):
            self._clear_at = (T.copy(), float(self.clearance(pts_T)))
        c_q = float(self.clearance(pts_q))
        ok = self._clear_at[1] + c_q > sweep or motion_free(self.world, T, q, self.dense, self.arms)
        if ok:
            self._clear_at = (q.copy(), c_q)  # the next step starts here
        return ok

    def best(self, T: Array, x_now: Array, Xg: Array) -> tuple[Array, Array] | None:
        """The chosen neighbour (joints (3,), end point (3,)), or None when none is valid.

        Candidates are ranked by the selection rule; the first whose motion from T is free
        is taken, so no step passes through an obstacle.
        """
        cand = T + self.offsets
        pts = self.kin.points(T)
        valid = ~np.asarray(self.world.in_collision(cand, pts), dtype=bool).reshape(-1)
        if self.near_limits(T):
            valid &= np.all((cand >= self.lower) & (cand <= self.upper), axis=1)
        idx = np.flatnonzero(valid)
        if len(idx) == 0:
            return None
        X = pts[idx, 3]
        order = select(self.field, X, x_now, Xg, self.params.selection, self.params.eq17_step)
        pts_T = pts[CURRENT]
        for i in idx[order]:
            if i == CURRENT or self.motion_ok(T, cand[i], pts_T, pts[i]):
                return cand[i], pts[i, 3]
        return None

    def near_limits(self, T: Array) -> bool:
        """Could a neighbour of T leave the joint limits?"""
        return bool(
            np.any(T - self.params.step < self.lower) or np.any(T + self.params.step > self.upper)
        )


@dataclass
class Setup:
    """What both planners start from: parameters, rng, goal, the neighbour search, the
    trace holding the start, the goal warnings, and a tree grower for the jump-outs."""

    params: PlannerParams
    rng: np.random.Generator
    goal: Array
    search: NeighbourSearch
    trace: Trace
    warnings: list[str]
    centers: Array
    inflated: Array
    robot: Robot

    def grow(self, x: Array):
        """The workspace RRT of Sec. 4.2.4 from end point x."""
        from .rrt import grow_tree

        p = self.params
        return grow_tree(
            x,
            self.goal,
            self.centers,
            self.inflated,
            self.robot.reach,
            p.rrt_step,
            p.rrt_iterations,
            self.rng,
        )


def setup(world, goal, start, params, seed, robot, invisible: Ball | None) -> Setup:
    """Build a :class:`Setup` (the repulsion includes ``invisible`` when given)."""
    params = params or PlannerParams()
    goal = np.asarray(goal, dtype=float)
    balls = tuple(world.balls)
    search = NeighbourSearch(world, Field(balls, params, invisible), params, robot)
    trace = Trace(robot)
    trace.add(np.asarray(start, dtype=float)[:3].copy())
    return Setup(
        params=params,
        rng=np.random.default_rng(seed),
        goal=goal,
        search=search,
        trace=trace,
        warnings=goal_warnings(balls, goal, params),
        centers=np.array([b.center for b in balls], dtype=float).reshape(-1, 3),
        inflated=np.array([b.radius for b in balls]) + params.link_radius,
        robot=robot,
    )


def finish(
    trace: Trace,
    success: bool,
    reason: str,
    planner: str,
    seed: int,
    world,
    scenario: str,
    goal: Array,
    extreme: list[int],
    params: PlannerParams,
    warnings: list[str],
) -> PlanResult:
    """Package a trace as a :class:`PlanResult` (wrist joints appended as zeros)."""
    q = np.asarray(trace.joints)
    joints = np.concatenate([q, np.zeros((len(q), 3))], axis=1)
    pts = np.asarray(trace.points)
    return PlanResult(
        success=success,
        reason=reason,
        planner=planner,
        seed=seed,
        backend=getattr(world, "name", type(world).__name__),
        scenario=scenario,
        joints=joints,
        end_points=pts,
        extreme_points=extreme,
        params=params,
        warnings=warnings,
        final_distance=float(np.linalg.norm(pts[-1] - goal)),
    )
