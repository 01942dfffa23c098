"""A scenario: a validated planning problem with its obstacles and planner overrides."""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from typing import Any

from ..planners.overrides import params_from_mapping
from ..planners.params import PlannerParams
from ..planners.problem import T0, Problem
from ..world.obstacles import Ball, Box, box_to_balls

__all__ = ["T0", "Scenario"]


@dataclass(frozen=True)
class Scenario:
    """A validated planning problem."""

    name: str
    goal: tuple[float, float, float]
    start: tuple[float, ...] = T0
    obstacles: tuple[Ball, ...] = ()
    boxes: tuple[Box, ...] = ()
    planner: dict[str, Any] = field(default_factory=dict)
    source: str = "<memory>"

    @functools.cached_property
    def _per_box(self) -> tuple[tuple[Ball, ...], ...]:
        """Each box's balls by Sec. 3.1, made once."""
        return tuple(tuple(box_to_balls(box)) for box in self.boxes)

    @property
    def box_balls(self) -> tuple[Ball, ...]:
        """Balls made from the boxes by Sec. 3.1."""
        return tuple(b for balls in self._per_box for b in balls)

    @property
    def balls(self) -> tuple[Ball, ...]:
        """Every obstacle ball: the given ones, then those made from boxes."""
        return self.obstacles + self.box_balls

    def ball_name(self, i: int) -> str:
        """Ball ``i`` of :attr:`balls` as the scenario file gives it: ``obstacles[i]``, or
        ``boxes[k] ball j of n`` for one made from a box (Sec. 3.1)."""
        if i < len(self.obstacles):
            return f"obstacles[{i}]"
        j = i - len(self.obstacles)
        for k, balls in enumerate(self._per_box):
            n = len(balls)
            if j < n:
                return f"boxes[{k}] ball {j + 1} of {n}"
            j -= n
        raise IndexError(i)

    def params(self, base: PlannerParams | None = None) -> PlannerParams:
        """The planner parameters with this scenario's overrides applied."""
        return params_from_mapping(self.planner, base, where=f"{self.source}: [planner]")

    @property
    def problem(self) -> Problem:
        """What a planner is asked: start, goal and this scenario's name."""
        return Problem(self.goal, self.start, self.name)
