"""Planners from other distributions: the entry-point group ``repro.planners``.

A distribution registers a planner in its metadata,

    [project.entry-points."repro.planners"]
    my-planner = "my_package.planner:solve"

where the object is a callable ``solve(world, query, params, seed)`` (or a
:class:`~repro.planners.registry.PlannerSpec` whose ``solve`` is one).  ``query`` is a
:class:`Query`: the start, the wrist-centre goal, the goal configurations of closed-form
inverse kinematics within the limits and free of the balls, the balls and the one counted
:class:`~repro.planners.motion.Checker`.  ``solve`` returns a
:class:`~repro.planners.result.PlanResult`, or simply a joint path: a sequence of 3- or
6-joint configurations from the start (prepended when the path does not begin there).
A path is judged here (:func:`judge_path`), never trusted: a state outside Table 1's limits
or a move that the exact motion validation does not prove free is a failure with that
reason; a path that ends farther than ``goal_tolerance`` from the goal failed too.  Its
metrics (Eqs. 18-21) and clearance are measured as for every other planner.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from ..errors import ReproError
from ..robot.chain import Chain
from ..robot.ik import goal_configurations
from ..robot.kinematics import wrist_centre
from ..robot.model import PUMA560, within_limits
from ..world import open_world
from ..world.base import World
from ..world.obstacles import Ball
from .details import Details
from .field import goal_warnings
from .motion import FREE, UNPROVEN, ArmChecker, Checker, CollisionChecker
from .ompl import goal_configuration
from .params import PlannerParams
from .problem import START_COLLIDES, ArmSettings, Problem
from .result import GOAL_TOLERANCE, ArmPlan, PlanResult, dense_dx_sum, min_clearance

Array = npt.NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class Query(Problem):
    """What a plug-in planner is asked, on every arm: the :class:`Problem` (``start`` the
    arm's joints, rad; ``goal`` the control point's goal, m: the PUMA560's wrist centre;
    ``name``) with ``goal_configurations`` (k, ``joints``) rad (the PUMA560: every
    closed-form inverse-kinematics solution within the limits whose arm is free of the
    balls; another arm: its problem's goal configuration, or one numeric IK solution),
    the ``balls`` (m; another arm: the Sec. 3.1 cover of its exact ``primitives``), the
    ``checker`` that answers and counts every collision question (its counts are the
    plan's ``checks`` and ``motion_checks``), and what a configuration is: ``joints``
    angles (the PUMA560's three that carry its collision model, Sec. 3.2; another arm's
    every joint) within ``lower`` and ``upper`` (rad).  ``robot`` is the PUMA560's Table 1,
    ``chain`` another arm (:class:`~repro.robot.chain.Chain`, else None)."""

    goal_configurations: Array = field(default_factory=lambda: np.empty((0, 3)))
    balls: tuple[Ball, ...] = ()
    checker: CollisionChecker | None = None
    robot: Chain = PUMA560
    joints: int = 3
    lower: Array = field(default_factory=lambda: PUMA560.lower[:3].copy())
    upper: Array = field(default_factory=lambda: PUMA560.upper[:3].copy())
    chain: Any = None
    primitives: tuple[Any, ...] = ()


PluginSolve = Callable[[World, Query, PlannerParams, int], "PlanResult | Sequence[Any] | None"]


@dataclass(frozen=True)
class Answer:
    """What a plug-in's ``solve`` gave back, before it is judged: its ``path`` as (n, 6)
    joints, rad (None when it gave none that :func:`as_path` reads), why the plan fails
    whatever the path (``fault``: it raised, exited, changed the balls, returned no path),
    the counts of the checker it was handed, the number of goal configurations it was
    offered and its planning time, s."""

    path: Array | None
    fault: str | None
    checks: int = 0
    motion_checks: int = 0
    motion_unproven: int = 0
    checked_by: str = ""
    goal_configurations: int = 0
    plan_s: float = 0.0


class PluginPlanner:
    """A plug-in's ``solve`` as a registry solve function, in two halves: :meth:`ask` runs
    the plug-in (in whatever process) and :meth:`judge` judges what it gave back as a path
    is judged, on an analytic world rebuilt from balls its caller kept; calling it does
    both here.  A child process that plans (:mod:`repro.runs.limit`) sends back only the
    :class:`Answer`, so the path is judged once, by the parent, on its own scenario and
    parameters: nothing the plug-in did in its process can make a plan succeed.

    The plug-in is trusted with nothing: it gets copies of the balls and of the
    parameters, prints to stderr while it plans, and a world it may change (what it
    changed in the balls is put back, and the plan fails).  An exception or ``sys.exit``
    in it makes that plan a failure with the exception as its reason, so a run of many
    plans goes on.  A returned :class:`PlanResult` gives its joints, nothing else."""

    def __init__(self, name: str, solve: PluginSolve) -> None:
        self.name, self.solve = name, solve
        self.__name__ = self.__qualname__ = f"solve_{name}"

    def __call__(
        self, world: World, problem: Problem, params: PlannerParams, seed: int
    ) -> PlanResult:
        balls = tuple(Ball(c, r) for c, r in map(_ball_values, world.balls))  # before it ran
        answer = self.ask(world, problem, params, seed)
        return self.judge(answer, balls, problem, params, seed, world.name)

    def ask(self, world: World, problem: Problem, params: PlannerParams, seed: int) -> Answer:
        """Run the plug-in on ``world`` and return its :class:`Answer` (never raises for
        what the plug-in does)."""
        name = self.name
        t0 = time.perf_counter()
        originals = tuple(world.balls)
        before = [_ball_values(b) for b in originals]
        theirs = tuple(Ball(c, r) for c, r in before)  # the plug-in's copies
        own_balls = tuple(Ball(c, r) for c, r in before)
        with open_world(JUDGE_BACKEND, own_balls, params.link_radius) as own:
            goal = np.asarray(problem.goal, dtype=float)
            goals = goal_configurations(goal, Checker(own).colliding)
        checker = Checker(world)
        query = Query(problem.goal, problem.start, problem.name, goals.copy(), theirs, checker)
        asked = dataclasses.replace(params)  # a copy: its changes cannot reach the judge
        out, fault = _ask(name, self.solve, world, query, asked, seed)
        plan_s = time.perf_counter() - t0
        if _put_back(world, originals, before) and fault is None:
            fault = f"planner {name!r} changed the world's balls (put back; the plan fails)"
        start = np.asarray(problem.start, dtype=float)
        return _answer(out, fault, start, name, checker, checker.describe(), len(goals), plan_s)

    def judge(
        self,
        answer: Any,
        balls: tuple[Ball, ...],
        problem: Problem,
        params: PlannerParams,
        seed: int,
        backend: str,
    ) -> PlanResult:
        """The :class:`PlanResult` of ``answer`` (anything: what a child process sent back
        is not trusted to be an :class:`Answer`), judged on an analytic world of ``balls``
        with ``params``; ``backend`` names the world the plug-in planned on."""
        name = self.name
        if not isinstance(answer, Answer):
            answer = Answer(None, f"planner {name!r} sent back no plan")
        try:
            path = None if answer.path is None else as_path(answer.path, problem.start, name)
            fault = None if answer.fault is None else str(answer.fault)
        except (ReproError, TypeError, ValueError) as exc:
            path, fault = None, str(exc)
        with open_world(JUDGE_BACKEND, balls, params.link_radius) as world:
            result = judge_path(path, name, world, problem, params, seed, backend=backend)
        if fault is not None:
            result.success, result.reason = False, fault
        counts = (answer.checks, answer.motion_checks, answer.motion_unproven)
        if all(_count(c) for c in counts):
            result.checks, result.motion_checks, result.motion_unproven = counts
        result.checked_by = str(answer.checked_by)
        if _count(answer.goal_configurations):
            result.details.goal_configurations = answer.goal_configurations
        plan_s = answer.plan_s
        if isinstance(plan_s, float) and 0 <= plan_s < math.inf:
            result.timing["plan_s"] = plan_s
        return result


JUDGE_BACKEND = "analytic"
"""The world a plug-in's path is judged on, rebuilt from the balls (its verdicts are
PyBullet's, tested)."""


def _ask(name: str, solve: PluginSolve, world: World, query: Query, params, seed: int):
    """The plug-in's answer and, when it raised or exited, why the plan fails (None)."""
    try:
        with contextlib.redirect_stdout(sys.stderr):  # its prints cannot corrupt ours
            return solve(world, query, params, seed), None
    except SystemExit as exc:
        return None, f"planner {name!r} called sys.exit({exc.code!r})"
    except (Exception, KeyboardInterrupt) as exc:  # a plug-in's bug: this plan fails
        return None, f"planner {name!r} raised {type(exc).__name__}: {exc}"


def _ball_values(b: Ball) -> tuple[tuple[float, float, float], float]:
    c = tuple(float(x) for x in b.center)
    return (c[0], c[1], c[2]), float(b.radius)


def _put_back(world: World, originals: tuple[Ball, ...], before: list) -> bool:
    """Restore the balls a plug-in changed (their values, in place, even past the frozen
    dataclass: they may be shared with later plans; and the world's list of them); True
    when it changed any."""
    changed = False
    for b, (c, r) in zip(originals, before, strict=True):
        if _ball_values(b) != (c, r):
            object.__setattr__(b, "center", c)
            object.__setattr__(b, "radius", r)
            changed = True
    if tuple(world.balls) != originals:
        changed = True
        if hasattr(world, "set_balls"):
            world.set_balls(originals)
        else:
            world.balls = originals
    return changed


def as_path(out: Any, start: Array, name: str) -> Array:
    """A plug-in's returned path as (n, 6) joints, rad, beginning at ``start``; None or an
    empty path is the start alone.  :class:`ReproError` for anything that is not a
    sequence of 3- or 6-joint configurations of finite numbers (another arm's: of its
    ``len(start)`` joints, :func:`arm_path`)."""
    if len(start) != 6:
        return arm_path(out, start, name)
    states = _states(out, name, "not a PlanResult or a joint path")
    if states is None:
        return start[None].copy()
    sizes = sorted({len(s) for s in states} - {3, 6})
    if sizes:
        raise ReproError(
            f"planner {name!r} returned a state of {sizes[0]} joints; give states of 3 or 6 "
            "joints (rad)"
        )
    q = np.array([s if len(s) == 6 else np.concatenate([s, np.zeros(3)]) for s in states])
    return _from_start(q, start, name)


def arm_path(out: Any, start: Array, name: str) -> Array:
    """:func:`as_path` on another arm: (n, dof) joints, rad, beginning at ``start``."""
    states = _states(out, name, "not a joint path")
    if states is None:
        return start[None].copy()
    sizes = sorted({len(s) for s in states} - {len(start)})
    if sizes:
        raise ReproError(
            f"planner {name!r} returned a state of {sizes[0]} joints; this arm has "
            f"{len(start)}"
        )
    return _from_start(np.array(states), start, name)


def _states(out: Any, name: str, expected: str) -> list[Array] | None:
    """A plug-in's returned states as flat float arrays, None for no path (None or
    empty); :class:`ReproError` naming what was ``expected`` for a single number,
    complex angles or anything that is not a sequence of states."""
    scalar = np.isscalar(out) or (isinstance(out, np.ndarray) and out.ndim == 0)
    if out is None or (not scalar and hasattr(out, "__len__") and len(out) == 0):
        return None
    try:
        if scalar:
            raise TypeError("a single number")
        raw = [np.asarray(s) for s in out]
        if any(np.iscomplexobj(s) for s in raw):
            raise ReproError(f"planner {name!r} returned complex joint angles; give real ones")
        return [s.astype(float).reshape(-1) for s in raw]
    except (TypeError, ValueError):
        raise ReproError(f"planner {name!r} returned {type(out).__name__}, {expected}") from None


def _from_start(q: Array, start: Array, name: str) -> Array:
    """The path ``q`` of finite angles, beginning at ``start`` (prepended when not)."""
    if not np.all(np.isfinite(q)):
        raise ReproError(f"planner {name!r} returned a path with a non-finite joint angle")
    if not np.allclose(q[0], start, rtol=0.0, atol=1e-9):
        q = np.concatenate([start[None], q])
    return q


def first_fault(q: Array, checker: Checker, robot: Chain = PUMA560) -> str | None:
    """Why the path ``q`` (n, 6) is not a valid plan, or None: the first state outside
    Table 1's limits, or the first move the exact motion validation does not prove free
    (it passes through a ball, or grazes one too closely to be proved)."""
    inside = within_limits(q, robot)
    if not np.all(inside):
        i = int(np.argmin(inside))
        j = int(np.argmax((q[i] < robot.lower) | (q[i] > robot.upper)))
        return (
            f"state {i} leaves joint {j + 1}'s range: {q[i, j]:.4f} rad outside "
            f"[{robot.lower[j]:.4f}, {robot.upper[j]:.4f}]"
        )
    for s in range(1, len(q)):
        verdict = checker.motion(q[s - 1, :3], q[s, :3])
        if verdict != FREE:
            what = "passes through a ball" if verdict != UNPROVEN else f"is {UNPROVEN}"
            return f"move {s} (state {s - 1} -> {s}) {what}"
    return None


def judge_path(
    out: Any,
    name: str,
    world: World,
    problem: Problem,
    params: PlannerParams,
    seed: int,
    backend: str | None = None,
    robot: Chain = PUMA560,
) -> PlanResult:
    """The :class:`PlanResult` of a joint path a plug-in returned, validated on a checker
    of its own on ``world`` (:func:`first_fault`), its metrics and clearance measured on
    ``world`` as every planner's are; ``backend`` names the world the plug-in planned on
    (default ``world``'s).  Its counts are left to the caller: they are the plug-in's."""
    start = np.asarray(problem.start, dtype=float)
    q = as_path(out, start, name)
    goal = np.asarray(problem.goal, dtype=float)
    end_points = wrist_centre(q[:, :3], robot)
    final = float(np.linalg.norm(end_points[-1] - goal))
    fault = first_fault(q, Checker(world, robot), robot) if len(q) > 1 else None
    if len(q) == 1 and final > params.goal_tolerance:
        fault = "returned no path"
    elif fault is None and final > params.goal_tolerance:
        fault = f"ends {final:.4f} m from the goal (tolerance {params.goal_tolerance} m)"
    result = PlanResult(
        success=fault is None,
        reason="reached the goal" if fault is None else fault,
        planner=name,
        seed=seed,
        backend=backend or world.name,
        scenario=problem.name,
        joints=q,
        end_points=end_points,
        extreme_points=[],
        params=params,
        warnings=goal_warnings(tuple(world.balls), goal, params),
        final_distance=final,
        dense_dx_sum=dense_dx_sum(q[:, :3], params.step / 10, robot),
    )
    result.min_clearance = min_clearance(q, Checker(world, robot))  # on the judge's world
    result.details.path_states = len(q)
    return result


def ask_arm(
    name: str,
    solve: PluginSolve,
    world: Any,
    problem: Any,
    params: PlannerParams,
    seed: int,
    k: int,
) -> Answer:
    """Run the plug-in ``solve`` on another arm than the PUMA560 (``world`` an
    :class:`~repro.world.arm_world.ArmWorld`, ``problem`` an
    :class:`~repro.planners.problem.ArmProblem`, the lattice's ``k`` joints steering
    the control point) and return its :class:`Answer`, as :meth:`PluginPlanner.ask` does
    on the PUMA560.  A goal point is given a goal configuration by numeric IK (on a
    checker of its own, not the plug-in's)."""
    t0 = time.perf_counter()
    chain = world.chain
    own = ArmChecker(world)
    goal_q, _ = goal_configuration(own, problem, ArmSettings(moved_joints=k), seed)
    goals = np.empty((0, chain.dof)) if goal_q is None else np.asarray(goal_q)[None]
    if problem.goal_point is not None:
        point = np.asarray(problem.goal_point, dtype=float)
    else:
        point = chain.control_point(np.asarray(problem.goal, dtype=float), k)
    checker = ArmChecker(world)
    query = Query(
        tuple(float(x) for x in point),
        tuple(problem.start),
        problem.name,
        goals.copy(),
        world.field_balls(),
        checker,
        joints=chain.dof,
        lower=chain.lower.copy(),
        upper=chain.upper.copy(),
        chain=chain,
        primitives=tuple(world.obstacles),
    )
    out, fault = _ask(name, solve, world, query, dataclasses.replace(params), seed)
    start = np.asarray(problem.start, dtype=float)
    plan_s = time.perf_counter() - t0
    return _answer(out, fault, start, name, checker, world.name, len(goals), plan_s)


def _answer(out, fault, start, name, checker, checked_by: str, goals: int, plan_s: float) -> Answer:
    """The :class:`Answer` of a plug-in's returned ``out`` on any arm: its path read by
    :func:`as_path` (``fault`` kept, or why it cannot be read), with the counts of the
    ``checker`` it was handed and what answered them (``checked_by``)."""
    if isinstance(out, PlanResult):
        out = out.joints
    try:  # reading its answer runs its code too (__len__, __iter__, __array__)
        path = as_path(out, start, name)
    except ReproError as exc:  # not a path at all
        path, fault = None, fault or str(exc)
    except SystemExit as exc:
        path, fault = None, fault or f"planner {name!r}'s answer called sys.exit({exc.code!r})"
    except (Exception, KeyboardInterrupt) as exc:
        why = f"planner {name!r}'s answer cannot be read: {type(exc).__name__}: {exc}"
        path, fault = None, fault or why
    counts = (checker.checks, checker.motion_checks, checker.unproven)
    return Answer(path, fault, *counts, checked_by, goals, plan_s)


def judge_arm(answer: Any, world: Any, problem: Any, params: PlannerParams, k: int, name: str):
    """The arm plan (:class:`~repro.planners.result.ArmPlan`) of a plug-in's
    ``answer`` on another arm, judged on a checker of its own: every state within the
    arm's limits, every move provably free (the exact motion test), the end on the goal
    configuration (within :data:`~repro.planners.result.GOAL_TOLERANCE` rad) or, for a
    goal point, the control point within ``goal_tolerance``.  The checks counted are the
    plug-in's own."""
    chain = world.chain
    start = np.asarray(problem.start, dtype=float)
    if not isinstance(answer, Answer):
        answer = Answer(None, f"planner {name!r} sent back no plan")
    fault = None if answer.fault is None else str(answer.fault)
    try:
        q = start[None].copy() if answer.path is None else as_path(answer.path, start, name)
    except (ReproError, TypeError, ValueError) as exc:
        q, fault = start[None].copy(), fault or str(exc)
    judge = ArmChecker(world)
    if fault is None:
        fault = _arm_fault(q, chain, judge)
    if fault is None:
        if problem.goal is not None:
            off = float(np.max(np.abs(q[-1] - np.asarray(problem.goal, dtype=float))))
            if off > GOAL_TOLERANCE:
                fault = f"ends {off:.4g} rad from the goal configuration"
        else:
            x = chain.control_point(q[-1], k)
            far = float(np.linalg.norm(x - np.asarray(problem.goal_point, dtype=float)))
            if far > params.goal_tolerance:
                fault = f"ends {far:.4f} m from the goal (tolerance {params.goal_tolerance} m)"
    counted = ArmChecker(world)
    counts = (answer.checks, answer.motion_checks, answer.motion_unproven)
    if all(_count(c) for c in counts):
        counted.counts[:] = counts
    plan_s = answer.plan_s if isinstance(answer.plan_s, float) and answer.plan_s >= 0 else 0.0
    goals = answer.goal_configurations
    details = Details(path_states=len(q), goal_configurations=goals if _count(goals) else None)
    why = "reached the goal" if fault is None else fault
    return ArmPlan(q, fault is None, why, [], counted, plan_s, details)


def _arm_fault(q: Array, chain: Any, checker: CollisionChecker) -> str | None:
    """:func:`first_fault` on another arm: the first state outside its limits, or the
    first move the exact motion test does not prove free."""
    lo, hi = chain.lower, chain.upper
    outside = np.any((q < lo - 1e-12) | (q > hi + 1e-12), axis=1)
    if outside.any():
        i = int(np.argmax(outside))
        j = int(np.argmax((q[i] < lo - 1e-12) | (q[i] > hi + 1e-12)))
        return (
            f"state {i} leaves joint {j + 1}'s range: {q[i, j]:.4f} rad outside "
            f"[{lo[j]:.4f}, {hi[j]:.4f}]"
        )
    for s in range(1, len(q)):
        verdict = checker.motion(q[s - 1], q[s])
        if verdict != FREE:
            what = "passes through an obstacle" if verdict != UNPROVEN else f"is {UNPROVEN}"
            return f"move {s} (state {s - 1} -> {s}) {what}"
    if len(q) == 1 and checker.colliding(q[0]):
        return START_COLLIDES
    return None


def _count(v: object) -> bool:
    """Is ``v`` a count a plug-in may report (an int, not a bool, not negative)?"""
    return isinstance(v, int) and not isinstance(v, bool) and v >= 0
