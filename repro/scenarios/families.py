"""The two families of generated comparison scenarios, and the constraints they share.

The paper never gives the scenarios of Tables 5-7.  Two families stand in for them:

``paper-like`` (Tables 5-7 come from it)
    Each ball is placed by the planner-independent features of the two published scenarios
    (:mod:`.features`), drawn from documented ranges that cover them, widened modestly:

    =====================================  ==================  ============================
    feature                                Sec. 5.1 / 5.2      range drawn from
    =====================================  ==================  ============================
    start-goal length, m                   0.929 / 1.201       [0.85, 1.30]
    ball radius, m                         0.25 / 0.12-0.25    [0.10, 0.28]
    closest approach of the line / radius  1.13 / 1.98-2.61    [1.05, 2.80] (line misses)
    where along the line (0 start, 1 goal) 0.49 / 0.17-0.67    [0.12, 0.72]
    goal to nearest influence zone, m      0.055 / 0.132       >= margin (0.03)
    =====================================  ==================  ============================

    The centre sits at ``ratio * r`` from the point ``along`` of the way from start to
    goal, in a uniformly random direction perpendicular to the line, so the straight line
    misses every ball and passes through or near its influence zone, as in both published
    scenarios.

``head-on`` (the first generator, kept as a harder family)
    Each ball sits near the straight line (at a fraction in [0.3, 0.7] of the way, shifted
    by at most 0.12 m per axis), radius in [0.08, 0.20] m, and the line must cross its
    influence zone; so many balls sit on the line, the textbook local minimum of any
    potential field, which neither published scenario has.

Both: the start is T0 of Table 3; the goal is the wrist centre of a random configuration
in ``goal_joint_ranges`` (goals in front of and above the start, reached without flipping
the elbow or turning the base round, like the planner's goal configurations in Sec. 5.1 and
5.2) at a start-goal distance in the family's range, whose whole arm is collision-free by
``margin``; the start's clearance is at least ``margin``; the goal lies outside every
ball's influence zone (b r_i, default b) by ``margin``; no ball comes within
``base_clearance`` of the base's vertical axis; balls do not overlap.  No constraint looks
at a planner's outcome.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..planners.field import influence_distances
from ..planners.params import PlannerParams
from ..robot.kinematics import arm_points
from ..world.collision import arm_clearance, segment_ball_distance
from ..world.obstacles import ball_arrays
from .features import closest_approach
from .model import Scenario

GOAL_JOINT_RANGES = ((-1.4, 1.4), (-2.4, -0.6), (-0.8, 0.8))
"""Goal configurations are drawn from these joint 1-3 ranges, rad."""


@dataclass(frozen=True)
class SharedSettings:
    """The constraints both families share (m); goals at a start-goal distance in
    [min_goal_distance, max_goal_distance]."""

    min_goal_distance: float
    max_goal_distance: float
    margin: float = 0.03
    base_clearance: float = 0.15
    goal_joint_ranges: tuple[tuple[float, float], ...] = GOAL_JOINT_RANGES
    max_tries: int = 2000


@dataclass(frozen=True)
class HeadOnSettings(SharedSettings):
    """Constraints of the ``head-on`` family (m)."""

    min_goal_distance: float = 0.6
    max_goal_distance: float = 1.2
    radius_min: float = 0.08
    radius_max: float = 0.20
    along_min: float = 0.3
    along_max: float = 0.7
    max_offset: float = 0.12


@dataclass(frozen=True)
class PaperLikeSettings(SharedSettings):
    """Feature ranges of the ``paper-like`` family (the table in the module docstring)."""

    min_goal_distance: float = 0.85
    max_goal_distance: float = 1.30
    radius_min: float = 0.10
    radius_max: float = 0.28
    ratio_min: float = 1.05
    ratio_max: float = 2.80
    along_min: float = 0.12
    along_max: float = 0.72


Settings = HeadOnSettings | PaperLikeSettings


@functools.lru_cache(maxsize=64)
def _arm(q: tuple[float, ...]) -> np.ndarray:
    """The arm points of configuration ``q`` (:func:`repro.robot.kinematics.arm_points`),
    read-only: the generator checks each candidate ball against the same start and goal
    configuration, so their points are computed once."""
    pts = arm_points(np.asarray(q, dtype=float))
    pts.setflags(write=False)
    return pts


def common_problems(
    scenario: Scenario, q_goal: np.ndarray | None, s: Settings, params: PlannerParams
) -> list[str]:
    """The constraints both families share that ``scenario`` breaks (empty when fine); the
    clearances are the analytic world's (:meth:`repro.world.AnalyticWorld.clearance`)."""
    problems = []
    balls = scenario.balls
    centers, radii = ball_arrays(balls)
    goal = np.asarray(scenario.goal)

    def clearance(q) -> float:
        return float(arm_clearance(_arm(tuple(q)), centers, radii, float(params.link_radius)))

    if clearance(scenario.start) < s.margin:
        problems.append("start clearance below margin")
    if q_goal is not None and clearance(q_goal) < s.margin:
        problems.append("goal configuration clearance below margin")
    rho0 = influence_distances([b.radius for b in balls], params.b, params.rho0_from)
    for i, b in enumerate(balls):
        c = b.c
        if np.linalg.norm(goal - c) - b.radius <= rho0[i] + s.margin:
            problems.append(f"goal inside the influence zone of ball {i}")
        if np.hypot(c[0], c[1]) <= b.radius + s.base_clearance:
            problems.append(f"ball {i} overlaps the base")
        for j in range(i):
            if np.linalg.norm(c - balls[j].c) < b.radius + balls[j].radius:
                problems.append(f"balls {j} and {i} overlap")
    return problems


def head_on_problems(
    scenario: Scenario, q_goal: np.ndarray | None, s: HeadOnSettings, params: PlannerParams
) -> list[str]:
    """What ``scenario`` breaks of the ``head-on`` family's constraints."""
    problems = common_problems(scenario, q_goal, s, params)
    x0 = _arm(tuple(scenario.start[:3]))[3]
    goal = np.asarray(scenario.goal)
    rho0 = influence_distances([b.radius for b in scenario.balls], params.b, params.rho0_from)
    centers, _ = ball_arrays(scenario.balls)
    lines = segment_ball_distance(x0, goal, centers)  # each centre's, in one call
    for i, b in enumerate(scenario.balls):
        c = b.c
        # between start and goal: the projection on the start-goal line lies inside it
        u = float((c - x0) @ (goal - x0) / np.dot(goal - x0, goal - x0))
        if not 0.0 < u < 1.0:
            problems.append(f"ball {i} is not between start and goal")
        # it matters: the straight start-goal line crosses its influence zone
        if float(lines[i]) - b.radius > rho0[i]:
            problems.append(f"ball {i} is too far from the straight start-goal line to matter")
    return problems


def paper_like_problems(
    scenario: Scenario, q_goal: np.ndarray | None, s: PaperLikeSettings, params: PlannerParams
) -> list[str]:
    """What ``scenario`` breaks of the ``paper-like`` family's feature ranges and the shared
    constraints.  (Centres are rounded to 0.1 mm when written, so the ranges are checked
    with that much slack.)"""
    problems = common_problems(scenario, q_goal, s, params)
    x0 = _arm(tuple(scenario.start[:3]))[3]
    goal = np.asarray(scenario.goal)
    length = float(np.linalg.norm(goal - x0))
    if not s.min_goal_distance - 1e-3 <= length <= s.max_goal_distance + 1e-3:
        problems.append(f"start-goal length {length:.3f} m outside the family's range")
    for i, b in enumerate(scenario.balls):
        dist, t = closest_approach(x0, goal, b.c)
        tol = 1e-3 / b.radius
        if not s.ratio_min - tol <= dist / b.radius <= s.ratio_max + tol:
            problems.append(f"ball {i}: line offset / radius {dist / b.radius:.3f} out of range")
        if not s.along_min - 1e-3 <= t <= s.along_max + 1e-3:
            problems.append(f"ball {i}: closest approach at {t:.3f} of the way, out of range")
        if not s.radius_min - 1e-4 <= b.radius <= s.radius_max + 1e-4:
            problems.append(f"ball {i}: radius {b.radius:.4f} m out of range")
    return problems


def head_on_ball(
    rng: np.random.Generator, x0: np.ndarray, goal: np.ndarray, s: HeadOnSettings
) -> tuple[np.ndarray, float]:
    """A candidate ball of the ``head-on`` family: (centre, radius)."""
    along = rng.uniform(s.along_min, s.along_max)
    offset = rng.uniform(-s.max_offset, s.max_offset, 3)
    c = x0 + along * (goal - x0) + offset
    return c, float(rng.uniform(s.radius_min, s.radius_max))


def paper_like_ball(
    rng: np.random.Generator, x0: np.ndarray, goal: np.ndarray, s: PaperLikeSettings
) -> tuple[np.ndarray, float]:
    """A candidate ball of the ``paper-like`` family: (centre, radius), its centre at
    ``ratio * r`` from the line at ``along``, in a random direction perpendicular to it."""
    r = float(rng.uniform(s.radius_min, s.radius_max))
    ratio = rng.uniform(s.ratio_min, s.ratio_max)
    along = rng.uniform(s.along_min, s.along_max)
    u = (goal - x0) / np.linalg.norm(goal - x0)
    v = rng.normal(size=3)
    v -= (v @ u) * u  # perpendicular to the line
    v /= np.linalg.norm(v)
    return x0 + along * (goal - x0) + ratio * r * v, r


@dataclass(frozen=True)
class Family:
    """A scenario family: its settings, its ball proposal and its constraints."""

    name: str
    settings: Settings
    propose: Callable[[np.random.Generator, np.ndarray, np.ndarray, Settings], tuple]
    problems: Callable[[Scenario, np.ndarray | None, Settings, PlannerParams], list[str]]
    summary: str


FAMILIES = {
    "paper-like": Family(
        "paper-like",
        PaperLikeSettings(),
        paper_like_ball,
        paper_like_problems,
        "the straight line misses every ball and passes near its influence zone, as in "
        "Sec. 5.1 and 5.2",
    ),
    "head-on": Family(
        "head-on",
        HeadOnSettings(),
        head_on_ball,
        head_on_problems,
        "balls near the straight line, often on it (the textbook local minimum)",
    ),
}
"""The generated families by name; Tables 5-7 come from ``paper-like``."""
TABLE_FAMILY = "paper-like"
