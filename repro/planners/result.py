"""What a plan returns: the executed trace and the result record with the path metrics of
Sec. 5, Eqs. (18)-(21)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from ..kernels.geometry import any_within
from ..robot.kinematics import wrist_centre
from ..robot.model import PUMA560, Robot
from .params import PlannerParams

Array = npt.NDArray[np.float64]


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
        """Sec. 4.3 step (9): is x within tol of a position passed before?  (Compiled; the
        reference is ``((points - x) ** 2).sum(axis=1) <= tol ** 2``.)"""
        return bool(any_within(self._pts, len(self.points), x, tol * tol))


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
    checks: int = 0
    motion_checks: int = 0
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
            "checks": self.checks,
            "motion_checks": self.motion_checks,
            "warnings": list(self.warnings),
            "params": self.params.as_dict(),
            "joints": self.joints.tolist(),
            "end_points": self.end_points.tolist(),
            "extra": dict(self.extra),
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

    The recorded end points are the reference kinematics (:func:`wrist_centre`) of the
    executed joints, so that what a result says does not depend on how fast the planner
    computed its candidates (the trace's own points steer the planner only)."""
    q = np.asarray(trace.joints)
    joints = np.concatenate([q, np.zeros((len(q), 3))], axis=1)
    pts = wrist_centre(q, trace.robot)
    return PlanResult(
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
    )
