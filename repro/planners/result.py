"""What a plan returns: the result record with the path metrics of Sec. 5, Eqs. (18)-(21),
and the densely sampled Delta-X_sum of continuous paths beside them (:func:`dense_dx_sum`);
:func:`finish` packages a lattice planner's :class:`~repro.planners.trace.Trace` as one.

On another arm a planner returns an :class:`ArmPlan`, and :func:`measure` makes it an
:class:`ArmResult`, its path re-checked independently of the planner and of the compiled
kernels: each move is sampled at most :data:`REPLAY_STEP` apart in every joint and each
sample's clearance computed by the numpy reference geometry
(:meth:`~repro.world.arm_world.ArmWorld.clearance`).  Its costs: the checker's counts,
the planning time, the path's joint-space length (L2, as VAMP and OMPL report it, and
the L1 sum of Eq. 18's delta-theta) and the tip's travel (Eq. 20's delta-X along the
dense path)."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from ..kernels.geometry import end_points, path_clearance
from ..robot.chain import Chain
from ..robot.kinematics import arm_arrays, wrist_centre
from ..robot.model import PUMA560
from ..world.arm_world import ArmWorld
from .details import Details
from .motion import ArmChecker, Checker, motion_steps
from .params import PlannerParams
from .problem import ArmProblem, ArmSettings
from .trace import Trace

Array = npt.NDArray[np.float64]


DENSE_CHUNK = 1 << 16
"""Configurations whose wrist centres :func:`dense_dx_sum` computes at a time."""
DENSE_SUM_AT = 1 << 22
"""Step lengths :func:`dense_dx_sum` holds before it adds them up (a sum in one array below
that, so the result does not depend on the chunking)."""


def dense_dx_sum(path: Array, max_joint_step: float, robot: Chain = PUMA560) -> float:
    """The wrist centre's path length along the executed joint-space segments of ``path``
    (k, 3), sampled at most ``max_joint_step`` apart, m: the Delta-X_sum of Eqs. (20)-(21)
    comparable with the lattice planners' (whose steps are short) for paths whose states
    are far apart.  Computed a chunk at a time, so a fine ``step`` takes time but not
    memory."""
    prev = wrist_centre(path[:1], robot)
    lengths: list[Array] = []
    held, total = 0, 0.0
    for a, b in zip(path, path[1:], strict=False):
        qs = motion_steps(a, b, max_joint_step)
        for i in range(0, len(qs), DENSE_CHUNK):
            pts = np.concatenate([prev, wrist_centre(qs[i : i + DENSE_CHUNK], robot)])
            lengths.append(np.linalg.norm(np.diff(pts, axis=0), axis=1))
            held += len(pts) - 1
            prev = pts[-1:]
            if held > DENSE_SUM_AT:
                total, lengths, held = total + float(np.sum(np.concatenate(lengths))), [], 0
    return total + float(np.sum(np.concatenate(lengths))) if lengths else total


REPLAY_STEP = 0.01
"""The joint-angle resolution, rad (0.57 deg), at which a path is replayed and drawn
(:func:`replay_path`): the wrist centre, at most about 0.9 m from joint 1's axis, moves
under 1 cm between samples, and the drawn wrist path lies within 0.02 mm of the true
one."""
REPLAY_MAX = 200_000
"""At most this many replayed configurations (a longer path is sampled more coarsely)."""


def replay_path(joints: Array, max_joint_step: float = REPLAY_STEP) -> tuple[Array, Array]:
    """The executed path ``joints`` (n, k) as a robot moves along it: every straight
    joint-space segment sampled at most ``max_joint_step`` apart in every joint (rad;
    coarser when that would exceed :data:`REPLAY_MAX` configurations), shape (m, k), and
    the index in it of each of the n states.  A path of two far-apart states (a sampling
    planner's) is replayed as the motion it stands for, not as a jump."""
    q = np.asarray(joints, dtype=float)
    if len(q) < 2:
        return q.copy(), np.arange(len(q))
    spans = np.max(np.abs(np.diff(q, axis=0)), axis=1)
    step = max(max_joint_step, float(np.sum(spans)) / REPLAY_MAX)
    parts, where = [q[:1]], [0]
    for a, b in zip(q, q[1:], strict=False):
        parts.append(motion_steps(a, b, step))
        where.append(where[-1] + len(parts[-1]))
    return np.concatenate(parts), np.asarray(where)


CLEARANCE_STEP = 1e-3
"""The joint spacing, rad, at which :func:`min_clearance` samples an executed path: the
clearance changes by at most 1.1 mm between samples (half the sweep bound of a 1e-3 rad
move, Sec. 3.2's geometry), so the sampled minimum is within about 1 mm of the true one."""


def min_clearance(joints: Array, checker: Checker) -> float | None:
    """The smallest link-ball clearance along the executed path ``joints`` (n, >= 3), m,
    on the checker's analytic geometry (None without balls): how close the arm passes."""
    geo = checker.geometry
    q = np.ascontiguousarray(np.asarray(joints, dtype=float)[:, :3])
    c = path_clearance(q, CLEARANCE_STEP, geo.arm, geo.balls, True)
    return None if not np.isfinite(c) else float(c)


@dataclass(frozen=True)
class Fallbacks:
    """What ``improved-complete``'s fallback did (not in the paper): the ``planner`` it
    queried, the step of each fallback's first move (``started``), the s of every move
    joints[s-1] -> joints[s] it made (``moves``) and the steps at which a query found no
    path (``failed``)."""

    planner: str
    started: tuple[int, ...] = ()
    moves: tuple[int, ...] = ()
    failed: tuple[int, ...] = ()

    def to_json(self) -> dict[str, Any]:
        return {
            "planner": self.planner,
            "started": list(self.started),
            "moves": list(self.moves),
            "failed": list(self.failed),
        }

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> Fallbacks:
        return cls(d["planner"], tuple(d["started"]), tuple(d["moves"]), tuple(d["failed"]))


@dataclass
class PlanResult:
    """What a planner returns.  ``joints`` (n + 1, 6) rad and ``end_points`` (n + 1, 3) m
    are the n executed moves' path from the start configuration; ``jumpout_moves`` are the
    s of the moves joints[s-1] -> joints[s] made by the jump-out of Sec. 4.2.4 (its BQGA
    moves and recorded repeats).  The metrics count every move (n = s_sum) unless
    ``params.count_jumpouts`` is false, when they leave the jump-out moves out.

    Every planner fills ``checks``, ``motion_checks`` and ``motion_unproven`` from its
    :class:`~repro.planners.motion.Checker` (:meth:`counted`), with ``checked_by`` saying
    which geometry answered the configurations and which the motions, and
    ``min_clearance`` the smallest link-ball clearance along the executed path, m (None
    without balls).  ``goal_snap`` is
    what Table 4's last row did (None: not asked for, ``params.goal_snap`` false, or not a
    lattice walk); ``dense_dx_sum`` the densely sampled Delta-X_sum of a path with
    continuous moves (None where the lattice steps are the path); ``fallback`` what
    improved-complete's fallback did (None for every other planner).  ``details`` holds what
    only some planners report (:class:`~repro.planners.details.Details`: OMPL's path
    states, the A*'s expansions)."""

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
    checks: int = 0
    motion_checks: int = 0
    motion_unproven: int = 0
    checked_by: str = ""
    min_clearance: float | None = None
    goal_snap: str | None = None
    dense_dx_sum: float | None = None
    fallback: Fallbacks | None = None
    details: Details = field(default_factory=Details)
    timing: dict[str, float] = field(default_factory=dict)
    jumpout_moves: list[int] = field(default_factory=list)

    def counted(self, checker: Checker, what: str | None = None) -> PlanResult:
        """Take the checks, motion checks and unproven motions of ``checker`` and its
        description (``what`` instead, where the planner used its geometry otherwise), and
        measure the executed path's :func:`min_clearance` on its geometry; returns self.
        Planners call it after their clock stops."""
        self.checks, self.motion_checks = checker.checks, checker.motion_checks
        self.motion_unproven = checker.unproven
        self.checked_by = checker.describe() if what is None else what
        self.min_clearance = min_clearance(self.joints, checker)
        return self

    def _counted(self) -> npt.NDArray[np.bool_] | None:
        """Which moves the metrics count, or None for all of them."""
        if self.params.count_jumpouts or not self.jumpout_moves:
            return None
        keep = np.ones(len(self.joints) - 1, dtype=bool)
        keep[np.asarray(self.jumpout_moves, dtype=int) - 1] = False
        return keep

    @property
    def s_sum(self) -> int:
        """Steps executed (Sec. 5), without the jump-out moves unless they count."""
        keep = self._counted()
        return len(self.joints) - 1 if keep is None else int(keep.sum())

    @property
    def dtheta_sum(self) -> float:
        """Eqs. (18)-(19): summed absolute changes of joints 1-3 over the counted moves, rad."""
        moves = np.abs(np.diff(self.joints[:, :3], axis=0))
        keep = self._counted()
        return float(np.sum(moves if keep is None else moves[keep]))

    @property
    def dx_sum(self) -> float:
        """Eqs. (20)-(21): summed end-point displacements over the counted moves, m."""
        moves = np.linalg.norm(np.diff(self.end_points, axis=0), axis=1)
        keep = self._counted()
        return float(np.sum(moves if keep is None else moves[keep]))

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
            "jumpout_moves": list(self.jumpout_moves),
            "link_radius": self.params.link_radius,
            "goal_tolerance": self.params.goal_tolerance,
            "final_distance": self.final_distance,
            "checks": self.checks,
            "motion_checks": self.motion_checks,
            "motion_unproven": self.motion_unproven,
            "checked_by": self.checked_by,
            "min_clearance": self.min_clearance,
            "goal_snap": self.goal_snap,
            "dense_dx_sum": self.dense_dx_sum,
            "fallback": None if self.fallback is None else self.fallback.to_json(),
            "warnings": list(self.warnings),
            "params": self.params.as_dict(),
            "joints": self.joints.tolist(),
            "end_points": self.end_points.tolist(),
            "details": self.details.to_json(),
            "timing": dict(self.timing),
        }


def finish(
    trace: Trace,
    success: bool,
    reason: str,
    planner: str,
    seed: int,
    backend: str,
    scenario: str,
    goal: Array,
    extreme: list[int],
    params: PlannerParams,
    warnings: list[str],
) -> PlanResult:
    """Package a trace as a :class:`PlanResult` (wrist joints appended as zeros).

    The recorded end points are the kinematics of each executed configuration (compiled,
    :func:`~repro.kernels.geometry.end_points`: bit for bit the reference
    :func:`wrist_centre`, tested), so that what a result says does not depend on how fast
    the planner computed its candidates (the trace's own points steer the planner only)."""
    q = np.asarray(trace.joints, dtype=float)
    joints = np.concatenate([q, np.zeros((len(q), 3))], axis=1)
    pts = end_points(np.ascontiguousarray(q[:, :3]), arm_arrays(trace.robot).consts)
    result = PlanResult(
        success=success,
        reason=reason,
        planner=planner,
        seed=seed,
        backend=backend,
        scenario=scenario,
        joints=joints,
        end_points=pts,
        extreme_points=extreme,
        params=params,
        warnings=warnings,
        final_distance=float(np.linalg.norm(pts[-1] - goal)),
        jumpout_moves=list(trace.jumpout_moves),
    )
    result.warnings = [*warnings, *uncounted_warnings(result)]
    return result


def uncounted_warnings(result: PlanResult) -> list[str]:
    """A warning when the metrics leave out most of the executed moves (``count_jumpouts``
    false on a path made mostly of jump-out moves and recorded repeats): s_sum 0 is then
    no short path."""
    n, counted = len(result.joints) - 1, result.s_sum
    if 2 * counted >= n:
        return []
    return [
        f"the metrics count {counted} of the {n} executed moves: count_jumpouts = false "
        f"leaves out the {n - counted} jump-out moves and recorded repeats"
    ]


@dataclass
class ArmPlan:
    """What a planner returns: the path's configurations (p, dof), success and its
    reason, the extreme points' (or traps') step numbers, the checker that answered and
    the planning time, s."""

    path: Array
    success: bool
    reason: str
    extreme: list[int]
    checker: ArmChecker
    plan_s: float
    details: Details


GOAL_TOLERANCE = 1e-9
"""A successful plan ends on the goal configuration within this, rad (every joint)."""


def dense(path: np.ndarray, step: float = REPLAY_STEP) -> np.ndarray:
    """The path's moves sampled at most ``step`` apart in every joint (ends included)."""
    out = [path[:1]]
    for a, b in zip(path[:-1], path[1:], strict=True):
        n = max(1, math.ceil(float(np.max(np.abs(b - a))) / step - 1e-12))
        out.append(a + (np.arange(1, n + 1)[:, None] / n) * (b - a))
    return np.concatenate(out)


def control_points(chain, Q: np.ndarray, k: int) -> np.ndarray:
    """The control points (n, 3) of the configurations ``Q`` (n, dof), m: the point the
    paper's lattice of ``k`` joints steers (:meth:`~repro.robot.chain.Chain.control_point`)."""
    return chain.control_point(np.atleast_2d(Q), k)


@dataclass
class ArmResult:
    """One arm plan, as the benchmark records it (JSON-ready)."""

    planner: str
    robot: str
    scenario: str
    seed: int
    success: bool
    reason: str
    path: list[list[float]]
    plan_s: float
    checks: int
    motion_checks: int
    unproven: int
    extreme_points: int
    joint_length: float
    dtheta_sum: float
    dx_sum: float
    dense_states: int
    dense_valid: bool
    min_clearance: float
    at_goal: bool

    def to_json(self) -> dict[str, Any]:
        return asdict(self)


def at_goal(
    path: np.ndarray, world: ArmWorld, problem: ArmProblem, params: PlannerParams, k: int
) -> bool:
    """Does ``path`` end on the goal: the goal configuration (within
    :data:`GOAL_TOLERANCE`), or for a goal point the control point of the lattice's ``k``
    joints (:meth:`~repro.robot.chain.Chain.control_point`) within ``params.goal_tolerance``
    of it?"""
    if problem.goal is not None:
        return bool(np.all(np.abs(path[-1] - np.asarray(problem.goal)) <= GOAL_TOLERANCE))
    x = world.chain.control_point(path[-1], k)
    return bool(np.linalg.norm(x - np.asarray(problem.goal_point)) <= params.goal_tolerance)


def measure(
    plan: ArmPlan,
    world: ArmWorld,
    planner: str,
    problem: ArmProblem,
    seed: int,
    params: PlannerParams,
    settings: ArmSettings,
) -> ArmResult:
    """The :class:`ArmResult` of ``plan``, its path re-checked densely on ``world``."""
    path = np.asarray(plan.path, dtype=float)
    steps = np.diff(path, axis=0)
    samples = dense(path)
    clear = world.clearance(samples)
    tips = world.chain.tip_frame(samples)[:, :3, 3]
    chain = world.chain
    ended = at_goal(path, world, problem, params, settings.moved(chain.name, chain.dof))
    c = plan.checker
    return ArmResult(
        planner=planner,
        robot=world.chain.name,
        scenario=problem.name,
        seed=seed,
        success=plan.success and ended,
        reason=plan.reason if ended or not plan.success else "ended off the goal",
        path=path.tolist(),
        plan_s=plan.plan_s,
        checks=c.checks,
        motion_checks=c.motion_checks,
        unproven=c.unproven,
        extreme_points=len(plan.extreme),
        joint_length=float(np.linalg.norm(steps, axis=1).sum()),
        dtheta_sum=float(np.abs(steps).sum()),
        dx_sum=float(np.linalg.norm(np.diff(tips, axis=0), axis=1).sum()),
        dense_states=len(samples),
        dense_valid=bool((clear > 0).all()),
        min_clearance=float(clear.min()),
        at_goal=ended,
    )
