"""The arm planners by name: the paper's two (:mod:`.lattice`), the improved planner with
RRT-Connect as its complete fallback, and OMPL's suite (:mod:`.ompl`), each on the arm
checker with the same parameters."""

from __future__ import annotations

from ...errors import ReproError, did_you_mean
from ...world.arm_world import ArmWorld
from ..extras import ompl_installed
from ..ompl import OMPL_PLANNERS
from ..params import PlannerParams
from .lattice import WALKS, ArmPlan, ArmProblem, ArmSettings, plan_lattice
from .ompl import plan_complete_arm, plan_ompl_arm

PAPER = ("improved", "baseline")
"""The paper's planners."""
COMPLETE = "improved-complete"
"""The improved planner with OMPL's RRT-Connect from where its walk fails."""
OMPL = {p.name: p for p in OMPL_PLANNERS}
ARM_PLANNERS = (*PAPER, COMPLETE, *OMPL)
"""Every arm planner, by name."""


def arm_planners(requested: list[str] | None = None) -> list[str]:
    """``requested`` validated (default: every planner, OMPL's only when installed)."""
    if requested is None:
        return [n for n in ARM_PLANNERS if n in PAPER or ompl_installed()]
    for name in requested:
        if name not in ARM_PLANNERS:
            hint = did_you_mean(name, ARM_PLANNERS)
            raise ReproError(
                f"unknown arm planner {name!r}; {hint}use one of {', '.join(ARM_PLANNERS)}"
            )
    return list(requested)


def plan_arm(
    name: str,
    world: ArmWorld,
    problem: ArmProblem,
    params: PlannerParams,
    settings: ArmSettings,
    seed: int,
) -> ArmPlan:
    """Plan with the arm planner ``name`` (:data:`ARM_PLANNERS`)."""
    if name in WALKS:
        return plan_lattice(name, world, problem, params, settings, seed)
    if name == COMPLETE:
        return plan_complete_arm(world, problem, params, settings, seed, OMPL["rrtconnect"])
    arm_planners([name])
    return plan_ompl_arm(OMPL[name], world, problem, params, settings, seed)
