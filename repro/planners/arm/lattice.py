"""The paper's two planners on any serial arm: the improved method (Sec. 4.2-4.3, Fig. 1)
and the commonly used APF+RRT method (Sec. 5.3), walking a lambda-lattice of n joints.

What carries over unchanged: the potential field of Sec. 4.1 with Sec. 4.2.2's rho0_i
(:class:`~repro.planners.field.Field`) over the obstacles' Sec. 3.1 ball cover
(:meth:`~repro.world.arm_world.ArmWorld.field_balls`); the dynamic virtual target of
Sec. 4.2.1; the invisible obstacle of Sec. 4.2.3 at joint 1 (the PUMA's base origin); the
extreme-point test of Sec. 4.3 step (9); BQGA's displacement and the workspace RRT of
Sec. 4.2.4 (its samples about joint 1); every parameter of
:class:`~repro.planners.params.PlannerParams`.

What the PUMA560 fixes and another arm must be told (:class:`ArmSettings`):

* ``moved_joints`` k: Sec. 4.3 moves joints 1-3 of the PUMA and steers the wrist centre.
  Here the lattice moves joints 1..k (3^k neighbours, the current one among them) and the
  point steered, the control point, is the tip of the chain those joints move: the origin
  of link k + 1's frame, the first point that only joints 1..k move (for the PUMA560 with
  k = 3 that is the wrist centre), and the arm's tip when k is every joint (a 3-joint
  arm's default).
  Defaults (:data:`DEFAULT_MOVED`): 3 for the UR5 (its joint 4 sits at the wrist), 4 for
  the 7-joint Panda and iiwa (joint 3 is the redundant upper-arm roll).
* ``wrist``: the joints the lattice does not move.  MotionBenchMaker's goals are
  configurations, not points; the paper plans a point.  ``"goal"`` (default) first turns
  them from their start to their goal values in one validated move, then walks; ``"start"``
  keeps them at their start values until the end.  Either way the control point's goal
  X_g0 is that of the goal configuration, and a walk that reaches it (within
  ``goal_tolerance``) ends with one validated straight move to the goal configuration
  itself; a plan whose last move is not free fails, saying so.

Every configuration and motion is the checker's (:class:`~.checker.ArmChecker`, exact
primitives); the field's balls are only what the potential sees.
"""

from __future__ import annotations

import functools
import itertools
import math
import time
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy.optimize import minimize

from ...errors import ReproError
from ...kernels import chain as KC
from ...robot.chain import Chain
from ...world.arm_world import ArmWorld
from ...world.obstacles import Ball, ball_arrays
from ..details import Details
from ..field import Field
from ..improved.bqga import bqga_minimise
from ..improved.jump_out import BQGA_MOTION_TRIES, quantised
from ..improved.virtual_target import virtual_target
from ..neighbours import select
from ..params import PlannerParams
from ..rrt import Tree, grow_tree
from .checker import ArmChecker

Array = npt.NDArray[np.float64]

DEFAULT_MOVED = {"ur5": 3, "panda": 4, "iiwa": 4}
"""The lattice's joints per shipped arm (any other arm: 3, as Sec. 4.3)."""
WRIST = ("goal", "start")
"""Where the joints the lattice does not move sit during the walk."""
MAX_MOVED = 5
"""At most this many joints on the lattice (3^5 = 243 neighbours a step)."""
TIME_LIMIT = 60.0
"""s: an arm plan's wall-clock guard unless told otherwise."""


@dataclass(frozen=True)
class ArmSettings:
    """The arm planners' readings beyond :class:`PlannerParams` (module docstring):
    ``moved_joints`` (0: the arm's default, :data:`DEFAULT_MOVED`), ``wrist``
    (:data:`WRIST`) and ``time_limit``, s of wall clock after which a plan stops and
    fails (a guard; the step and jump-out budgets end plans first)."""

    moved_joints: int = 0
    wrist: str = "goal"
    time_limit: float = TIME_LIMIT

    def moved(self, chain_name: str, dof: int) -> int:
        """The number of lattice joints for an arm of ``dof`` joints, validated."""
        top = min(dof, MAX_MOVED)
        k = self.moved_joints or min(DEFAULT_MOVED.get(chain_name, 3), top)
        if not 1 <= k <= top:
            raise ReproError(
                f"moved_joints = {k}: give 1 to {top} for the {dof}-joint arm {chain_name} "
                "(the control point is the origin of link K + 1, the tip for K = the arm's "
                "joints; 0: the arm's default)"
            )
        return k

    def __post_init__(self) -> None:
        if self.wrist not in WRIST:
            raise ReproError(f"wrist = {self.wrist!r}: use one of {', '.join(WRIST)}")
        if not 0.1 <= self.time_limit <= 3600:
            raise ReproError(f"time_limit = {self.time_limit:g} s: give 0.1 to 3600 s")


@dataclass(frozen=True)
class ArmProblem:
    """Plan from the configuration ``start`` (rad) to the configuration ``goal`` (rad,
    MotionBenchMaker's problems) or, with ``goal`` None, until the control point is within
    the goal tolerance of ``goal_point`` (m: the paper's own problem, on another arm)."""

    start: tuple[float, ...]
    goal: tuple[float, ...] | None
    name: str = ""
    goal_point: tuple[float, float, float] | None = None

    def __post_init__(self) -> None:
        if (self.goal is None) == (self.goal_point is None):
            raise ReproError("an arm problem has a goal configuration or a goal point")


START_COLLIDES = "the start configuration collides"
"""Why a plan from a colliding start fails, on every planner of another arm."""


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


class Walk:
    """A lattice walk's state: the settings, field, checker, rng, goal and path so far."""

    def __init__(
        self,
        world: ArmWorld,
        problem: ArmProblem,
        params: PlannerParams,
        settings: ArmSettings,
        seed: int,
        invisible: bool,
    ) -> None:
        chain = self.chain = world.chain
        self.params, self.settings = params, settings
        self.k = settings.moved(chain.name, chain.dof)
        self.checker = ArmChecker(world)
        self.rng = np.random.default_rng(seed)
        self.start = np.asarray(problem.start, dtype=float)
        if problem.goal is None:
            self.goal_q = None
            self.goal = np.asarray(problem.goal_point, dtype=float)
        else:
            self.goal_q = np.asarray(problem.goal, dtype=float)
            self.goal = self.control(self.goal_q[None])[0]
        balls = world.field_balls()
        self.centers, radii = ball_arrays(balls)
        self.inflated = radii + params.link_radius
        self.shoulder = chain.shoulder
        """Where joint 1 sits (the PUMA's base origin): the invisible obstacle's centre and
        the centre of the workspace RRT's samples."""
        start_point = self.control(self.start[None])[0]
        ghost = _invisible(params, self.shoulder, start_point) if invisible else None
        self.field = Field(balls, params, ghost)
        self.reach = control_reach(chain, self.k)
        grid = np.array(list(itertools.product((-1.0, 0.0, 1.0), repeat=self.k)))
        self.offsets = params.step * grid
        self.current = (len(grid) - 1) // 2
        self.lower, self.upper = chain.lower[: self.k], chain.upper[: self.k]
        self.path: list[Array] = [self.start.copy()]
        self.points: list[Array] = [self.control(self.start[None])[0]]
        self.deadline = time.perf_counter() + settings.time_limit
        self.reached = False
        """Whether the control point reached X_g0."""

    def control(self, Q: Array) -> Array:
        """The control points (n, 3) of the configurations Q (n, dof), m (compiled; the
        tip, for a lattice of every joint, in numpy)."""
        Q = np.ascontiguousarray(Q, dtype=float)
        if self.k >= self.chain.dof:
            return self.chain.control_point(Q, self.k)
        out = np.empty((len(Q), 3))
        KC.frame_origins(Q, self.checker.arm, self.k + 1, out)
        return out

    @property
    def steps(self) -> int:
        return len(self.path) - 1

    def add(self, q: Array, x: Array | None = None) -> None:
        self.path.append(np.array(q, dtype=float))
        self.points.append(self.control(q[None])[0] if x is None else np.array(x))

    def repeats(self, x: Array) -> bool:
        """Sec. 4.3 step (9): is x within the repeat tolerance of a position passed?"""
        p = self.params
        pts = np.array(self.points[-p.repeat_window :] if p.repeat_window else self.points)
        return bool((((pts - x) ** 2).sum(axis=1) <= p.repeat_tolerance**2).any())

    def best(self, q: Array, x: Array, Xg: Array) -> tuple[Array, Array] | None:
        """Sec. 4.3 steps (4)-(7) on the lattice joints: the neighbours within the limits
        and out of collision, ranked by the selection rule, the first whose motion from q
        is free."""
        cand = np.repeat(q[None], len(self.offsets), axis=0)
        cand[:, : self.k] += self.offsets
        inside = np.all((cand[:, : self.k] >= self.lower) & (cand[:, : self.k] <= self.upper), 1)
        valid = inside.copy()
        valid[inside] = ~self.checker.in_collision(cand[inside])
        X = self.control(cand)
        p = self.params
        for i in select(self.field, X, x, Xg, p.selection, p.eq17_step).tolist():
            if valid[i] and (i == self.current or self.checker.free(q, cand[i])):
                return cand[i], X[i]
        return None

    def ended(self) -> tuple[bool, str] | None:
        """Whether the walk ends before its next step, and how: the control point at X_g0
        (then the last move, :meth:`finish`), the step budget or the time limit spent;
        None to go on."""
        p = self.params
        if self.near_goal(self.points[-1]):
            return self.finish()
        if self.steps >= p.max_steps:
            return False, f"step budget of {p.max_steps} spent"
        if self.out_of_time():
            return False, f"time limit of {self.settings.time_limit:g} s reached"
        return None

    def near_goal(self, x: Array) -> bool:
        return float(np.linalg.norm(x - self.goal)) <= self.params.goal_tolerance

    def out_of_time(self) -> bool:
        return time.perf_counter() > self.deadline

    def tree(self, x: Array) -> Tree:
        """The workspace RRT of Sec. 4.2.4 from x towards X_g0 over the ball cover, its
        samples in the ball of the arm's reach about joint 1."""
        p, o = self.params, self.shoulder
        tree = grow_tree(
            x - o,
            self.goal - o,
            self.centers - o,
            self.inflated,
            self.reach,
            p.rrt_step,
            p.rrt_iterations,
            self.rng,
        )
        return Tree(tree.nodes + o, tree.parents, tree.chosen)

    def bqga(self, q: Array, Xg: Array) -> Array | None:
        """Sec. 4.2.4's BQGA displacement of the lattice joints from q: the best in the
        box whose configuration is within the limits and out of collision, minimising |F|
        at its control point, its motion free (None: the arm stays)."""
        p, k = self.params, self.k
        lo = np.maximum(q[:k] - p.bqga_box, self.lower) - q[:k]
        hi = np.minimum(q[:k] + p.bqga_box, self.upper) - q[:k]

        def moved(lam: Array) -> Array:
            Q = np.repeat(q[None], len(lam), axis=0)
            Q[:, :k] += lam
            return Q

        def fitness(lam: Array) -> Array:
            if p.bqga_quantum > 0:
                lam = quantised(lam, p.bqga_quantum)
            Q = moved(lam)
            fit = np.full(len(lam), np.inf)
            ok = np.all((Q[:, :k] >= self.lower) & (Q[:, :k] <= self.upper), axis=1)
            ok[ok] = ~self.checker.in_collision(Q[ok])
            if ok.any():
                F = self.field.forces(self.control(Q[ok]), Xg)
                fit[ok] = np.sqrt((F * F).sum(axis=1))
            return fit

        res = bqga_minimise(
            fitness,
            lo,
            hi,
            p.bqga_population,
            p.bqga_generations,
            p.bqga_rotation,
            p.bqga_mutation,
            self.rng,
        )
        sols = res.solutions if p.bqga_quantum == 0 else quantised(res.solutions, p.bqga_quantum)
        tried: set[bytes] = set()
        for lam, fit in zip(sols, res.fitness, strict=True):
            if not np.isfinite(fit) or len(tried) >= BQGA_MOTION_TRIES:
                break
            if lam.tobytes() in tried or not np.any(lam):
                continue
            tried.add(lam.tobytes())
            target = moved(lam[None])[0]
            if self.checker.free(q, target):
                return target
        return None

    def begin(self) -> str | None:
        """The wrist joints' move to their goal values (``wrist = "goal"``); the reason
        the plan fails (a colliding start, as OMPL's planners say, or a move that is not
        free), or None."""
        if self.checker.colliding(self.start):
            return START_COLLIDES
        k, goal = self.k, self.goal_q
        if (
            self.settings.wrist != "goal"
            or goal is None
            or np.array_equal(self.start[k:], goal[k:])
        ):
            return None
        q = self.start.copy()
        q[self.k :] = self.goal_q[self.k :]
        if not self.checker.free(self.start, q):
            return "the move of joints beyond the lattice to their goal values is not free"
        self.add(q)
        return None

    def finish(self) -> tuple[bool, str]:
        """The last move, to the goal configuration, from where the walk reached X_g0."""
        self.reached = True
        q = self.path[-1]
        if self.goal_q is None:  # the paper's problem: the point is the goal
            return True, "reached the goal"
        if np.array_equal(q, self.goal_q):
            return True, "reached the goal configuration"
        if self.checker.free(q, self.goal_q):
            self.add(self.goal_q)
            return True, "reached the goal configuration"
        return False, "reached X_g0, but the last move, to the goal configuration, is not free"


def _invisible(params: PlannerParams, shoulder: Array, start_point: Array) -> Ball | None:
    """Sec. 4.2.3's invisible obstacle under ``params.invisible_at`` (as
    :func:`repro.planners.improved.invisible.invisible_obstacle`: at the arm's first joint,
    or at the start's control point, or none)."""
    radius = params.invisible_factor * params.link_radius
    if params.invisible_at == "off":
        return None
    at = start_point if params.invisible_at == "start_end" else shoulder
    return Ball(tuple(float(v) for v in at), radius)


REACH_STARTS = 16
"""Starts of the search for the control point's reach (:func:`control_reach`)."""


@functools.lru_cache(maxsize=32)
def control_reach(chain: Chain, k: int) -> float:
    """The control point's greatest distance from joint 1, m (the radius of the workspace
    RRT's samples; for the PUMA560 the ``Robot.reach`` of Table 1's closed form): joint 1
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
    starts = lo + (hi - lo) * (np.arange(REACH_STARTS)[:, None] + 0.5) / REACH_STARTS
    best = min(negative(x) for x in starts)
    for x in starts:
        res = minimize(negative, x, method="L-BFGS-B", bounds=list(zip(lo, hi, strict=True)))
        best = min(best, float(res.fun))
    return -best


def improved_walk(w: Walk) -> tuple[bool, str, list[int]]:
    """Fig. 1's loop, steps (3)-(9), on the arm's lattice: the dynamic virtual target,
    the neighbour step, and at a repeated control point the jump-out (BQGA's move, then
    the RRT's X_ggg for one step)."""
    p = w.params
    q, extreme, x_ggg = w.path[-1].copy(), [], None
    while (end := w.ended()) is None:
        x = w.points[-1]
        if x_ggg is not None:
            Xg, x_ggg = x_ggg, None
        elif p.virtual_target:
            Xg = virtual_target(x, w.goal, w.field, p, w.rng)
        else:
            Xg = w.goal
        choice = w.best(q, x, Xg)
        if choice is None:
            return False, f"no valid candidate at step {w.steps + 1}", extreme
        q_next, x_next = choice
        if not w.near_goal(x_next) and w.repeats(x_next):
            if len(extreme) >= p.max_jumpouts:
                return False, f"jump-out budget of {p.max_jumpouts} spent", extreme
            extreme.append(w.steps + 1)
            moved = w.bqga(q, Xg)
            if moved is not None:
                q = moved
                w.add(q)
            x_ggg = w.tree(w.points[-1]).target
            continue
        q = q_next
        w.add(q, x_next)
    return *end, extreme


def baseline_walk(w: Walk) -> tuple[bool, str, list[int]]:
    """Sec. 5.3's commonly used method on the arm's lattice: head for X_g0, and when
    trapped for a random node of a workspace RRT grown from the control point (as
    :func:`repro.planners.baseline.plan_baseline`)."""
    p = w.params
    q, traps = w.path[-1].copy(), []
    x_vt, vt_steps = None, 0
    while (end := w.ended()) is None:
        x = w.points[-1]
        if x_vt is not None and math.dist(x, x_vt) <= p.baseline_vt_tolerance:
            x_vt = None
        choice = w.best(q, x, w.goal if x_vt is None else x_vt)
        if choice is None:
            return False, f"no valid candidate at step {w.steps + 1}", traps
        q_next, x_next = choice
        stuck = w.repeats(x_next) and not w.near_goal(x_next)
        if stuck or (x_vt is not None and vt_steps >= p.baseline_vt_steps):
            if len(traps) >= p.max_jumpouts:
                return False, f"trap budget of {p.max_jumpouts} spent", traps
            traps.append(w.steps + 1)
            tree = w.tree(x)
            pick = 0 if len(tree.nodes) == 1 else int(w.rng.integers(1, len(tree.nodes)))
            x_vt, vt_steps = tree.nodes[pick], 0
            continue
        q = q_next
        w.add(q, x_next)
        if x_vt is not None:
            vt_steps += 1
    return *end, traps


WALKS = {"improved": (improved_walk, True), "baseline": (baseline_walk, False)}
"""The paper's planners on an arm: each walk and whether it has the invisible obstacle."""


def plan_lattice(
    name: str,
    world: ArmWorld,
    problem: ArmProblem,
    params: PlannerParams,
    settings: ArmSettings,
    seed: int,
) -> ArmPlan:
    """Plan with the paper's planner ``name`` (:data:`WALKS`) on ``world``; the rng is
    ``default_rng(seed)``."""
    t0 = time.perf_counter()
    walk_fn, invisible = WALKS[name]
    w = Walk(world, problem, params, settings, seed, invisible)
    why = w.begin()
    if why is None:
        ok, why, extreme = walk_fn(w)
    else:
        ok, extreme = False, []
    details = Details(
        moved_joints=w.k,
        reached_point=bool(w.reached),
        control_goal=tuple(float(x) for x in w.goal),
        field_balls=len(w.centers),
    )
    plan_s = time.perf_counter() - t0
    return ArmPlan(np.array(w.path), ok, why, extreme, w.checker, plan_s, details)
