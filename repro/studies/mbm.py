"""The benchmark on MotionBenchMaker's problems: every arm planner on the converted sets
of ``scenarios/mbm/ROBOT`` (:mod:`repro.scenarios.mbm`), one checker for all.

The subset is fixed before any run: the first ``per_scene`` problems of each of the seven
scenes, in file order (``--per-scene 100`` is the full sets).  No problem is left out for
its outcome; a problem whose start or goal collides under the spheres stays in and fails
for every planner alike.  Each plan's path is re-checked densely against the exact
primitives (:mod:`repro.planners.arm.result`).  Times exclude compilation: the kernels are
compiled (or loaded) before the first plan.

The report (:func:`markdown`) is a section of BENCHMARK.md per robot: success with Wilson
intervals, costs and path quality, success per scene, and paired comparisons by problem
(the problem is the unit; a failure is an outcome) with Holm's correction, beside VAMP's
published RRT-Connect numbers on the same problems (:data:`VAMP_ANCHORS`).
"""

from __future__ import annotations

import dataclasses
import functools
import multiprocessing
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..planners.arm.checker import ArmChecker
from ..planners.arm.lattice import ArmProblem, ArmSettings
from ..planners.arm.registry import ARM_PLANNERS, COMPLETE, plan_arm
from ..planners.arm.result import measure
from ..planners.params import PlannerParams
from ..robot.arms import arm
from ..robot.numeric_ik import solve
from ..scenarios.arm import ArmScenario, load_arm_scenario
from ..world.arm_world import ArmWorld

MBM_ROOT = Path(__file__).resolve().parents[2] / "scenarios" / "mbm"
"""The committed converted sets, one folder per robot, one per scene."""
SCENES = (
    "table_pick",
    "table_under_pick",
    "box",
    "bookshelf_small",
    "bookshelf_tall",
    "bookshelf_thin",
    "cage",
)
"""MotionBenchMaker's seven scenes, in the order VAMP lists them."""
ROBOTS = ("ur5", "panda")
"""The robots with converted sets."""
DEFAULT_PER_SCENE = 10
"""Problems per scene of ``make benchmark-mbm`` (the issue's "stated subset")."""

VAMP_ANCHORS = {
    "ur5": {"solved": "608 / 608 valid / 700", "plan_us": 39, "total_us": 111.5, "cost": 10.18},
    "panda": {"solved": "699 / 699 valid / 700", "plan_us": 35, "total_us": 99, "cost": 7.76},
}
"""VAMP's RRT-Connect on all 700 problems per robot (``resources/README.md`` of
KavrakiLab/vamp, "Reference Timings", AMD Ryzen 9 7950X, default settings with
dynamic-domain RRT-Connect): problems solved / valid / total, median planning time and
median total time with simplification, µs, and median initial path cost (L2, rad)."""

SLOW = ("ompl-rrtstar", "ompl-informed-rrtstar", "ompl-sorrtstar")
"""OMPL planners left out of the default run: about 2.5 s a plan here, each mostly a failed
5,000-poll query; they stop at their first solution, as RRT does (``--planners all``)."""

START = " (wrist at start)"
"""The suffix of the paper's planners' names under the ``wrist = "start"`` reading."""
PAIRS = (
    ("improved", "baseline"),
    ("improved" + START, "baseline" + START),
    ("improved", "rrtconnect"),
    (COMPLETE, "rrtconnect"),
)
"""The paired comparisons: the paper's claim (Sec. 5.3) under each reading, then each
against RRT-Connect."""


DEFAULT_PLANNERS = tuple(n for n in ARM_PLANNERS if n not in SLOW)
"""``make benchmark-mbm``'s planners: all but :data:`SLOW`."""


@dataclass(frozen=True)
class Task:
    """One plan: the robot, the scenario file, the planner, the seed and, for the paper's
    planners, the reading of the joints off the lattice (``wrist``)."""

    robot: str
    path: str
    planner: str
    seed: int
    wrist: str = "goal"

    @property
    def label(self) -> str:
        """The planner as the report names it (the wrist reading when not the default)."""
        return self.planner if self.wrist == "goal" else self.planner + START


def problem_files(robot: str, per_scene: int, root: Path = MBM_ROOT) -> list[Path]:
    """The first ``per_scene`` problem files of each scene of ``robot``, in file order."""
    out = []
    for scene in SCENES:
        files = sorted((root / robot / scene).glob("*.toml"))
        out.extend(files[:per_scene])
    return out


@functools.lru_cache(maxsize=64)
def _scenario(path: str) -> tuple[ArmScenario, ArmWorld]:
    sc = load_arm_scenario(path)
    return sc, ArmWorld(arm(sc.robot), sc.obstacles)


_CONTEXT: dict[str, object] = {}


IK = "numeric-ik"
"""The task that times the numeric IK instead of planning (:func:`ik_task`)."""
SAME_CONFIGURATION = 1e-3
"""rad: an IK solution within this of the goal configuration in every joint is it."""


def ik_task(task: Task) -> dict:
    """Numeric IK (:func:`repro.robot.numeric_ik.solve`, the pose problem) of the tip pose
    of the problem's goal configuration, from its start configuration, then from seeded
    random ones; a solution must be out of collision (the arm checker, counted)."""
    sc, world = _scenario(task.path)
    checker = ArmChecker(world)
    chain = world.chain
    target = chain.tip_frame(np.asarray(sc.goal))
    rng = np.random.default_rng(task.seed)
    r = solve(chain, target, np.asarray(sc.start), rng, lambda q: not checker.colliding(q))
    same = r.q is not None and bool(np.all(np.abs(r.q - np.asarray(sc.goal)) <= SAME_CONFIGURATION))
    return {
        "kind": "ik",
        "robot": task.robot,
        "scenario": sc.name,
        "scene": Path(task.path).parent.name,
        "seed": task.seed,
        "found": r.q is not None,
        "same": same,
        "seconds": r.seconds,
        "starts": r.starts,
        "iterations": r.iterations,
        "checks": checker.checks,
    }


def run_task(task: Task) -> dict:
    """Plan ``task`` with the context's parameters and settings, measured: a JSON dict."""
    if task.planner == IK:
        return ik_task(task)
    params: PlannerParams = _CONTEXT["params"]  # type: ignore[assignment]
    settings: ArmSettings = _CONTEXT["settings"]  # type: ignore[assignment]
    settings = dataclasses.replace(settings, wrist=task.wrist)
    sc, world = _scenario(task.path)
    problem = ArmProblem(sc.start, sc.goal, sc.name)
    plan = plan_arm(task.planner, world, problem, params, settings, task.seed)
    result = measure(plan, world, task.label, problem, task.seed, params, settings)
    out = result.to_json()
    out["scene"] = Path(task.path).parent.name
    del out["path"]  # the paths stay out of the report's data (re-plan to see one)
    return out


def warm(robot: str) -> None:
    """Compile (or load) the arm kernels on one problem of ``robot`` before any plan is
    timed."""
    files = problem_files(robot, 1)
    sc, world = _scenario(str(files[0]))
    problem = ArmProblem(sc.start, sc.goal, sc.name)
    params, settings = PlannerParams(), ArmSettings()
    plan = plan_arm("improved", world, problem, params, settings, 0)
    measure(plan, world, "improved", problem, 0, params, settings)


def run(
    tasks: Sequence[Task],
    params: PlannerParams,
    settings: ArmSettings,
    workers: int = 1,
    progress: Callable[[int], None] | None = None,
) -> list[dict]:
    """Every task's result, in task order (``workers`` processes, forked after the
    kernels are warm)."""
    _CONTEXT.update(params=params, settings=settings)
    for robot in dict.fromkeys(t.robot for t in tasks):
        warm(robot)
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
