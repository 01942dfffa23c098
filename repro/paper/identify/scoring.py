"""Teacher-forced scoring: the arm put exactly at each known state of Table 4, each reading
asked for its next move.

For one reading (a :class:`~repro.planners.params.PlannerParams`), :func:`score_reading`
builds the planner's own set-up on Sec. 5.2's world (:func:`repro.planners.lattice_walk.setup`
with the invisible obstacle of Sec. 4.2.3), and at each transition of
:mod:`.states` draws the virtual target of Sec. 4.2.1 (random: ``draws`` times, each draw
its own stream of ``SeedSequence(seed).spawn``; the same streams for every reading) and
records the neighbour that Sec. 4.3 steps (4)-(7) choose (:meth:`NeighbourSearch.best`), or
for the jump-outs BQGA's move (:func:`repro.planners.improved.jump_out.bqga_move`).  Without
the virtual target a step is deterministic and is evaluated once.

A Jacobian reading (:mod:`.jacobian`) is scored the same way with step (7) replaced by
:class:`.jacobian.JacobianSearch` (``jac``); its jump-outs are the planner's.  This module
is the reference of the batched scoring of every reading (:mod:`.batch`).

A reading's score (:func:`log_score`) is the sum of log-probabilities of the paper's moves,
each probability floored at 1 / (2 draws) so that one impossible move does not hide the rest.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections import Counter
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from ...planners.improved.invisible import invisible_obstacle
from ...planners.improved.jump_out import bqga_move
from ...planners.improved.virtual_target import virtual_target
from ...planners.lattice_walk import Setup, setup
from ...planners.params import PlannerParams
from ...planners.rrt import grow_tree
from ...robot.kinematics import wrist_centre
from ...robot.model import PUMA560
from ...scenarios.load import load_scenario
from ...studies.stats import wilson
from ...world.analytic import AnalyticWorld
from .jacobian import JacobianSearch
from .states import (
    AFTER,
    JUMP,
    REPEAT,
    TUBE,
    Transition,
    can_reach_row19,
    in_tube,
    joints,
    position,
)

Array = npt.NDArray[np.float64]
DRAWS = 200
"""Draws of the virtual target (and of BQGA) per transition."""
SEED = 2020
"""The root of every draw's stream."""
SCENARIO = "paper-5.2"
"""Table 4 is the path of Sec. 5.2."""
JUMP_TOLERANCE = 2e-3
"""A continuous BQGA move counts as the paper's when its wrist centre is within this of the
next row's, m (Table 4 prints 0.1 mm; one lambda-step moves the wrist about 13 mm)."""


def floor(draws: int = DRAWS) -> float:
    """The probability floor of :func:`log_score`: 1 / (2 draws)."""
    return 1.0 / (2 * draws)


@dataclass
class Outcome:
    """One transition under one reading: how often the paper's move was taken (``hits``)
    of ``draws``, and what was chosen (lattice moves in lambda, or "repeat", counted)."""

    hits: int = 0
    draws: int = 0
    chosen: Counter = field(default_factory=Counter)

    @property
    def probability(self) -> float:
        return self.hits / self.draws if self.draws else math.nan

    def interval(self) -> tuple[float, float, float]:
        """The probability with its Wilson 95 % interval."""
        return wilson(self.hits, self.draws)

    def add(self, hit: bool, what: object) -> None:
        """Count one draw: whether the paper's move was taken, and what was chosen."""
        self.hits += hit
        self.draws += 1
        self.chosen[str(what)] += 1


def log_score(probabilities: list[float], draws: int = DRAWS) -> float:
    """Sum of log(max(p, floor)) over the transitions (:func:`floor`)."""
    lo = floor(draws)
    return float(sum(math.log(max(p, lo)) for p in probabilities))


class Probe:
    """Sec. 5.2's scenario on the analytic world, and the planner's set-up per reading."""

    def __init__(self, robot=PUMA560) -> None:
        self.scenario = load_scenario(SCENARIO)
        self.robot = robot
        self._worlds: dict[float, AnalyticWorld] = {}
        self._last: tuple[PlannerParams, Setup] | None = None
        self.boxes: dict[tuple, tuple] = {}
        self.after: dict[tuple, list[Array]] = {}
        """The X_ggg draws of the step after a jump-out (:func:`after_targets`)."""
        """The jump-outs' valid lattice boxes (:func:`.jumps.valid_box`), by (row, lambda,
        box, link radius)."""

    def setup(self, params: PlannerParams) -> Setup:
        """The improved planner's set-up for ``params`` (seed 0; draws bring their own
        streams, and no transition changes the set-up, so the last one is reused)."""
        if self._last is not None and self._last[0] == params:
            return self._last[1]
        r = params.link_radius
        if r not in self._worlds:
            self._worlds[r] = AnalyticWorld(self.scenario.balls, r)
        problem = self.scenario.problem
        invisible = invisible_obstacle(params, self.robot, problem.start)
        st = setup(self._worlds[r], problem, params, 0, self.robot, invisible)
        self._last = (params, st)
        return st


def after_targets(probe: Probe, st: Setup, tr: Transition, draws: int, seed: int) -> list[Array]:
    """The targets of the step after a jump-out: ``draws`` of the RRT's X_ggg grown from row
    ``tr.a`` (Sec. 4.2.4: the tree depends on the balls, the link radius and the RRT's
    settings, not on the rest of the reading, so every reading sees the same draws, each
    its own stream)."""
    p = st.params
    key = (tr.a, draws, seed, p.link_radius, p.rrt_step, p.rrt_iterations)
    if key not in probe.after:
        x, reach = position(tr.a, st.robot), st.robot.reach
        grow = [st.goal, st.centers, st.inflated, reach, p.rrt_step, p.rrt_iterations]
        probe.after[key] = [
            grow_tree(x, *grow, rng).target for rng in _streams(draws, seed, [tr.a, tr.b])
        ]
    return probe.after[key]


def after_jump(probe: Probe, st: Setup, tr: Transition, draws: int, seed: int) -> Outcome:
    """The step after a jump-out (sg = 1): heading for each X_ggg draw
    (:func:`after_targets`), the paper's move taken and no repeat."""
    T, x = joints(tr.a), position(tr.a, st.robot)
    out = Outcome()
    targets = after_targets(probe, st, tr, draws, seed)
    judged: dict[tuple[float, ...] | None, tuple[bool, object]] = {}
    for choice in st.search.best_towards(T, x, targets):
        key = None if choice is None else tuple(choice[0])
        if key not in judged:  # a neighbour is judged once, however many draws choose it
            judged[key] = judge(st, tr, T, choice)
        out.add(*judged[key])
    return out


def judge(
    st: Setup, tr: Transition, T: Array, choice: tuple[Array, Array] | None
) -> tuple[bool, object]:
    """Whether the step from T to ``choice`` (joints, end point; None: no valid neighbour)
    is the paper's at ``tr`` (for a REPEAT: whether step (9) fires), and what was chosen
    (the lattice move in lambda, "repeat" or "none")."""
    if choice is None:
        return False, "none"
    q, x_next = choice
    repeat = _repeats(st, tr, x_next)
    move = _lattice(q, T, st.params.step)
    what = "repeat" if repeat else move
    if tr.kind == REPEAT:
        return repeat, what
    return (not repeat and move == tr.move), what


def _repeats(st: Setup, tr: Transition, x_next: Array) -> bool:
    """Step (9) at ``tr``: ``x_next`` within the repeat tolerance of a passed known row
    (:func:`passed`), away from the goal."""
    p = st.params
    return (
        any(
            np.linalg.norm(x_next - position(v, st.robot)) <= p.repeat_tolerance
            for v in passed(tr, p.repeat_window)
        )
        and np.linalg.norm(x_next - st.goal) > p.goal_tolerance
    )


def _target(st: Setup, x: Array, rng: np.random.Generator) -> Array:
    """Step (3)'s target X_g: the dynamic virtual target, or the goal without it."""
    if st.params.virtual_target:
        return virtual_target(x, st.goal, st.search.field, st.params, rng)
    return st.goal


def _lattice(q: Array, T: Array, step: float) -> tuple[int, int, int] | None:
    """The move q - T in whole multiples of ``step``, or None when it is not on the lattice."""
    m = (np.asarray(q) - T) / step
    r = np.rint(m)
    return tuple(int(v) for v in r) if np.all(np.abs(m - r) < 1e-6) else None  # type: ignore[return-value]


@functools.lru_cache(maxsize=64)
def _children(draws: int, seed: int, tag: tuple[int, ...]) -> tuple[np.random.SeedSequence, ...]:
    return tuple(np.random.SeedSequence([seed, *tag]).spawn(draws))


def _streams(draws: int, seed: int, tag: list[int]) -> list[np.random.Generator]:
    """Each draw's own stream (``SeedSequence([seed, *tag]).spawn(draws)``), fresh."""
    return [np.random.default_rng(s) for s in _children(draws, seed, tuple(tag))]


@functools.lru_cache(maxsize=64)
def _uniforms(draws: int, seed: int, tag: tuple[int, ...], m: int) -> Array:
    u = np.array([rng.random(m) for rng in _streams(draws, seed, list(tag))]).reshape(draws, m)
    u.setflags(write=False)
    return u


def stream_uniforms(draws: int, seed: int, tag: list[int], m: int) -> Array:
    """The first ``m`` uniforms of each draw's stream (:func:`_streams`), (draws, m)
    (read-only): the virtual target's arc lengths are vt_range_min + (vt_range_max -
    vt_range_min) u, one u per step, as ``rng.uniform`` draws them."""
    return _uniforms(draws, seed, tuple(tag), m)


def with_jacobian(st: Setup, jac: tuple[str, str] | None) -> Setup:
    """The set-up with step (7) under the Jacobian reading ``jac`` (rule, force points),
    or unchanged for None."""
    if jac is None:
        return st
    return dataclasses.replace(st, search=JacobianSearch(st.search, *jac))


def passed(tr: Transition, window: int) -> tuple[int, ...]:
    """The known rows that step (9) compares with at ``tr``: all passed (``window`` 0) or
    those among the last ``window`` positions (rows a - window + 1 .. a)."""
    return tuple(v for v in tr.visited if window == 0 or v > tr.a - window)


def one_step(st: Setup, tr: Transition, rng: np.random.Generator) -> tuple[bool, object]:
    """One draw of a MOVE or REPEAT transition: (the paper's move taken, what was chosen)."""
    T, x = joints(tr.a), position(tr.a, st.robot)
    return judge(st, tr, T, st.search.best(T, x, _target(st, x, rng)))


def tube_walk(st: Setup, rng: np.random.Generator) -> tuple[bool, object]:
    """One forward walk of 16 steps from row 3 (steps 3-9 of Sec. 4.3, without jump-outs):
    whether it stays in the tube of rows 3 -> 19 (:func:`.states.in_tube`), and the step at
    which it left it."""
    T = joints(3)
    x = position(3, st.robot)
    passed_walk = [position(k, st.robot) for k in (0, 1, 2, 3)]
    walk: list[tuple[int, int, int]] = []
    for i in range(16):
        choice = st.search.best(T, x, _target(st, x, rng))
        if choice is None:
            return False, f"stuck@{i + 1}"
        q, x_next = choice
        window = st.params.repeat_window
        recent = passed_walk[-window:] if window else passed_walk
        if any(np.linalg.norm(x_next - p) <= st.params.repeat_tolerance for p in recent):
            return False, f"repeat@{i + 1}"
        s = _lattice(q, np.zeros(3), st.params.step)
        walk.append(s)  # type: ignore[arg-type]
        if not can_reach_row19(walk):
            return False, f"left@{i + 1}"
        T, x = q, x_next
        passed_walk.append(x_next)
    return in_tube(walk), "tube" if in_tube(walk) else f"ended at {walk[-1]}"


def jump(st: Setup, tr: Transition, rng: np.random.Generator) -> tuple[bool, object]:
    """One draw of a jump-out (Sec. 4.2.4) at row ``tr.a``: the target that the trapped
    step drew, then BQGA's move; the paper's when it is the lattice move to row ``tr.b``
    (``bqga_quantum`` > 0) or lands within :data:`JUMP_TOLERANCE` of it (continuous)."""
    T, x = joints(tr.a), position(tr.a, st.robot)
    Xg = _target(st, x, rng)
    q = bqga_move(st.search, T, Xg, st.params, rng)
    if q is None:
        return False, "none"
    move = _lattice(q, T, st.params.step)
    q6 = np.zeros(6)
    q6[:3] = q
    near = np.linalg.norm(wrist_centre(q6, st.robot) - position(tr.b, st.robot)) <= JUMP_TOLERANCE
    return bool(move == tr.move or near), move if move is not None else "off-lattice"


def score_transition(
    probe: Probe,
    params: PlannerParams,
    tr: Transition,
    draws: int = DRAWS,
    seed: int = SEED,
    jac: tuple[str, str] | None = None,
) -> Outcome:
    """The paper's move's frequency at ``tr`` under ``params`` (and the Jacobian rule
    ``jac`` for step 7, when given; the jump-outs stay the planner's)."""
    st = probe.setup(params)
    if tr.kind != JUMP:
        st = with_jacobian(st, jac)
    if tr.kind == AFTER:
        return after_jump(probe, st, tr, draws, seed)
    deterministic = not params.virtual_target and tr.kind != JUMP
    n = 1 if deterministic else draws
    tag = [tr.a, tr.b]  # the draw streams' tag: the same for every reading
    out = Outcome()
    for rng in _streams(n, seed, tag):
        if tr.kind == TUBE:
            hit, what = tube_walk(st, rng)
        elif tr.kind == JUMP:
            hit, what = jump(st, tr, rng)
        else:
            hit, what = one_step(st, tr, rng)
        out.add(hit, what)
    return out


def score_reading(
    probe: Probe,
    params: PlannerParams,
    transitions: tuple[Transition, ...],
    draws: int = DRAWS,
    seed: int = SEED,
    jac: tuple[str, str] | None = None,
) -> dict[str, Outcome]:
    """Every transition's :class:`Outcome` under ``params`` (and ``jac``), by name."""
    return {tr.name: score_transition(probe, params, tr, draws, seed, jac) for tr in transitions}
