"""The one list of planners: each name with its solve function and what it is.

Every planner has one signature, ``solve(world, problem, params, seed) -> PlanResult``
(:class:`~repro.planners.problem.Problem`, :class:`~repro.planners.params.PlannerParams`).
The command line's choices, the runs, the sweeps, the benchmark and the report all read
:data:`PLANNERS`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

from ..errors import ReproError
from ..world.base import World
from .baseline import plan_baseline
from .complete import fallback_planner, plan_improved_complete
from .extras import EXTRAS, installed
from .improved import plan_improved
from .lattice_astar import NAME as LATTICE_ASTAR
from .lattice_astar import plan_lattice_astar
from .ompl import OMPL_PLANNERS
from .params import PlannerParams
from .problem import Problem
from .result import PlanResult

Solve = Callable[[World, Problem, PlannerParams, int], PlanResult]


@dataclass(frozen=True)
class PlannerSpec:
    """A planner: its name, solve function, one-line description, whether it is one of the
    paper's two methods, the optional extra it needs (``None``: none) and the source files
    outside this package that its plans depend on (``sources``: a plug-in's modules; the
    package's own planning sources key every task already,
    :func:`repro.runs.task.code_hash`) and, when its plans depend on which extras are
    installed, ``variant``: what it will run in this installation, keying its tasks."""

    name: str
    solve: Solve
    description: str
    paper: bool = False
    extra: str | None = None
    sources: tuple[Path, ...] = ()
    variant: Callable[[], str] | None = None


def solve_lattice_astar(
    world: World, problem: Problem, params: PlannerParams, seed: int
) -> PlanResult:
    """:func:`~repro.planners.lattice_astar.plan_lattice_astar` with the cost and budget of
    ``params`` (``astar_cost``, ``astar_max_expansions``)."""
    try:
        result = plan_lattice_astar(
            world, problem, params, seed, cost=params.astar_cost,
            max_expansions=params.astar_max_expansions,
        )  # fmt: skip
    except ValueError as exc:  # a lattice too large for the memory bound
        raise ReproError(f"lattice-astar: {exc}") from None
    return result


def fallback_variant() -> str:
    """``improved-complete``'s variant: the fallback it queries here
    (:func:`~repro.planners.complete.fallback_planner`)."""
    return f"fallback={fallback_planner()}"


PLANNERS: dict[str, PlannerSpec] = {
    spec.name: spec
    for spec in (
        PlannerSpec(
            "improved",
            plan_improved,
            "the paper's method (Sec. 4.2-4.3): dynamic virtual target, variable rho0, "
            "invisible obstacle, BQGA + RRT extreme-point jump-out",
            paper=True,
        ),
        PlannerSpec(
            "baseline",
            plan_baseline,
            "the commonly used APF+RRT method (Sec. 5.3)",
            paper=True,
        ),
        *(PlannerSpec(p.name, p, p.description, extra="ompl") for p in OMPL_PLANNERS),
        PlannerSpec(
            "improved-complete",
            plan_improved_complete,
            "the improved method, and RRT-Connect (without OMPL: the lattice A*) from where "
            "its jump-out fails to escape (not in the paper)",
            variant=fallback_variant,
        ),
        PlannerSpec(
            LATTICE_ASTAR,
            solve_lattice_astar,
            "the optimal path on the paper's λ-lattice (A*), the yardstick",
        ),
    )
}
"""Every planner by name: the paper's two first, OMPL's (RRT-Connect first), then the improved
one with its complete fallback and the lattice A* (last, so that the planners before them
keep their figure colours, :data:`repro.viz.style.PLANNER_COLOURS`)."""


PAPER_PLANNERS = tuple(name for name, spec in PLANNERS.items() if spec.paper)
"""The paper's two methods, improved first: ("improved", "baseline")."""


def planner(name: str) -> PlannerSpec:
    """The planner called ``name``; :class:`ReproError` naming the known ones otherwise."""
    if name not in PLANNERS:
        raise ReproError(f"unknown planner {name!r}; use one of {', '.join(PLANNERS)}")
    return PLANNERS[name]


def require(names: Iterable[str]) -> None:
    """Check, before any work, that the optional extras the planners ``names`` need are
    installed; :class:`ReproError` naming the first missing extra and how to install it
    otherwise.  Unknown names are left to :func:`planner` (a task names one when it runs)."""
    for name in dict.fromkeys(names):
        spec = PLANNERS.get(name)
        extra = spec.extra if spec else None
        if extra and not installed(extra):
            raise ReproError(
                f"planner {name!r} needs the optional extra [{extra}]: "
                f"pip install 'repro[{extra}]' (package {EXTRAS[extra]})"
            )
