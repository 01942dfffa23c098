"""Planner-independent features of a scenario: the geometry of the straight start-to-goal
line against each ball.

The two published scenarios (Sec. 5.1, 5.2) share a shape that any potential field feels:
the straight line from the start's end point to X_g0 misses every ball and passes through or
near its influence zone, never through its centre.  These features say how close a
scenario is to that shape, with no planner involved:

* ``length``: the straight start-goal distance, m;
* per ball, ``radius`` (m), ``ratio`` = (closest approach of the start-goal *segment* to the
  ball's centre) / radius (< 1: the line passes through the ball; 1.13 for Sec. 5.1), and
  ``along`` = where along the segment that closest approach lies (0 = start, 1 = goal);
* ``goal_gap``: the smallest distance from X_g0 to a ball's influence zone, b r_i from its
  surface for the default b (> 0: the goal lies outside every zone), m.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..planners.field import influence_distances
from ..planners.params import PlannerParams
from ..robot.kinematics import wrist_centre
from ..world.collision import segment_closest
from .model import Scenario


@dataclass(frozen=True)
class Features:
    """The features of one scenario (ball arrays in the scenario's ball order)."""

    name: str
    length: float
    radius: tuple[float, ...]
    ratio: tuple[float, ...]
    along: tuple[float, ...]
    goal_gap: float

    @property
    def through(self) -> int:
        """How many balls the straight start-goal line passes through."""
        return sum(r < 1.0 for r in self.ratio)


def closest_approach(x0: np.ndarray, goal: np.ndarray, c: np.ndarray) -> tuple[float, float]:
    """(distance, along): the segment x0-goal's closest approach to the point c, m, and
    the fraction of the way from x0 where it lies."""
    dist, t = segment_closest(x0, goal, np.asarray(c, dtype=float)[None])
    return float(dist[0]), float(t[0])


def features(scenario: Scenario, params: PlannerParams | None = None) -> Features:
    """The features of ``scenario`` (influence zones for ``params``, default the defaults)."""
    p = params or PlannerParams()
    x0 = wrist_centre(np.asarray(scenario.start, dtype=float)[:3])
    goal = np.asarray(scenario.goal, dtype=float)
    radius, ratio, along = [], [], []
    gaps = [np.inf]
    for b in scenario.balls:
        c = np.asarray(b.center, dtype=float)
        dist, t = closest_approach(x0, goal, c)
        radius.append(float(b.radius))
        ratio.append(dist / b.radius)
        along.append(t)
        rho0 = float(influence_distances([b.radius], p.b, p.rho0_from)[0])
        gaps.append(float(np.linalg.norm(goal - c)) - b.radius - rho0)
    return Features(
        scenario.name,
        float(np.linalg.norm(goal - x0)),
        tuple(radius),
        tuple(ratio),
        tuple(along),
        float(min(gaps)),
    )
