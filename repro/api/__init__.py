"""The Python front door: what the ``repro`` commands do, as functions that return typed
results (``import repro`` offers every name here, loaded on first use).

:func:`plan` is ``repro plan``: the same checks and the same numbers; :func:`sweep` is
``repro sweep`` and :func:`compare` is ``repro compare``, both through the one runner
(cached in ``out`` when given, parallel with ``workers``).  Bad input raises
:class:`~repro.errors.ReproError` with the message the command line prints.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from ..atomic import shown
from ..errors import ReproError
from ..planners.params import PlannerParams
from ..planners.plugins import Query
from ..planners.problem import Problem
from ..planners.registry import PlannerSpec, planner_names, require
from ..planners.registry import planner as find_planner
from ..planners.result import PlanResult
from ..runs.execute import execute, run_plan
from ..runs.record import Record
from ..runs.store import ResultLines, Store
from ..runs.task import Task, check_distinct, check_seed, check_seeds
from ..scenarios.load import check_scenario, expand_specs
from ..scenarios.load import load_scenario as load_file
from ..scenarios.model import Scenario
from ..studies.compare import Comparison, run_comparison, write_markdown
from ..studies.compare_figure import write_figure
from ..studies.sensitivity import check_grid, check_size, grid_tasks, settings
from ..world import BACKENDS
from ..world.obstacles import Ball, Box

__all__ = [
    "Ball",
    "Box",
    "Comparison",
    "MemoryStore",
    "PlanResult",
    "PlannerParams",
    "PlannerSpec",
    "Problem",
    "Query",
    "Record",
    "ReproError",
    "Scenario",
    "Task",
    "compare",
    "load_scenario",
    "plan",
    "planner_names",
    "sweep",
]

Spec = str | Path
"""A built-in scenario's name, a scenario file or a folder of them."""


def load_scenario(spec: Spec) -> Scenario:
    """The scenario file ``spec`` (or the built-in scenario of that name), validated as
    every command validates it."""
    return load_file(spec)


def plan(
    scenario: Scenario | Spec,
    planner: str = "improved",
    backend: str = "analytic",
    seed: int = 0,
    time_limit: float = 0.0,
    **params: Any,
) -> PlanResult:
    """``repro plan``: plan ``scenario`` (a :class:`Scenario`, checked as a file is, or a
    name or file) with ``planner`` (built in or plug-in) on ``backend`` with ``seed``;
    ``params`` override planner parameters as ``--set`` does (``b=1.2``); ``time_limit``
    as ``--time-limit`` (s, 0: 60 s for a plug-in, none for the built-ins).  Returns the
    :class:`PlanResult` whose s_sum, dtheta_sum and dx_sum ``repro plan`` reports.

    ``backend`` defaults to ``"analytic"``, as ``repro sweep``, ``repro compare`` and every
    function here do: the same plans as ``"bullet"`` (tested), several times faster and
    with no PyBullet client per plan.  ``repro plan`` alone defaults to ``bullet``, the
    world the reproduction's figures are planned on; pass ``backend="bullet"`` for it."""
    sc = check_scenario(scenario) if isinstance(scenario, Scenario) else load_scenario(scenario)
    _check_run(planner, backend, seed)
    require([planner])
    return run_plan(sc, planner, seed, backend, params, time_limit)


def _check_pool(workers: Any, progress: Any, out: Any, folder: bool) -> None:
    """The runner's arguments as the commands take them; :class:`ReproError` otherwise."""
    if workers is not None and (
        isinstance(workers, bool) or not isinstance(workers, int) or workers < 1
    ):
        raise ReproError(f"workers {workers!r}: give an integer >= 1, or None (one per core)")
    if not isinstance(progress, bool):
        raise ReproError(f"progress {progress!r}: give True or False")
    if out is None:
        return
    if not isinstance(out, str | Path):
        raise ReproError(f"out {out!r}: give a path (str or pathlib.Path)")
    p = Path(out)
    if folder and p.exists() and not p.is_dir():
        raise ReproError(f"out {shown(str(out))}: is a file, not a folder; give a folder")
    if not folder and p.is_dir():
        raise ReproError(f"out {shown(str(out))}: is a folder; give a results file")


def _check_run(name: str, backend: str, seed: int) -> None:
    _check_name(name, "planner")
    find_planner(name)  # an unknown name is refused with the known ones
    if backend not in BACKENDS:
        raise ReproError(f"unknown backend {backend!r}; use {' or '.join(BACKENDS)}")
    check_seed(seed)


class MemoryStore:
    """A :class:`~repro.runs.store.Store` in memory: what :func:`sweep` and :func:`compare`
    keep without an ``out`` (gone when the process ends)."""

    def __init__(self) -> None:
        self.records: dict[str, Record] = {}

    def load(self, tasks: Iterable[Task]) -> dict[str, Record]:
        ids = {t.task_id for t in tasks}
        return {k: r for k, r in self.records.items() if k in ids}

    def put(self, record: Record) -> Record:
        self.records[record.task_id] = record
        return record

    def hold(self) -> contextlib.AbstractContextManager[object]:
        return contextlib.nullcontext()


def _check_name(name: Any, what: str) -> None:
    if not isinstance(name, str):
        raise ReproError(f"{what} {name!r}: give a planner's name (str), e.g. 'improved'")


def _specs(scenarios: Spec | Sequence[Spec]) -> list[str]:
    if isinstance(scenarios, str | Path):
        return [str(scenarios)]
    if not isinstance(scenarios, Sequence) or not all(
        isinstance(s, str | Path | Scenario) for s in scenarios
    ):
        raise ReproError(
            f"scenarios {scenarios!r}: give a scenario's name, file or folder (str or "
            "pathlib.Path), or a list of them"
        )
    if any(isinstance(s, Scenario) for s in scenarios):
        raise ReproError(
            "sweep and compare take scenario names, files or folders (a plan's task holds "
            "its file's text); write the Scenario to a .toml file first"
        )
    return [str(s) for s in scenarios]


def sweep(
    scenarios: Spec | Sequence[Spec],
    grid: Mapping[str, Sequence[Any]] | None = None,
    seeds: Sequence[int] = (0,),
    planner: str = "improved",
    backend: str = "analytic",
    out: str | Path | None = None,
    workers: int | None = 1,
    progress: bool = False,
    time_limit: float = 0.0,
) -> list[Record]:
    """``repro sweep``: every combination of the ``grid`` values (``{"b": [0.5, 1.0]}``;
    None or empty: the scenarios' own parameters) on every scenario and seed; the
    records in task order, kept in the JSON-lines file ``out`` when given (a re-run plans
    only what it lacks)."""
    if grid is not None and not isinstance(grid, Mapping):
        raise ReproError(f"grid {grid!r}: give a dict of lists, e.g. {{'b': [0.5, 1.0]}}")
    _check_name(planner, "planner")
    for key, values in (grid or {}).items():
        if isinstance(values, str | bytes) or not isinstance(values, Iterable):
            raise ReproError(
                f"grid {key}: give a list of values, e.g. {{{key!r}: [0.5, 1.0]}}, not {values!r}"
            )
    _check_pool(workers, progress, out, folder=False)
    grid = {k: list(v) for k, v in (grid or {}).items()}
    for key, values in grid.items():
        if not values:
            raise ReproError(f"grid {key}: no values")
    check_grid(grid)
    specs = expand_specs(_specs(scenarios))
    seeds = check_seeds(seeds)
    check_size(settings(grid), len(specs), len(seeds))
    tasks = grid_tasks(specs, grid, seeds, planner, backend, time_limit)
    store: Store = MemoryStore() if out is None else ResultLines(out)
    return execute(tasks, store, workers, None, progress, "sweep")


def compare(
    scenarios: Spec | Sequence[Spec],
    planners: Sequence[str] = ("improved", "baseline"),
    seeds: Sequence[int] = (0,),
    backend: str = "analytic",
    out: str | Path | None = None,
    workers: int | None = 1,
    progress: bool = False,
    time_limit: float = 0.0,
    **params: Any,
) -> Comparison:
    """``repro compare``: every planner on every scenario and seed (``params`` override
    planner parameters for all of them); the :class:`Comparison`, and with ``out`` its
    folder holds compare.jsonl (the cache), compare.md and compare.png as the command
    writes them."""
    _check_pool(workers, progress, out, folder=True)
    if not isinstance(planners, str | Sequence):
        raise ReproError(f"planners {planners!r}: give a list of planners' names")
    names = [planners] if isinstance(planners, str) else list(planners)
    for name in names:
        _check_name(name, "planners:")
        find_planner(name)
    check_distinct(names, "planners")
    seeds = check_seeds(seeds)
    store: Store = MemoryStore() if out is None else ResultLines(Path(out) / "compare.jsonl")
    c = run_comparison(
        _specs(scenarios), names, seeds, store, backend, params, workers, time_limit=time_limit
    )
    if out is not None:
        command = f"repro.compare({_specs(scenarios)!r}, planners={names!r}, seeds={seeds!r})"
        write_markdown(c, Path(out) / "compare.md", command)
        write_figure(c, Path(out) / "compare")
    return c
