"""Seeded generator of comparison scenarios for Tables 5-7.

The paper ran six comparisons each with one, two and three or more obstacles and never says
what they were.  This generator makes scenarios of the same kind as Sec. 5.1 and 5.2:

* the start is T0 of Table 3;
* the goal is the wrist centre of a random configuration drawn from ``goal_joint_ranges``,
  between ``min_goal_distance`` and ``max_goal_distance`` from the start, whose whole arm
  is collision-free with at least ``margin`` of clearance (so a collision-free goal
  configuration exists).  The ranges hold the goal configurations the planner reaches in
  Sec. 5.1 and 5.2 (about (-0.9, -1.6, 0.2) and (-0.9, -1.7, -0.5) rad): goals in front of
  and above the start, reached without flipping the elbow or turning the base round;
* each ball sits near the straight line from the start's end point to the goal (at a
  fraction ``along`` of the way, displaced by at most ``max_offset`` per axis), so it lies
  between start and goal, and that line crosses its influence zone (b r from its surface,
  default b), so it matters;
* the start's clearance is at least ``margin``; the goal lies outside every ball's
  influence zone (b r_i from the surface, for the default b) by ``margin``; no ball comes
  within ``base_clearance`` of the vertical axis of the base (the pedestal); balls do not
  overlap one another.

Scenario i of a table's set gets its own stream ``SeedSequence([seed, lo, hi]).spawn(n)[i]``
(lo, hi: that table's ball counts), so the same seed gives the same files, byte for byte.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..atomic import write_text_atomic
from ..errors import ReproError
from ..planners.params import PlannerParams
from ..robot.kinematics import wrist_centre
from ..robot.model import PUMA560
from ..world.analytic import AnalyticWorld
from ..world.collision import segment_ball_distance
from ..world.obstacles import Ball
from .load import parse_scenario
from .model import T0, Scenario


@dataclass(frozen=True)
class GeneratorSettings:
    """Constraints of generated scenarios (m)."""

    radius_min: float = 0.08
    radius_max: float = 0.20
    along_min: float = 0.3
    along_max: float = 0.7
    max_offset: float = 0.12
    min_goal_distance: float = 0.6
    max_goal_distance: float = 1.2
    margin: float = 0.03
    base_clearance: float = 0.15
    goal_joint_ranges: tuple[tuple[float, float], ...] = ((-1.4, 1.4), (-2.4, -0.6), (-0.8, 0.8))
    max_tries: int = 2000


def _goal(rng: np.random.Generator, s: GeneratorSettings) -> np.ndarray:
    x0 = wrist_centre(np.zeros(3))
    for _ in range(s.max_tries):
        lo, hi = np.array(s.goal_joint_ranges).T
        q = rng.uniform(np.maximum(lo, PUMA560.lower[:3]), np.minimum(hi, PUMA560.upper[:3]))
        g = wrist_centre(q)
        if s.min_goal_distance <= np.linalg.norm(g - x0) <= s.max_goal_distance:
            return q
    raise ReproError("generator: no goal found; relax the goal distance range")


def satisfies(
    scenario: Scenario, q_goal: np.ndarray | None, s: GeneratorSettings, params: PlannerParams
) -> list[str]:
    """The constraints a generated scenario breaks (empty when it is fine)."""
    problems = []
    balls = scenario.balls
    world = AnalyticWorld(balls, params.link_radius)
    start = np.asarray(scenario.start)
    goal = np.asarray(scenario.goal)
    if float(world.clearance(start)) < s.margin:
        problems.append("start clearance below margin")
    if q_goal is not None and float(world.clearance(q_goal)) < s.margin:
        problems.append("goal configuration clearance below margin")
    x0 = wrist_centre(start)
    for i, b in enumerate(balls):
        c = b.c
        if np.linalg.norm(goal - c) - b.radius <= params.b * b.radius + s.margin:
            problems.append(f"goal inside the influence zone of ball {i}")
        if np.hypot(c[0], c[1]) <= b.radius + s.base_clearance:
            problems.append(f"ball {i} overlaps the base")
        # between start and goal: the projection on the start-goal line lies inside it
        u = float((c - x0) @ (goal - x0) / np.dot(goal - x0, goal - x0))
        if not 0.0 < u < 1.0:
            problems.append(f"ball {i} is not between start and goal")
        # it matters: the straight start-goal line crosses its influence zone
        line = float(segment_ball_distance(x0, goal, c[None])[0])
        if line - b.radius > params.b * b.radius:
            problems.append(f"ball {i} is too far from the straight start-goal line to matter")
        for j in range(i):
            if np.linalg.norm(c - balls[j].c) < b.radius + balls[j].radius:
                problems.append(f"balls {j} and {i} overlap")
    return problems


def generate(
    n_balls: int, rng: np.random.Generator, name: str, s: GeneratorSettings | None = None
) -> tuple[Scenario, np.ndarray]:
    """One scenario with ``n_balls`` balls; returns it with its goal configuration."""
    s = s or GeneratorSettings()
    params = PlannerParams()
    x0 = wrist_centre(np.zeros(3))
    for _ in range(s.max_tries):
        q_goal = _goal(rng, s)
        goal = wrist_centre(q_goal)
        balls: list[Ball] = []
        for _ in range(50 * n_balls):
            if len(balls) == n_balls:
                break
            along = rng.uniform(s.along_min, s.along_max)
            offset = rng.uniform(-s.max_offset, s.max_offset, 3)
            c = x0 + along * (goal - x0) + offset
            r = float(rng.uniform(s.radius_min, s.radius_max))
            cand = Scenario(name, tuple(goal), T0, tuple(balls) + (Ball(tuple(c), r),))
            if not satisfies(cand, q_goal, s, params):
                balls.append(Ball(tuple(float(v) for v in np.round(c, 4)), round(r, 4)))
        if len(balls) == n_balls:
            sc = Scenario(name, tuple(float(v) for v in np.round(goal, 4)), T0, tuple(balls))
            if not satisfies(sc, q_goal, s, params):
                return sc, q_goal
    raise ReproError(f"generator: could not place {n_balls} balls; relax the settings")


def to_toml(scenario: Scenario, comment: str = "") -> str:
    """The scenario as TOML text in the documented format."""

    def vec(v) -> str:
        return "[" + ", ".join(f"{x:.4f}" for x in v) + "]"

    lines = [f"# {comment}"] if comment else []
    lines += [
        f'name = "{scenario.name}"',
        f"goal = {vec(scenario.goal)}",
        f"start = {vec(scenario.start)}",
    ]
    for b in scenario.obstacles:
        lines += ["", "[[obstacles]]", f"center = {vec(b.center)}", f"radius = {b.radius:.4f}"]
    return "\n".join(lines) + "\n"


TABLE_SETS = {"table5": (1, 1), "table6": (2, 2), "table7": (3, 4)}
"""Balls per scenario for each table: (fewest, most); Table 7 alternates 3 and 4."""


def write_set(folder: Path, table: str, count: int, seed: int) -> list[Path]:
    """Write ``count`` scenarios for ``table`` (table5/6/7) into ``folder``; return paths."""
    if table not in TABLE_SETS:
        raise ReproError(f"unknown set {table!r}; use one of {', '.join(TABLE_SETS)}")
    lo, hi = TABLE_SETS[table]
    # each table gets its own entropy, each scenario its own spawned stream
    streams = np.random.SeedSequence([seed, lo, hi]).spawn(count)
    paths = []
    for i, ss in enumerate(streams, start=1):
        n = lo if lo == hi else (lo if i % 2 else hi)
        name = f"{table}-s{i}"
        sc, _ = generate(n, np.random.default_rng(ss), name)
        text = to_toml(sc, f"generated by `repro scenarios {table} --seed {seed}`, scenario {i}")
        parse_scenario(text, name)  # the loader's own validation must accept it
        path = Path(folder) / f"s{i}.toml"
        write_text_atomic(path, text)
        paths.append(path)
    return paths


def write_random(folder: Path, n_balls: int, count: int, seed: int, prefix: str) -> list[Path]:
    """``count`` scenarios with ``n_balls`` balls each, for users' own studies."""
    streams = np.random.SeedSequence(seed).spawn(count)
    paths = []
    for i, ss in enumerate(streams, start=1):
        name = f"{prefix}-{n_balls}b-s{i}"
        sc, _ = generate(n_balls, np.random.default_rng(ss), name)
        path = Path(folder) / f"{name}.toml"
        write_text_atomic(path, to_toml(sc, f"generated with seed {seed}, scenario {i}"))
        paths.append(path)
    return paths
