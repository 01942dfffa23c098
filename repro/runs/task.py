"""One plan to run: the one task type of reproductions, sweeps and benchmarks.

A :class:`Task` is self-contained (it carries its scenario's TOML text and the hash of the
planning code), so it can be shipped to a local process pool or a Dask cluster, and its
:attr:`~Task.task_id` changes whenever anything a plan depends on changes.
"""

from __future__ import annotations

import functools
import hashlib
import json
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from ..errors import ReproError
from ..planners.params import PlannerParams, params_from_mapping
from ..planners.registry import planner
from ..scenarios.load import parse_cached, read_spec
from ..scenarios.model import Scenario
from ..scenarios.validate import validate
from ..world import BACKENDS

CODE_FILES = (
    "errors.py",
    "robot/*.py",
    "world/*.py",
    "planners/*.py",
    "planners/improved/*.py",
    "scenarios/*.py",
    "runs/*.py",
)
"""Sources, relative to the package, whose change invalidates finished plans."""


@functools.lru_cache(maxsize=1)
def code_hash() -> str:
    """SHA-256 over the planning code, so that changing it re-plans what depends on it."""
    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for pattern in CODE_FILES:
        for path in sorted(root.glob(pattern)):
            h.update(path.relative_to(root).as_posix().encode())
            h.update(path.read_bytes())
    return h.hexdigest()


def resolve_params(
    scenario: Scenario, overrides: dict[str, Any] | None = None, where: str = "--set"
) -> PlannerParams:
    """Defaults, then the scenario's [planner] table, then command-line overrides (named
    ``where`` in errors); the scenario is validated again with the result (a larger link
    radius can put the start in collision)."""
    params = scenario.params()
    if overrides:
        params = params_from_mapping(overrides, params, where=where)
        validate(scenario, params=params, check_reach=False)  # reach was checked on load
    return params


@dataclass(frozen=True)
class Task:
    """One plan: scenario (TOML text and name), planner, seed, backend, parameter overrides
    as sorted (key, value) pairs, free tags for grouping (e.g. the obstacle count) and the
    planning code's hash (empty for ad-hoc tasks)."""

    scenario_toml: str
    scenario_name: str
    planner: str = "improved"
    seed: int = 0
    backend: str = "bullet"
    overrides: tuple[tuple[str, Any], ...] = ()
    tags: tuple[tuple[str, Any], ...] = ()
    code: str = ""

    @classmethod
    def make(
        cls,
        spec: str,
        planner_name: str = "improved",
        seed: int = 0,
        backend: str = "bullet",
        overrides: dict[str, Any] | None = None,
        tags: dict[str, Any] | None = None,
        text: str | None = None,
        where: str = "--set",
    ) -> Task:
        """A task for the scenario file or built-in name ``spec`` (or its TOML ``text``),
        validated now: the scenario, the planner, the backend and the overrides (the
        option they came from named ``where`` in errors)."""
        text = read_spec(spec) if text is None else text
        scenario = parse_cached(text, spec)
        planner(planner_name)
        if backend not in BACKENDS:
            raise ReproError(f"unknown backend {backend!r}; use {' or '.join(BACKENDS)}")
        resolve_params(scenario, overrides, where)
        return cls(
            text,
            scenario.name,
            planner_name,
            seed,
            backend,
            tuple(sorted((overrides or {}).items())),
            tuple(sorted((tags or {}).items())),
            code_hash(),
        )

    @property
    def task_id(self) -> str:
        """A hash of everything the plan depends on."""
        blob = json.dumps(asdict(self), sort_keys=True, default=list)
        return hashlib.sha256(blob.encode()).hexdigest()[:20]

    def scenario(self) -> Scenario:
        """The task's scenario, parsed (once per process) and validated."""
        return parse_cached(self.scenario_toml, self.scenario_name)

    def params(self) -> PlannerParams:
        """The planner parameters with the scenario's and the task's overrides."""
        return resolve_params(self.scenario(), dict(self.overrides))

    def label(self) -> str:
        """A readable file-name stem: planner, seed, backend and overrides."""
        extra = "".join(f"-{k}={v}" for k, v in self.overrides)
        return f"{self.planner}-seed{self.seed}-{self.backend}{extra}"

    def describe(self) -> str:
        """One line for error messages."""
        return f"task {self.task_id} ({self.scenario_name}, {self.planner}, seed {self.seed})"
