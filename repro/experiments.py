"""Running plans: a scenario, a planner, a seed and a backend in, a result out."""

from __future__ import annotations

import functools
import sys
from dataclasses import dataclass
from typing import Any

from .errors import ReproError
from .params import PlannerParams, params_from_mapping
from .planners import PLANNERS, PlanResult
from .scenario import Scenario
from .world import open_world

BACKENDS = ("bullet", "analytic")


def resolve_params(scenario: Scenario, overrides: dict[str, Any] | None = None) -> PlannerParams:
    """Defaults, then the scenario's [planner] table, then command-line overrides; the
    scenario is validated again with the result (a larger link radius can put the start in
    collision)."""
    from .scenario import validate

    params = scenario.params()
    if overrides:
        params = params_from_mapping(overrides, params, where="--set")
        validate(scenario, params=params, check_reach=False)  # reach was checked on load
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


# --------------------------------------------------------------------------------------
# Cached experiments: results/ holds one JSON file per (scenario, planner, seed, backend,
# parameters, code) and figures and tables are drawn from those files only.

CODE_FILES = (
    "kinematics.py",
    "collision.py",
    "obstacles.py",
    "potential.py",
    "params.py",
    "world.py",
    "scenario.py",
    "urdf.py",
    "experiments.py",
    "sweep.py",
    "planners/*.py",
)
"""Sources whose change invalidates cached plans."""


def code_hash() -> str:
    """SHA-256 over the planning code, so that changing it re-plans what depends on it."""
    import hashlib
    from pathlib import Path

    root = Path(__file__).resolve().parent
    h = hashlib.sha256()
    for pattern in CODE_FILES:
        for path in sorted(root.glob(pattern)):
            h.update(path.relative_to(root).as_posix().encode())
            h.update(path.read_bytes())
    return h.hexdigest()


def scenario_data(scenario: Scenario) -> dict[str, Any]:
    """What a plan depends on in a scenario (balls after Sec. 3.1), JSON-ready."""
    return {
        "name": scenario.name,
        "goal": list(scenario.goal),
        "start": list(scenario.start),
        "balls": [{"center": list(b.center), "radius": b.radius} for b in scenario.balls],
    }


def cached_scenario(spec: str) -> Scenario:
    """:func:`repro.scenario.load_scenario`, loaded once per file content: a report keys
    hundreds of tasks over a few dozen scenarios, and validation runs inverse kinematics."""
    from pathlib import Path

    path = Path(spec)
    return _load_once(spec, path.read_bytes() if path.is_file() else None)


@functools.lru_cache(maxsize=256)
def _load_once(spec: str, content: bytes | None) -> Scenario:
    from .scenario import load_scenario

    return load_scenario(spec)


@dataclass(frozen=True)
class Task:
    """One plan to run: a scenario (file or built-in name), planner, seed, backend and
    parameter overrides as sorted (key, value) pairs."""

    scenario: str
    planner: str = "improved"
    seed: int = 0
    backend: str = "bullet"
    overrides: tuple[tuple[str, Any], ...] = ()

    def key(self, code: str) -> str:
        """Cache key: changes with the scenario's content, the parameters and the code."""
        import hashlib
        import json

        sc = cached_scenario(self.scenario)
        params = resolve_params(sc, dict(self.overrides)).as_dict()
        blob = json.dumps(
            [scenario_data(sc), self.planner, self.seed, self.backend, params, code],
            sort_keys=True,
        )
        return hashlib.sha256(blob.encode()).hexdigest()[:16]

    def label(self) -> str:
        extra = "".join(f"-{k}={v}" for k, v in self.overrides)
        return f"{self.planner}-seed{self.seed}-{self.backend}{extra}"


def _stem(scenario: str) -> str:
    from pathlib import Path

    p = Path(scenario)
    return f"{p.parent.name}-{p.stem}" if p.suffix == ".toml" else scenario


def result_path(results_dir, task: Task, key: str):
    """Where a task's result lives."""
    from pathlib import Path

    return Path(results_dir) / _stem(task.scenario) / f"{task.label()}-{key}.json"


def _run_task(args: tuple[Task, str, str]) -> str:
    """Worker: run one task and write its JSON atomically; returns the path."""
    from .io import write_json_atomic
    task, key, path = args
    sc = cached_scenario(task.scenario)
    result = run_plan(sc, task.planner, task.seed, task.backend, dict(task.overrides))
    data = result.to_json()
    data["scenario_data"] = scenario_data(sc)
    data["cache_key"] = key
    write_json_atomic(path, data)
    return path


def ensure_results(
    tasks: list[Task], results_dir="results", workers: int | None = None, progress: bool = True
) -> list[dict[str, Any]]:
    """Load every task's result, planning (in a process pool) only those not cached."""
    import json
    import os
    from concurrent.futures import ProcessPoolExecutor

    code = code_hash()
    keyed = [(t, t.key(code)) for t in tasks]
    paths = [result_path(results_dir, t, k) for t, k in keyed]
    todo = [(t, k, str(p)) for (t, k), p in zip(keyed, paths, strict=True) if not p.is_file()]
    if todo:
        workers = workers or os.cpu_count() or 1
        bar = None
        if progress:
            from tqdm import tqdm

            bar = tqdm(total=len(todo), desc="planning", unit="plan", file=sys.stderr)
        if workers == 1 or len(todo) == 1:
            for item in todo:
                _run_task(item)
                if bar:
                    bar.update()
        else:
            with ProcessPoolExecutor(max_workers=workers) as pool:
                for _ in pool.map(_run_task, todo, chunksize=1):
                    if bar:
                        bar.update()
        if bar:
            bar.close()
    return [json.loads(p.read_text()) for p in paths]
