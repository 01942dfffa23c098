"""The invisible obstacle of Sec. 4.2.3.

The paper puts an invisible obstacle at "the initial joint angle portion" so that the arm
is pushed away from its own base.  It is read as the arm's first joint: a ball at the base
origin (frame 1) of radius ``invisible_factor`` x the link radius, which takes part in every
repulsion and in no collision check.  (The literal alternative, a ball at the start end
point, puts the end at the ball's centre, makes the arm flee its start and contradicts
Table 4.)
"""

from __future__ import annotations

from ...robot.model import PUMA560, Robot
from ...world.obstacles import Ball
from ..params import PlannerParams


def invisible_obstacle(params: PlannerParams, robot: Robot = PUMA560) -> Ball:
    """Sec. 4.2.3 read as the arm's first joint: a ball at the base origin (frame 1)."""
    return Ball((0.0, 0.0, 0.0), params.invisible_factor * params.link_radius)
