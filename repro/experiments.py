"""Running plans: a scenario, a planner, a seed and a backend in, a result out."""

from __future__ import annotations

from typing import Any

from .errors import ReproError
from .params import PlannerParams, params_from_mapping
from .planners import PLANNERS, PlanResult
from .scenario import Scenario
from .world import open_world

BACKENDS = ("bullet", "analytic")


def resolve_params(scenario: Scenario, overrides: dict[str, Any] | None = None) -> PlannerParams:
    """Defaults, then the scenario's [planner] table, then command-line overrides."""
    params = scenario.params()
    if overrides:
        params = params_from_mapping(overrides, params, where="--set")
    return params


def run_plan(
    scenario: Scenario,
    planner: str = "improved",
    seed: int = 0,
    backend: str = "bullet",
    overrides: dict[str, Any] | None = None,
) -> PlanResult:
    """Plan ``scenario`` with ``planner`` on a fresh world of ``backend``."""
    if planner not in PLANNERS:
        raise ReproError(f"unknown planner {planner!r}; use {' or '.join(PLANNERS)}")
    if backend not in BACKENDS:
        raise ReproError(f"unknown backend {backend!r}; use {' or '.join(BACKENDS)}")
    params = resolve_params(scenario, overrides)
    with open_world(backend, scenario.balls, params.link_radius) as world:
        return PLANNERS[planner](
            world, scenario.goal, scenario.start, params, seed=seed, scenario=scenario.name
        )
