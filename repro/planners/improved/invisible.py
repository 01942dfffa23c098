"""The invisible obstacle of Sec. 4.2.3.

The paper puts an invisible obstacle at "the initial joint angle portion" so that the arm
is pushed away from its own base.  It is read as the arm's first joint: a ball at the base
origin (frame 1) of radius ``invisible_factor`` x the link radius, which takes part in every
repulsion and in no collision check.  (The literal alternative, a ball at the start end
point, puts the end at the ball's centre, makes the arm flee its start and contradicts
Table 4.)  ``invisible_at`` names the reading: ``"base"`` (this one), ``"start_end"`` (the
literal alternative, a ball centred on the start's end point) or ``"off"`` (none: an
ablation).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ...robot.chain import Chain
from ...robot.kinematics import wrist_centre
from ...robot.model import PUMA560
from ...world.obstacles import Ball
from ..params import PlannerParams


def invisible_obstacle(
    params: PlannerParams, robot: Chain = PUMA560, start: npt.ArrayLike | None = None
) -> Ball | None:
    """Sec. 4.2.3's invisible obstacle under ``params.invisible_at``: a ball of radius
    ``invisible_factor`` x the link radius at the base origin (frame 1), or at the end point
    of the ``start`` joints (rad, 3 or 6), or None (``"off"``)."""
    point = None
    if params.invisible_at == "start_end":
        if start is None:
            raise ValueError("invisible_at = 'start_end' needs the start joints")
        q = np.zeros(6)
        q[: len(np.ravel(start))] = np.ravel(start)
        point = wrist_centre(q, robot)
    return invisible_ball(params, np.zeros(3), point)


def invisible_ball(
    params: PlannerParams, joint1: npt.ArrayLike, start_point: npt.ArrayLike | None
) -> Ball | None:
    """Sec. 4.2.3's invisible obstacle on any arm under ``params.invisible_at``: a ball of
    radius ``invisible_factor`` x the link radius at the arm's first joint ``joint1``, or
    at ``start_point``, the start's end point (the control point on another arm), or
    None."""
    if params.invisible_at == "off":
        return None
    at = start_point if params.invisible_at == "start_end" else joint1
    return Ball(tuple(float(v) for v in at), params.invisible_factor * params.link_radius)
