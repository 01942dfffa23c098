"""One plan to run: the one task type of reproductions, sweeps and benchmarks.

A :class:`Task` is self-contained (it carries its scenario's TOML text and the hash of the
planning code), so it can be shipped to a local process pool or a Dask cluster, and its
:attr:`~Task.task_id` changes whenever anything a plan depends on changes.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import re
from collections.abc import Iterable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from ..atomic import shown
from ..errors import ReproError
from ..planners.applies import refuse_unused
from ..planners.catalogue import ARM_PLANNERS, COMPLETE, arm_planners, plugin_names
from ..planners.catalogue import PAPER_PLANNERS as ARM_PAPER
from ..planners.overrides import params_from_mapping
from ..planners.params import PlannerParams
from ..planners.problem import TIME_LIMIT, ArmSettings
from ..planners.registry import planner
from ..scenarios.load import parse_cached, scenario_name
from ..scenarios.model import Scenario
from ..scenarios.spec import PUMA, is_other_arm, read_spec
from ..scenarios.validate import validate
from ..world import BACKENDS
from .bounds import check_seed, check_time_limit
from .posed import EXACT, Posed, cover_refusal, posed, robot_digest

FIELD_PLANNERS = (*ARM_PAPER, COMPLETE)
"""Another arm's planners that see the obstacles through the ball cover of Sec. 3.1."""

PRESENTATION = ("paper", "studies", "viz", "api", "cli")
"""The layers above the runs (:mod:`repro`'s docstring lists the order): they read finished
plans and draw or report them, so no change to them can change a plan."""


def planning_sources(root: Path) -> list[Path]:
    """Every module under the package folder ``root`` that can change a plan: all of its
    ``.py`` files but those of the :data:`PRESENTATION` layers, kernels and top-level modules
    included, in a fixed order.  Derived from the layers, not kept by hand, so that a new
    module is keyed as soon as it exists."""
    return sorted(
        p
        for p in root.rglob("*.py")
        if "__pycache__" not in p.parts and p.relative_to(root).parts[0] not in PRESENTATION
    )


def source_hash(root: Path, extra: Iterable[Path] = ()) -> str:
    """SHA-256 over :func:`planning_sources` of ``root`` (each file's path relative to it
    and its bytes) and then over the ``extra`` files outside the package (a plug-in
    planner's modules, each by its path relative to the folder that holds them all, so
    that the key does not depend on where the plug-in is installed: a Dask worker with
    the same plug-in elsewhere computes the same key)."""
    h = hashlib.sha256()
    for path in planning_sources(root):
        h.update(path.relative_to(root).as_posix().encode())
        h.update(path.read_bytes())
    files = [Path(p).resolve() for p in extra]
    if files:
        base = Path(os.path.commonpath([f.parent for f in files]))
        for path in files:
            h.update(path.relative_to(base).as_posix().encode())
            h.update(path.read_bytes())
    return h.hexdigest()


PACKAGE = Path(__file__).resolve().parents[1]
"""The installed package folder, whose planning sources key every task."""


@functools.lru_cache(maxsize=64)
def code_hash(extra: tuple[Path, ...] = (), version: str = "") -> str:
    """The hash of this installation's planning code (:func:`source_hash` of the package)
    and of the ``extra`` sources a planner from outside the package names
    (:attr:`~repro.planners.registry.PlannerSpec.sources`) and its distribution's
    ``version`` (:attr:`~repro.planners.registry.PlannerSpec.version`; empty for the
    built-in planners, whose hash it leaves as it was), so that changing any of them
    re-plans what depends on it."""
    code = source_hash(PACKAGE, extra)
    if not version:
        return code
    return hashlib.sha256(f"{code}\n{version}".encode()).hexdigest()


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


def planner_of_label(label: str) -> tuple[str, str]:
    """(planner, wrist reading) of a record's planner as :attr:`Task.label_planner` names
    it: ``"improved (wrist at start)"`` is ``("improved", "start")``, ``"improved"`` is
    ``("improved", "")``."""
    m = re.fullmatch(r"(.+) \(wrist at (\w+)\)", label)
    return (m[1], m[2]) if m else (label, "")


def arm_planner_code(name: str) -> str:
    """The code hash of another arm's planner ``name``: an arm planner
    (:data:`~repro.planners.catalogue.ARM_PLANNERS`) or a plug-in (keyed by its sources
    too); a planner of the PUMA560 alone is refused, naming the others."""
    if name in ARM_PLANNERS:
        return code_hash()
    if name in plugin_names():
        solver = planner(name)
        return code_hash(solver.sources, solver.version)
    planner(name)  # refused: an unknown name, or OMPL's name of one of ours (naming ours)
    arm_planners([name])  # refused: a planner of the PUMA560 alone, naming the arm's
    raise ReproError(f"unknown arm planner {name!r}")  # not reached: one of the two refuses


@dataclass(frozen=True)
class Task:
    """One plan: scenario (TOML text and name), planner, seed, backend, parameter overrides
    as sorted (key, value) pairs, free tags for grouping (e.g. the obstacle count) and the
    hash of the planning code with the planner's own sources (:func:`code_hash`; empty for
    ad-hoc tasks) and the planner's variant in this installation
    (:attr:`~repro.planners.registry.PlannerSpec.variant`; empty for most planners)."""

    scenario_toml: str
    scenario_name: str
    planner: str = "improved"
    seed: int = 0
    backend: str = "bullet"
    overrides: tuple[tuple[str, Any], ...] = ()
    tags: tuple[tuple[str, Any], ...] = ()
    code: str = ""
    variant: str = ""
    time_limit: float = 0.0
    """Seconds the plan may take (0: the planner's default, :func:`repro.runs.execute.run_plan`)."""
    robot: str = ""
    """The arm (:mod:`repro.runs.posed`): "" for the PUMA560 of Table 1 or an arm
    scenario's own arm, else a shipped arm's name, a URDF or a DH table."""
    robot_digest: str = ""
    """The bytes of the arm's file, hashed (:func:`~repro.runs.posed.robot_digest`)."""
    arm: bool = False
    """Whether the arm planners plan it (another arm than the PUMA560)."""
    wrist: str = ""
    """Another arm: where the joints off the lattice sit (:data:`~repro.planners.problem.WRIST`;
    "" for the default, ``goal``)."""
    moved_joints: int = 0
    """Another arm: the joints the paper's lattice moves (0: the arm's default)."""

    @classmethod
    def make(
        cls,
        spec: str,
        planner_name: str = "improved",
        seed: int = 0,
        backend: str | None = None,
        overrides: dict[str, Any] | None = None,
        tags: dict[str, Any] | None = None,
        text: str | None = None,
        where: str = "--set",
        time_limit: float = 0.0,
        robot: str = "",
        wrist: str = "",
        moved_joints: int = 0,
    ) -> Task:
        """A task for the scenario file or built-in name ``spec`` (or its TOML ``text``)
        on the arm ``robot`` ("" or "puma560": the PUMA560, or an arm scenario's own arm;
        :mod:`repro.runs.posed`), validated now: the scenario (for its arm), the planner,
        the backend (another arm has one world, ``exact``) and the overrides (the option
        they came from named ``where`` in errors).  ``backend`` None: ``bullet`` for the
        PUMA560, ``exact`` for another arm."""
        text = read_spec(spec) if text is None else text
        robot = "" if robot in (None, PUMA) else str(robot)
        if is_other_arm(text, robot):
            return cls._make_arm(spec, text, planner_name, seed, backend, overrides, tags,
                                 where, time_limit, robot, wrist, moved_joints)
        if wrist or moved_joints:
            raise ReproError(
                "--wrist and --moved-joints are for another arm than the PUMA560 (whose "
                "lattice moves joints 1-3, Sec. 4.3); leave them out"
            )
        scenario = parse_cached(text, spec)
        solver = planner(planner_name)
        backend = "bullet" if backend is None else backend
        check_seed(seed)
        seed = int(seed)  # a numpy integer as a plain one
        if backend not in BACKENDS:
            raise ReproError(f"unknown backend {backend!r}; use {' or '.join(BACKENDS)}")
        params = resolve_params(scenario, overrides, where)
        refuse_unused(planner_name, PUMA, params, where)
        check_time_limit(time_limit)
        return cls(
            text,
            scenario.name,
            planner_name,
            seed,
            backend,
            tuple(sorted((overrides or {}).items())),
            tuple(sorted((tags or {}).items())),
            code_hash(solver.sources, solver.version),
            solver.variant() if solver.variant else "",
            float(time_limit),
        )

    @classmethod
    def _make_arm(
        cls, spec, text, planner_name, seed, backend, overrides, tags, where, time_limit,
        robot, wrist, moved_joints,
    ) -> Task:
        """:meth:`make` for another arm than the PUMA560."""
        if backend not in (EXACT, None):
            raise ReproError(
                f"backend {backend!r} chooses the PUMA560's collision world; another arm "
                f"plans among its scenario's exact primitives ({EXACT}; leave the backend out)"
            )
        code = arm_planner_code(planner_name)
        check_seed(seed)
        check_time_limit(time_limit)
        digest = robot_digest(robot)
        p = posed(text, str(spec), robot, digest)
        if planner_name in FIELD_PLANNERS and (why := cover_refusal(p)):
            raise ReproError(f"{shown(str(spec))}: {planner_name}: {why}")
        params = params_from_mapping(dict(overrides or {}), p.params, where=where)
        refuse_unused(planner_name, p.chain.name, params, where)
        settings = ArmSettings(moved_joints, wrist or "goal")
        settings.moved(p.chain.name, p.chain.dof)  # validated before any plan
        return cls(
            text,
            scenario_name(text, spec),  # the arm is the task's own field
            planner_name,
            int(seed),
            EXACT,
            tuple(sorted((overrides or {}).items())),
            tuple(sorted((tags or {}).items())),
            code,
            "",
            float(time_limit),
            robot,
            digest,
            True,
            "" if wrist == "goal" else wrist,
            int(moved_joints),
        )

    @functools.cached_property
    def task_id(self) -> str:
        """A hash of everything the plan depends on (computed once per task object); an
        empty ``variant`` is left out, so the planners without one keep their ids."""
        fields = asdict(self)
        unset = ("variant", "time_limit", "robot", "robot_digest", "arm", "wrist", "moved_joints")
        for name in unset:  # left out when unset: the ids stay
            if not fields[name]:
                del fields[name]
        blob = json.dumps(fields, sort_keys=True, default=list)
        return hashlib.sha256(blob.encode()).hexdigest()[:20]

    def scenario(self) -> Scenario:
        """The task's scenario, parsed (once per process) and validated: a PUMA560
        scenario (another arm's: :meth:`posed`)."""
        return parse_cached(self.scenario_toml, self.scenario_name)

    def posed(self) -> Posed:
        """Another arm's task: its scenario posed to its arm (:mod:`repro.runs.posed`)."""
        return posed(self.scenario_toml, self.scenario_name, self.robot, self.robot_digest)

    def settings(self) -> ArmSettings:
        """Another arm's task: the arm planners' readings, under its time limit."""
        return ArmSettings(self.moved_joints, self.wrist or "goal", self.time_limit or TIME_LIMIT)

    @property
    def label_planner(self) -> str:
        """The planner as a report names it: with the wrist reading when not the default
        (:func:`planner_of_label` reads it back)."""
        return self.planner + (f" (wrist at {self.wrist})" if self.wrist else "")

    def params(self) -> PlannerParams:
        """The planner parameters with the scenario's and the task's overrides."""
        if self.arm:
            return params_from_mapping(dict(self.overrides), self.posed().params)
        return resolve_params(self.scenario(), dict(self.overrides))

    def label(self) -> str:
        """A readable file-name stem: planner, seed, backend and overrides."""
        extra = "".join(f"-{k}={v}" for k, v in self.overrides)
        if self.arm:  # the arm's name, never a path
            extra = f"-{Path(self.robot).stem or 'own'}-wrist{self.wrist or 'goal'}{extra}"
        return f"{self.planner}-seed{self.seed}-{self.backend}{extra}"

    def describe(self) -> str:
        """One line for error messages."""
        return f"task {self.task_id} ({self.scenario_name}, {self.planner}, seed {self.seed})"
