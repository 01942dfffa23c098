"""The benchmark on MotionBenchMaker's problems: every arm planner on the converted sets
of ``scenarios/mbm/ROBOT`` (:mod:`repro.scenarios.mbm`), one checker for all.

The subset is fixed before any run: the first ``per_scene`` problems of each of the seven
scenes, in file order (``--per-scene 100`` is the full sets).  No problem is left out for
its outcome; a problem whose start or goal collides under the spheres stays in and fails
for every planner alike.  Each plan's path is re-checked densely against the exact
primitives (:func:`repro.planners.result.measure`).  Times exclude compilation: the kernels are
compiled (or loaded) before the first plan.

The report (:func:`markdown`) is a section of BENCHMARK.md per robot: success with Wilson
intervals, costs and path quality, success per scene, and paired comparisons by problem
(the problem is the unit; a failure is an outcome) with Holm's correction, beside VAMP's
published RRT-Connect numbers on the same problems (:data:`VAMP_ANCHORS`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..planners.catalogue import ARM_PLANNERS, COMPLETE
from ..planners.motion import ArmChecker
from ..robot.numeric_ik import solve
from ..runs.task import Task
from ..scenarios.mbm import SETS

MBM_ROOT = Path(__file__).resolve().parents[2] / "scenarios" / "mbm"
"""The committed converted sets, one folder per robot, one per scene."""
SCENES = SETS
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
"""The suffix of the paper's planners' names under the ``wrist = "start"`` reading
(:attr:`repro.runs.task.Task.label_planner`)."""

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


def problem_files(robot: str, per_scene: int, root: Path = MBM_ROOT) -> list[Path]:
    """The first ``per_scene`` problem files of each scene of ``robot``, in file order."""
    out = []
    for scene in SCENES:
        files = sorted((root / robot / scene).glob("*.toml"))
        out.extend(files[:per_scene])
    return out


SAME_CONFIGURATION = 1e-3
"""rad: an IK solution within this of the goal configuration in every joint is it."""


@dataclass(frozen=True)
class IKResult:
    """One numeric IK of a problem's goal tip pose (:func:`time_ik`): whether it found a
    collision-free configuration, whether that was the goal configuration itself, its
    time (s), starts and configuration checks."""

    robot: str
    scenario: str
    found: bool
    same: bool
    seconds: float
    starts: int
    checks: int


def time_ik(task: Task) -> IKResult:
    """Numeric IK (:func:`repro.robot.numeric_ik.solve`, the pose problem) of the tip pose
    of ``task``'s goal configuration, from its start configuration, then from seeded
    random ones (``task.seed``); a solution must be out of collision (the arm checker,
    counted)."""
    p = task.posed()
    checker = ArmChecker(p.world)
    chain = p.chain
    goal = np.asarray(p.problem.goal, dtype=float)
    rng = np.random.default_rng(task.seed)
    start = np.asarray(p.problem.start, dtype=float)
    r = solve(chain, chain.tip_frame(goal), start, rng, lambda q: not checker.colliding(q))
    same = r.q is not None and bool(np.all(np.abs(r.q - goal) <= SAME_CONFIGURATION))
    return IKResult(
        chain.name, p.problem.name, r.q is not None, same, r.seconds, r.starts, checker.checks
    )
