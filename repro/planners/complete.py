"""``improved-complete``: the improved planner with a complete fallback (not in the paper).

The walk is the paper's (:func:`repro.planners.improved.walk`, Sec. 4.3) with the same
jump-out (Sec. 4.2.4) while it escapes; only its action at an extreme point differs, so a
plan that never needs the fallback is the improved planner's, move for move and check for
check.  The fallback steps in when the jump-out fails to escape:

* **Trap.**  An extreme point farther than ``complete_escape_distance`` (d) from the
  current trap's anchor starts a new trap, anchored at its end point.  A jump-out *fails
  to escape* when the next extreme point is again within d of the anchor.  After
  ``complete_escapes`` (k) failures in a row, the next extreme point starts the fallback
  instead of a jump-out.  The *trap region* is the ball of radius d about the anchor.
* **Fallback.**  A bidirectional joint-space search from the current joints: OMPL's
  RRT-Connect (:func:`repro.planners.ompl.connect`) to the collision-free closed-form IK
  solutions of X_g0 when the ``ompl`` extra is installed, seeded from the planner's rng
  (so the same seed gives the same plan, as long as ``ompl_time_guard`` is not what ends
  a query); otherwise the lattice A*
  (:func:`repro.planners.lattice_astar.search_lattice`, cost ``astar_cost``) on the
  lambda-lattice through the current joints to the goal tolerance, whose lattice path
  only seeds the shortcut.  Its path is shortcut greedily: from each kept state, the
  farthest later state whose straight joint motion the planner's own
  :class:`~repro.planners.motion.Checker` proves FREE (so every fallback move is proved
  free, and counted, by the same exact validator as the walk's).
* **Resume.**  The fallback's moves are executed (continuous straight joint motions, not
  lambda-lattice steps) until the wrist centre leaves the trap region: the move that
  leaves it is cut at the first point (sampled every lambda / 10 in joints) outside it,
  the cut motion checked again.  The walk then resumes with a fresh dynamic virtual
  target (Sec. 4.2.1); the fallback's moves count in its ``max_steps``.  When the
  fallback is started again at the anchor of an earlier fallback (within d of it: the
  walk came back and failed k times again), or when the walk ends without the goal (its
  step or jump-out budget spent, or no valid candidate), the fallback's path is followed
  to the goal.  When a query finds no path, the jump-out is made instead (in the walk) or
  the plan fails (at its end); no query is made again within d of where one found
  nothing, and none at all after the lattice A* found none (its search of the lattice
  was exhaustive), so a goal with no way to it costs one exhaustive search, not one per
  extreme point.

On another arm (:func:`plan_complete_on_chain`) the same trap ends the walk
(:func:`trap_walk`; unless the goal point has no collision-free IK solution for the
fallback to go to, when the jump-out is made instead), as does any other failure of the
walk but the time limit, and RRT-Connect from there to the goal configuration is
followed to the goal.

Guarantee: the planner terminates (at most max_steps + max_jumpouts iterations of the walk,
each starting at most one fallback query of at most ``ompl_iterations`` polls, plus one
final query).  It reaches the goal whenever the last query finds a path; RRT-Connect is
probabilistically complete (for a goal configuration reachable through free space with
some clearance, the chance that a query fails tends to 0 as ``ompl_iterations`` grows), not
complete at a finite budget.  The lattice A* is resolution complete: with the default
``astar_max_expansions`` (above the lattice's node count at Table 3's lambda) a query finds
a path whenever the lambda-lattice through the joints it starts from holds one to the goal
tolerance, so at Table 3's lambda without OMPL the plan fails only when the last query's
lattice holds no such path.  Every executed move is proved free.

The result's ``fallback`` (:class:`~repro.planners.result.Fallbacks`) records the planner
queried, the step of each fallback's first move, the s of every move joints[s-1] ->
joints[s] the fallback made and the steps at which a query found no path; when a fallback
moved, ``dense_dx_sum`` is the wrist's path length sampled every lambda / 10, as for OMPL's
paths.
"""

from __future__ import annotations

import functools
import time
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from ..errors import ReproError
from ..kernels.astar import FOUND
from ..kernels.geometry import distance
from ..robot.chain import Chain
from ..robot.ik import goal_configurations
from ..robot.kinematics import wrist_centre
from ..robot.model import PUMA560
from ..world.arm_world import ArmWorld
from ..world.base import World
from .catalogue import LATTICE_ASTAR, RRTCONNECT
from .details import Details
from .extras import ompl_installed
from .improved import jump_escape, walk
from .improved.invisible import invisible_ball, invisible_obstacle
from .lattice_astar import STATUS, make_lattice, search_lattice
from .lattice_walk import Setup, plan_on_chain, plan_on_lattice
from .motion import ArmChecker, Checker, motion_steps
from .ompl import OmplPlanner, connect, connect_arm, goal_configuration, reduce_vertices
from .params import PlannerParams
from .problem import START_COLLIDES, ArmProblem, ArmSettings, Problem
from .result import ArmPlan, Fallbacks, PlanResult, dense_dx_sum

Array = npt.NDArray[np.float64]

SEED_SPAN = 2**31 - 2
"""Fallback queries' seeds are drawn from [0, SEED_SPAN) (OMPL's seeds are 32-bit)."""


def fallback_planner() -> str:
    """RRT-Connect when OMPL is installed, else the lattice A*."""
    return RRTCONNECT if ompl_installed() else LATTICE_ASTAR


def plan_improved_complete(
    world: World, problem: Problem, params: PlannerParams, seed: int, robot: Chain = PUMA560
) -> PlanResult:
    """Plan as :func:`repro.planners.improved.plan_improved`, with the fallback of the
    module docstring when the jump-out fails to escape."""
    watch = TrapWatch(fallback_planner())
    invisible = invisible_obstacle(params, robot, problem.start)
    result = plan_on_lattice(
        "improved-complete", watch.walk, world, problem, params, seed, robot, invisible
    )
    result.fallback = Fallbacks(
        watch.planner, tuple(watch.started), tuple(watch.moves), tuple(watch.failed)
    )
    if watch.moves:
        result.dense_dx_sum = dense_dx_sum(result.joints[:, :3], params.step / 10, robot)
    return result


@dataclass
class Trap:
    """The current trap of a walk (module docstring, **Trap**): its anchor, the end point of
    the extreme point that started it, and the jump-outs in a row that failed to escape
    it."""

    anchor: Array | None = None
    failures: int = 0

    def caught(self, params: PlannerParams, x: Array) -> bool:
        """Record the extreme point at ``x``: whether the jump-outs have now failed to
        escape ``params.complete_escapes`` times in a row (a new trap, anchored at ``x``,
        when ``x`` is farther than ``params.complete_escape_distance`` from the anchor)."""
        if self.anchor is not None and distance(x, self.anchor) <= params.complete_escape_distance:
            self.failures += 1
        else:
            self.anchor, self.failures = np.array(x, dtype=float), 0
        return self.failures >= params.complete_escapes


@dataclass
class HandOver:
    """Where another arm's fallback goes: the goal configuration of ``problem`` (its own,
    or a numeric IK solution for a goal point, :func:`~.ompl.goal_configuration`), solved
    once, when first asked for, on the plan's checker, with what the IK cost."""

    problem: ArmProblem
    settings: ArmSettings
    seed: int
    solved: tuple[Array | None, Details] | None = None

    def goal(self, checker: ArmChecker) -> tuple[Array | None, Details]:
        if self.solved is None:
            self.solved = goal_configuration(checker, self.problem, self.settings, self.seed)
        return self.solved


def trap_walk(hand: HandOver, st: Setup) -> tuple[bool, str, list[int]]:
    """The improved walk of another arm until a trap catches it (:class:`Trap`): the
    paper's jump-out while it escapes, and the walk's end, :data:`~.improved.TRAPPED`, at
    the extreme point where it has failed ``complete_escapes`` times in a row, unless the
    fallback has no goal configuration to go to (``hand``), when the jump-out is made
    instead (as on the PUMA560 when a query finds no path)."""
    trap = Trap()

    def escape(st: Setup, T: Array, Xg: Array, x: Array) -> tuple[Array, Array | None] | None:
        if trap.caught(st.params, x) and hand.goal(st.search.checker)[0] is not None:
            return None
        return jump_escape(st, T, Xg, x)

    return walk(st, escape)


@dataclass
class TrapWatch:
    """The trap bookkeeping of one plan and its fallbacks (see the module docstring)."""

    planner: str
    trap: Trap = field(default_factory=Trap)
    places: list[Array] = field(default_factory=list)
    started: list[int] = field(default_factory=list)
    moves: list[int] = field(default_factory=list)
    failed: list[int] = field(default_factory=list)
    dead: list[Array] = field(default_factory=list)
    exhausted: bool = False
    goals: Array | None = None

    def walk(self, st: Setup) -> tuple[bool, str, list[int]]:
        """The improved walk with :meth:`escape`; when it ends without the goal, the
        fallback followed to the goal."""
        ok, reason, extreme = walk(st, self.escape)
        if ok:
            return ok, reason, extreme
        if not self.may_query(st) or self.follow(st, None) is None:
            return False, f"{reason}; the fallback found no path", extreme
        return True, "reached the goal", extreme

    def escape(self, st: Setup, T: Array, Xg: Array, x: Array) -> tuple[Array, Array | None]:
        """The :data:`~repro.planners.improved.Escape` of improved-complete."""
        d = st.params.complete_escape_distance
        if not self.trap.caught(st.params, x) or not self.may_query(st):
            return jump_escape(st, T, Xg, x)
        anchor = self.trap.anchor
        again = any(distance(anchor, a) <= d for a in self.places)
        q = self.follow(st, None if again else anchor)
        if q is None:
            return jump_escape(st, T, Xg, x)
        self.places.append(anchor)
        self.trap = Trap()
        return q, None

    def may_query(self, st: Setup) -> bool:
        """Is a fallback query worth making here?  Not after the lattice A* proved that its
        lattice holds no path (it is resolution complete: asking again from a nearby
        lattice would search the same region again, up to minutes), and not within
        ``complete_escape_distance`` of where a query already found nothing."""
        x = st.trace.points[-1]
        d = st.params.complete_escape_distance
        return not self.exhausted and not any(distance(x, p) <= d for p in self.dead)

    def follow(self, st: Setup, anchor: Array | None) -> Array | None:
        """Query the fallback from the current joints and execute its shortcut path, up to
        where the wrist leaves the trap region about ``anchor`` (to the goal when None).
        Returns the joints reached, or None (no path; nothing executed)."""
        T = st.trace.joints[-1]
        step = st.trace.steps + 1
        path = self.query(st, T)
        if path is None:
            self.failed.append(step)
            self.dead.append(np.array(st.trace.points[-1], dtype=float))
            self.exhausted = self.planner == LATTICE_ASTAR
            return None
        self.started.append(step)
        d = st.params.complete_escape_distance
        checker = st.search.checker
        for a, b in zip(path, path[1:], strict=False):
            if anchor is not None:
                qs = motion_steps(a, b, st.params.step / 10)
                out = np.linalg.norm(wrist_centre(qs, st.robot) - anchor, axis=1) > d
                if out.any():
                    cut = qs[int(np.argmax(out))]
                    self._move(st, cut if checker.free(a, cut) else b)
                    return st.trace.joints[-1]
            self._move(st, b)
        return st.trace.joints[-1]

    def _move(self, st: Setup, q: Array) -> None:
        st.trace.add(q)
        self.moves.append(st.trace.steps)

    def query(self, st: Setup, T: Array) -> Array | None:
        """The fallback's shortcut path (n, 3) from T, or None."""
        checker = st.search.checker
        if self.planner == LATTICE_ASTAR:
            raw = lattice_path(checker, T, st)
        else:
            if self.goals is None:
                self.goals = goal_configurations(st.goal, checker.colliding, st.robot)
            raw = connect(checker, T, self.goals, st.params, int(st.rng.integers(SEED_SPAN)))
        return None if raw is None else reduce_vertices(checker, raw)


def lattice_path(checker: Checker, T: Array, st: Setup) -> Array | None:
    """The lattice A*'s path (n, 3) from T (the lambda-lattice through T, cost
    ``astar_cost``) to the goal tolerance, or None; its verdicts are ``checker``'s and
    counted there (its motions are checked again, by ``checker``, when they are shortcut)."""
    p = st.params
    try:
        lat = make_lattice(T, p.step, st.robot)
        found = search_lattice(
            checker, lat, st.goal, p.goal_tolerance, p.astar_cost,
            max_expansions=p.astar_max_expansions,
        )
    except ValueError as exc:
        raise ReproError(f"improved-complete's lattice A* fallback: {exc}") from None
    return found.joints if found.status == STATUS[FOUND] else None


def plan_complete_on_chain(
    world: ArmWorld,
    problem: ArmProblem,
    params: PlannerParams,
    settings: ArmSettings,
    seed: int,
    fallback: OmplPlanner,
) -> ArmPlan:
    """The improved planner with a complete fallback, on an arm: the improved walk until the
    jump-out fails to escape (the trap of the module docstring, :func:`trap_walk`) or the
    walk fails otherwise (any reason but the time limit), then one query of ``fallback``
    from where it stopped to the goal configuration, on the same checker, followed to the
    goal (the walk does not resume: the fallback moves every joint, the walk only the
    lattice's)."""
    t0 = time.perf_counter()
    hand = HandOver(problem, settings, seed)
    walk_ = functools.partial(trap_walk, hand)
    walked = plan_on_chain(walk_, invisible_ball, world, problem, params, settings, seed)
    walked.details.fallback_ran = False
    if walked.success or walked.reason.startswith("time limit") or walked.reason == START_COLLIDES:
        return walked  # nothing for a fallback to plan from
    checker = walked.checker
    goal, ik = hand.goal(checker)
    d = walked.details
    d.ik_s, d.ik_starts, d.ik_found = ik.ik_s, ik.ik_starts, ik.ik_found
    if goal is None:
        walked.reason += "; no collision-free IK solution for the fallback"
        return walked
    left = settings.time_limit - (time.perf_counter() - t0)
    path, ok, reason, clock = connect_arm(
        checker, walked.path[-1], goal, params, seed, fallback, left
    )
    d.fallback_ran, d.walk_reason, d.time_guard_hit = True, walked.reason, bool(clock)
    joined = np.concatenate([walked.path, path[1:]]) if ok else walked.path
    why = f"the walk failed ({walked.reason}); {fallback.name} {reason}"
    plan_s = time.perf_counter() - t0
    return ArmPlan(joined, ok, why, walked.extreme, checker, plan_s, walked.details)
