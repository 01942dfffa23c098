"""A planning problem: what every planner is asked.

:class:`Problem` is the start configuration, the wrist-centre goal X_g0 and a name for the
record; every planner's ``solve(world, problem, params, seed)`` takes one
(:mod:`repro.planners.registry`).
"""

from __future__ import annotations

from dataclasses import dataclass

T0 = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
"""Table 3's initial joint angles, rad."""


@dataclass(frozen=True)
class Problem:
    """Plan from ``start`` (rad, 6 joints) to the wrist-centre goal ``goal`` (m)."""

    goal: tuple[float, float, float]
    start: tuple[float, ...] = T0
    name: str = ""
