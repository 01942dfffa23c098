"""Many arm plans, in parallel: the runner of ``repro benchmark-mbm`` and of ``repro
compare`` and ``repro sweep`` with ``--robot``.

A :class:`Task` names a scenario (an arm scenario file, or a PUMA560 scenario posed to the
arm, :func:`~repro.scenarios.arm.paper_scene_for`), an arm, a planner, a seed, the
reading of the joints off the lattice and parameter overrides.  Each result is a JSON
dict (:class:`~repro.planners.arm.result.ArmResult` without its path, plus the scene and
the overrides).  Times exclude compilation: the kernels are compiled (or loaded) on each
robot's first task before any plan is timed, then the workers are forked.
"""

from __future__ import annotations

import dataclasses
import functools
import multiprocessing
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..machine import machine_line
from ..planners.arm.checker import ArmChecker
from ..planners.arm.lattice import ArmProblem, ArmSettings
from ..planners.arm.registry import plan_arm
from ..planners.arm.result import measure
from ..planners.overrides import params_from_mapping
from ..planners.params import PlannerParams
from ..robot.arms import arm, robot_of
from ..robot.numeric_ik import solve
from ..scenarios.arm import is_arm_scenario, paper_scene_for, parse_arm_scenario
from ..scenarios.load import load_scenario, read_spec
from ..world.arm_world import ArmWorld

START = " (wrist at start)"
"""The suffix of the paper's planners' names under the ``wrist = "start"`` reading."""
IK = "numeric-ik"
"""The task that times the numeric IK instead of planning (:func:`ik_task`)."""
SAME_CONFIGURATION = 1e-3
"""rad: an IK solution within this of the goal configuration in every joint is it."""


@dataclass(frozen=True)
class Task:
    """One plan: the arm (``robot``: a shipped arm or a URDF; "" for an arm scenario's
    own), the scenario ``spec`` (file or built-in name), the planner, the seed, for the
    paper's planners the reading of the joints off the lattice (``wrist``), and parameter
    overrides as sorted (key, value) pairs."""

    robot: str
    spec: str
    planner: str
    seed: int
    wrist: str = "goal"
    overrides: tuple[tuple[str, object], ...] = ()
    tags: tuple[tuple[str, object], ...] = ()
    """Free tags for grouping (a benchmark's family and obstacle count)."""

    @property
    def label(self) -> str:
        """The planner as a report names it (the wrist reading when not the default)."""
        return self.planner if self.wrist == "goal" else self.planner + START


@dataclass(frozen=True, eq=False)
class Posed:
    """A scenario as the arm planners take it: the world, the problem, the base
    parameters (a PUMA scenario's ``[planner]`` table applies) and its scene (the folder
    of an arm scenario file, else the scenario's name)."""

    world: ArmWorld
    problem: ArmProblem
    params: PlannerParams
    scene: str


@functools.lru_cache(maxsize=256)
def posed(spec: str, robot: str) -> Posed:
    """The scenario ``spec`` for the arm ``robot`` ("" for an arm scenario's own arm)."""
    text = read_spec(spec)
    if is_arm_scenario(text):
        chain = robot_of(robot) if robot else None
        sc = parse_arm_scenario(text, spec, chain)
        world = ArmWorld(chain or arm(sc.robot), sc.obstacles)
        problem = ArmProblem(sc.start, sc.goal, sc.name)
        return Posed(world, problem, PlannerParams(), Path(spec).parent.name)
    scenario = load_scenario(spec)
    chain = robot_of(robot)
    obstacles, problem = paper_scene_for(scenario, chain)
    return Posed(ArmWorld(chain, obstacles), problem, scenario.params(), scenario.name)


_CONTEXT: dict[str, ArmSettings] = {}


def ik_task(task: Task) -> dict:
    """Numeric IK (:func:`repro.robot.numeric_ik.solve`, the pose problem) of the tip pose
    of the problem's goal configuration, from its start configuration, then from seeded
    random ones; a solution must be out of collision (the arm checker, counted)."""
    p = posed(task.spec, task.robot)
    checker = ArmChecker(p.world)
    chain = p.world.chain
    goal = np.asarray(p.problem.goal, dtype=float)
    rng = np.random.default_rng(task.seed)
    start = np.asarray(p.problem.start, dtype=float)
    r = solve(chain, chain.tip_frame(goal), start, rng, lambda q: not checker.colliding(q))
    same = r.q is not None and bool(np.all(np.abs(r.q - goal) <= SAME_CONFIGURATION))
    return {
        "kind": "ik",
        "robot": chain.name,
        "scenario": p.problem.name,
        "scene": p.scene,
        "seed": task.seed,
        "found": r.q is not None,
        "same": same,
        "seconds": r.seconds,
        "starts": r.starts,
        "iterations": r.iterations,
        "checks": checker.checks,
    }


def run_task(task: Task) -> dict:
    """Plan ``task`` with the context's settings, measured: a JSON dict."""
    if task.planner == IK:
        return ik_task(task)
    settings = dataclasses.replace(_CONTEXT["settings"], wrist=task.wrist)
    p = posed(task.spec, task.robot)
    params = params_from_mapping(dict(task.overrides), p.params, where="--set")
    plan = plan_arm(task.planner, p.world, p.problem, params, settings, task.seed)
    result = measure(plan, p.world, task.label, p.problem, task.seed, params, settings)
    out = result.to_json()
    out.update(
        scene=p.scene,
        set=dict(task.overrides),
        tags=dict(task.tags),
        moves=len(result.path) - 1,
        machine=machine_line(),
        time_limit=settings.time_limit,
        params=params.as_dict(),
    )
    del out["path"]  # the paths stay out of the reports' data (re-plan to see one)
    return out


def warm(task: Task) -> None:
    """Compile (or load) the arm kernels on ``task``'s scenario before any plan is timed."""
    p = posed(task.spec, task.robot)
    settings = ArmSettings()
    plan = plan_arm("improved", p.world, p.problem, p.params, settings, 0)
    measure(plan, p.world, "improved", p.problem, 0, p.params, settings)


def run(
    tasks: Sequence[Task],
    settings: ArmSettings,
    workers: int = 1,
    progress: Callable[[int], None] | None = None,
) -> list[dict]:
    """Every task's result, in task order (``workers`` processes, forked after the
    kernels are warm)."""
    _CONTEXT.update(settings=settings)
    warmed: set[str] = set()
    for t in tasks:
        name = posed(t.spec, t.robot).world.chain.name
        if name not in warmed:
            warmed.add(name)
            warm(t)
    out: list[dict] = []
    if workers <= 1:
        for t in tasks:
            out.append(run_task(t))
            if progress:
                progress(1)
        return out
    with multiprocessing.get_context("fork").Pool(workers) as pool:
        for r in pool.imap(run_task, tasks, chunksize=1):
            out.append(r)
            if progress:
                progress(1)
    return out
