"""An arm plan's result: the path, its costs and its dense re-check.

Every path is re-checked independently of the planner and of the compiled kernels: each
move is sampled at most :data:`~repro.planners.result.REPLAY_STEP` apart in every joint
and each sample's clearance computed by the numpy reference geometry
(:meth:`~repro.world.arm_world.ArmWorld.clearance`).  Costs: the checker's counts (the
machine-independent cost, :class:`~.checker.ArmChecker`), the planning time, the path's
joint-space length (L2, as VAMP and OMPL report it, and the L1 sum of Eq. 18's
delta-theta) and the tip's travel (Eq. 20's delta-X along the dense path).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from ...world.arm_world import ArmWorld
from ..params import PlannerParams
from ..result import REPLAY_STEP
from .lattice import ArmPlan, ArmProblem, ArmSettings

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
