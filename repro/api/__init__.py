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
from ..planners.applies import refuse_unused
from ..planners.catalogue import planner_names
from ..planners.params import PlannerParams
from ..planners.plugins import Query
from ..planners.problem import Problem
from ..planners.registry import PlannerSpec, require
from ..planners.registry import planner as find_planner
from ..planners.result import PlanResult
from ..runs.bounds import check_distinct, check_seed, check_seeds
from ..runs.choice import ArmChoice
from ..runs.execute import execute, run_plan, run_task
from ..runs.record import Record
from ..runs.store import ResultLines, Store
from ..runs.task import Task, resolve_params
from ..scenarios.load import check_scenario, expand_specs
from ..scenarios.load import load_scenario as load_file
from ..scenarios.model import Scenario
from ..scenarios.spec import PUMA, is_other_arm, read_spec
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
    backend: str | None = None,
    seed: int = 0,
    time_limit: float = 0.0,
    robot: str | None = None,
    wrist: str = "goal",
    moved_joints: int = 0,
    **params: Any,
) -> Record:
    """``repro plan``: plan ``scenario`` (a :class:`Scenario`, checked as a file is, or a
    name or file) with ``planner`` (built in or plug-in) on ``backend`` with ``seed``;
    ``params`` override planner parameters as ``--set`` does (``b=1.2``); ``time_limit``
    as ``--time-limit`` (s, 0: 60 s for a plug-in, none for the built-ins).  Returns the
    plan's :class:`Record`, whose s_sum, dtheta_sum and dx_sum ``repro plan`` reports.

    ``robot`` as ``--robot`` (None: the PUMA560, or an arm scenario's own arm; a shipped
    arm's name, a URDF or a DH table), with ``wrist`` and ``moved_joints`` as ``--wrist``
    and ``--moved-joints`` for another arm (:mod:`repro.runs.posed`).

    ``backend`` (the PUMA560's world) defaults to ``"analytic"``, as ``repro sweep``,
    ``repro compare`` and every function here do: the same plans as ``"bullet"``
    (tested), several times faster and with no PyBullet client per plan.  ``repro plan``
    alone defaults to ``bullet``, the world the reproduction's figures are planned on; pass
    ``backend="bullet"`` for it.  Another arm has one world and refuses a backend."""
    _check_name(planner, "planner")
    if robot is not None and not isinstance(robot, str | Path):
        raise ReproError(f"robot {robot!r}: give an arm's name or its file (str or Path)")
    if not isinstance(scenario, Scenario):
        text = read_spec(scenario)
        if is_other_arm(text, str(robot or "")):
            task = Task.make(
                str(scenario),
                planner,
                seed,
                backend,
                params,
                text=text,
                where="params",
                time_limit=time_limit,
                robot=str(robot or ""),
                wrist=wrist,
                moved_joints=moved_joints,
            )
            require([planner] if planner in planner_names() else [])
            return run_task(task)
    if robot not in (None, PUMA):
        raise ReproError(
            "robot: a Scenario built in Python is the PUMA560's; write it to a .toml file "
            "to pose it to another arm"
        )
    if wrist != "goal" or moved_joints:
        raise ReproError(
            "wrist and moved_joints are for another arm than the PUMA560 (whose lattice "
            "moves joints 1-3, Sec. 4.3); leave them out"
        )
    backend = "analytic" if backend is None else backend
    sc = check_scenario(scenario) if isinstance(scenario, Scenario) else load_scenario(scenario)
    _check_run(planner, backend, seed)
    require([planner])
    refuse_unused(planner, PUMA, resolve_params(sc, params, "params"), "params")
    return Record.of(run_plan(sc, planner, seed, backend, params, time_limit), scenario=sc)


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


def _arm(robot: Any, wrist: Any, moved_joints: Any, both: bool = False) -> ArmChoice:
    """The arm of a study, checked as the commands check ``--robot``, ``--wrist`` and
    ``--moved-joints``."""
    if robot is not None and not isinstance(robot, str | Path):
        raise ReproError(f"robot {robot!r}: give an arm's name or its file (str or Path)")
    readings = ("goal", "start", "both") if both else ("goal", "start")
    if wrist not in readings:
        raise ReproError(f"wrist {wrist!r}: use one of {', '.join(readings)}")
    if isinstance(moved_joints, bool) or not isinstance(moved_joints, int):
        raise ReproError(f"moved_joints {moved_joints!r}: give an integer (0: the arm's default)")
    return ArmChoice(str(robot or ""), wrist, moved_joints)


def _backend(backend: Any, specs: list[tuple[str, str, str]], arm: ArmChoice) -> str | None:
    """The PUMA560's backend (default ``analytic``), or None for another arm, which
    refuses one."""
    other = any(is_other_arm(text, arm.robot) for _, _, text in specs)
    if other:
        if backend is not None:
            raise ReproError(
                f"backend {backend!r} chooses the PUMA560's collision world; another arm "
                "plans among its scenario's exact primitives (leave the backend out)"
            )
        return None
    return "analytic" if backend is None else backend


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
    backend: str | None = None,
    out: str | Path | None = None,
    workers: int | None = 1,
    progress: bool = False,
    time_limit: float = 0.0,
    robot: str | None = None,
    wrist: str = "goal",
    moved_joints: int = 0,
) -> list[Record]:
    """``repro sweep``: every combination of the ``grid`` values (``{"b": [0.5, 1.0]}``;
    None or empty: the scenarios' own parameters) on every scenario and seed; the
    records in task order, kept in the JSON-lines file ``out`` when given (a re-run plans
    only what it lacks).  ``robot``, ``wrist`` and ``moved_joints`` as for :func:`plan`."""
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
    arm = _arm(robot, wrist, moved_joints)
    backend = _backend(backend, specs, arm)
    tasks = grid_tasks(specs, grid, seeds, planner, backend, time_limit, arm)
    store: Store = MemoryStore() if out is None else ResultLines(out)
    return execute(tasks, store, workers, None, progress, "sweep")


def compare(
    scenarios: Spec | Sequence[Spec],
    planners: Sequence[str] = ("improved", "baseline"),
    seeds: Sequence[int] = (0,),
    backend: str | None = None,
    out: str | Path | None = None,
    workers: int | None = 1,
    progress: bool = False,
    time_limit: float = 0.0,
    robot: str | None = None,
    wrist: str = "goal",
    moved_joints: int = 0,
    **params: Any,
) -> Comparison:
    """``repro compare``: every planner on every scenario and seed (``params`` override
    planner parameters for all of them); the :class:`Comparison`, and with ``out`` its
    folder holds compare.jsonl (the cache), compare.md and compare.png as the command
    writes them.  ``robot``, ``wrist`` (also ``"both"``: each reading a planner of its
    own) and ``moved_joints`` as for :func:`plan`."""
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
    arm = _arm(robot, wrist, moved_joints, both=True)
    backend = _backend(backend, expand_specs(_specs(scenarios)), arm)
    c = run_comparison(
        _specs(scenarios),
        names,
        seeds,
        store,
        backend,
        params,
        workers,
        time_limit=time_limit,
        arm=arm,
    )
    if out is not None:
        command = f"repro.compare({_specs(scenarios)!r}, planners={names!r}, seeds={seeds!r})"
        write_markdown(c, Path(out) / "compare.md", command)
        write_figure(c, Path(out) / "compare")
    return c
