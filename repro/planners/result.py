"""What a plan returns: the result record with the path metrics of Sec. 5, Eqs. (18)-(21),
and the densely sampled Delta-X_sum of continuous paths beside them (:func:`dense_dx_sum`);
:func:`finish` packages a lattice planner's :class:`~repro.planners.trace.Trace` as one."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from ..kernels.geometry import end_points, path_clearance
from ..robot.kinematics import arm_arrays, wrist_centre
from ..robot.model import PUMA560, Robot
from .details import Details
from .motion import Checker, motion_steps
from .params import PlannerParams
from .trace import Trace

Array = npt.NDArray[np.float64]


DENSE_CHUNK = 1 << 16
"""Configurations whose wrist centres :func:`dense_dx_sum` computes at a time."""
DENSE_SUM_AT = 1 << 22
"""Step lengths :func:`dense_dx_sum` holds before it adds them up (a sum in one array below
that, so the result does not depend on the chunking)."""


def dense_dx_sum(path: Array, max_joint_step: float, robot: Robot = PUMA560) -> float:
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
