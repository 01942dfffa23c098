"""The speed targets of ``make bench``: each measured beside its target and, where there is
one, the floor measured in the same run (so that the ratio, not the noisy absolute time,
is what is judged).

Floors: the compiled 27-candidate step kernel alone (what a step of the compiled walk costs
without its target, motion certificate and repeat test), the plain-float reference of the
point path, PyBullet's own collision pass for 27 arm copies (pose,
``performCollisionDetection``, contacts), the plans per minute of the plans' own time (no
process, queue or store), and RRT-Connect's median plan time.  The
numpy reference of the neighbour step (the code the kernels replaced, still the tests'
reference) is timed beside them (:func:`reference_step`).
"""

from __future__ import annotations

import functools
import statistics
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass

import numpy as np

from ..kernels.field import point_path as compiled_point_path
from ..planners.field import Field
from ..planners.improved.invisible import invisible_obstacle
from ..planners.improved.virtual_target import point_path
from ..planners.motion import ArmChecker
from ..planners.neighbours import OFFSETS, select
from ..planners.problem import ArmSettings
from ..planners.registry import plan_arm
from ..robot.kinematics import NeighbourKinematics
from ..runs.execute import run_plan
from ..runs.posed import posed
from ..scenarios.generator import generate
from ..scenarios.load import load_scenario
from ..scenarios.mbm import SETS
from ..scenarios.model import Scenario
from ..world import open_world
from ..world.collision import arm_hits_balls
from ..world.obstacles import ball_arrays
from .mbm import MBM_ROOT


@dataclass(frozen=True)
class Target:
    """One line of the targets table: what, the measured value, the target, the floor."""

    what: str
    value: float
    goal: float
    unit: str
    floor: float | None = None
    higher_is_better: bool = False

    def row(self) -> str:
        met = self.value >= self.goal if self.higher_is_better else self.value <= self.goal
        sign = ">=" if self.higher_is_better else "<="
        floor = "–" if self.floor is None else f"{self.floor:.3g} {self.unit}"
        ratio = "–" if self.floor is None else f"{self.value / self.floor:.2f}"
        return (
            f"| {self.what} | {self.value:.3g} {self.unit} | {sign} {self.goal:.3g} {self.unit} | "
            f"{floor} | {ratio} | {'met' if met else 'not met'} |"
        )


def _median_time(fn: Callable[[], object], repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


@functools.lru_cache(maxsize=2)
def _path_states(name: str = "paper-5.1"):
    """The scenario, its parameters and its improved plan (analytic), planned once."""
    s = load_scenario(name)
    p = s.params()
    r = run_plan(s, "improved", 0, "analytic")
    return s, p, r


def reference_step(repeat: int = 20) -> float:
    """Median seconds of the numpy reference step (kinematics by one product, Table 2,
    forces and ranking) over the configurations of the 5.1 path."""
    s, p, r = _path_states()
    field_ = Field(s.balls, p, invisible_obstacle(p))
    kin = NeighbourKinematics(p.step * OFFSETS)
    centers, radii = ball_arrays(s.balls)
    goal = np.asarray(s.goal)
    times = []
    for q, x in zip(r.joints[:-1, :3], r.end_points[:-1], strict=True):

        def step(q=q, x=x):
            pts = kin.points(q)
            valid = ~arm_hits_balls(pts, centers, radii, p.link_radius)
            idx = np.flatnonzero(valid)
            select(field_, pts[idx, 3], x, goal, p.selection, p.eq17_step)

        times.append(_median_time(step, repeat))
    return statistics.median(times)


def point_path_times(repeat: int = 20) -> tuple[float, float]:
    """Median seconds of the compiled and of the plain-float point path (150 points at most)
    from the end points of the 5.1 path."""
    s, p, r = _path_states()
    f = Field(s.balls, p, invisible_obstacle(p))
    goal = np.asarray(s.goal)
    limit = max(p.vt_threshold, p.vt_range_max) + p.vt_point_step
    ours, ref = [], []
    for x in r.end_points[:-1]:
        ours.append(
            _median_time(
                lambda x=x: compiled_point_path(
                    x, goal, f.arrays, p.vt_point_step, limit, p.vt_max_points
                ),
                repeat,
            )
        )
        ref.append(
            _median_time(
                lambda x=x: point_path(x, goal, f, p.vt_point_step, limit, p.vt_max_points), repeat
            )
        )
    return statistics.median(ours), statistics.median(ref)


def bullet_pass(repeat: int = 20) -> float:
    """Median seconds of PyBullet's own collision pass for the 27 neighbours of each
    configuration of the 5.1 path."""
    s, p, r = _path_states()
    offsets = p.step * OFFSETS
    times = []
    with open_world("bullet", s.balls, p.link_radius) as world:
        for q in r.joints[:-1, :3]:
            cand = q + offsets
            times.append(_median_time(lambda cand=cand: world.in_collision(cand), repeat))
    return statistics.median(times)


def bullet_setup(repeat: int = 20) -> float:
    """Median seconds to set up the (shared) PyBullet world for a new scenario."""
    a, b = load_scenario("paper-5.1"), load_scenario("paper-5.2")
    with open_world("bullet", a.balls):
        pass

    def enter() -> None:
        for s in (a, b):
            with open_world("bullet", s.balls):
                pass

    return _median_time(enter, repeat) / 2


def floor_scenarios(n_per_count: int = 8) -> Iterator[Scenario]:
    """The 5 x n generated scenarios (1-5 balls) on which ``make bench`` times RRT-Connect
    against its floor and against the improved planner."""
    for c in (1, 2, 3, 4, 5):
        for i, ss in enumerate(np.random.SeedSequence([2026, c]).spawn(n_per_count)):
            yield generate(c, np.random.default_rng(ss), f"floor-{c}-{i}", "head-on")[0]


VAMP_MEDIAN_US = {"ur5": 61.0, "panda": 71.0}
"""VAMP 0.6.4's median RRT-Connect plan on all of MotionBenchMaker's problems of the arm,
µs of CPU, its simplification apart (built from its source distribution and run on the
machine of docs/speed.md's first measurement: 689 of 700 UR5 and 699 of 700 Panda
problems solved); the goal is 10 times it."""
MBM_PER_SCENE = 3
"""MotionBenchMaker problems per scene that :func:`mbm_rrtconnect` plans (the first, in
the order of their names)."""


def mbm_rrtconnect(robot: str, per_scene: int = MBM_PER_SCENE) -> dict[str, float]:
    """RRT-Connect on the first ``per_scene`` problems of each MotionBenchMaker scene of
    ``robot`` (seed 0, after one plan to warm): the median CPU time of a plan without its
    simplification (``plan``) and with it (``simplified``), the solved count, and the
    floor: the plan's configuration checks at the compiled batch rate of the arm's own
    checker (:meth:`~repro.planners.motion.ArmChecker.in_collision` on 2,000 random
    configurations of the first problem's world), what the plan's checks would cost were
    they all one batch."""
    files = [f for s in SETS for f in sorted((MBM_ROOT / robot / s).glob("*.toml"))[:per_scene]]
    problems = [posed(f.read_text(encoding="utf-8"), str(f), "") for f in files]
    first = problems[0]
    plan_arm("rrtconnect", first.world, first.problem, first.params, ArmSettings(), 0)
    chain = first.chain
    rng = np.random.default_rng(0)
    Q = chain.lower + (chain.upper - chain.lower) * rng.random((2000, chain.dof))
    checker = ArmChecker(first.world)
    checker.in_collision(Q[:10])
    t0 = time.process_time()
    checker.in_collision(Q)
    per_check = (time.process_time() - t0) / len(Q)
    plans, simplified, floors, solved = [], [], [], 0
    for p in problems:
        t0 = time.process_time()
        plan = plan_arm("rrtconnect", p.world, p.problem, p.params, ArmSettings(), 0)
        cpu = time.process_time() - t0
        simplified.append(cpu)
        plans.append(cpu - (plan.details.simplify_s or 0.0))
        floors.append(plan.checker.checks * per_check)
        solved += plan.success
    return {
        "plan": statistics.median(plans),
        "simplified": statistics.median(simplified),
        "floor": statistics.median(floors),
        "solved": solved,
        "problems": len(problems),
    }


def targets(measured: dict[str, float]) -> list[Target]:
    """The targets, from what ``make bench`` measured (``walk_step`` with its kernel's own
    ``step_kernel``, ``step_bullet``, ``plan51_analytic``, ``plan51_bullet`` in
    s; ``plans_per_min_2`` with its ``plans_per_min_2_ceiling``; and, with OMPL,
    ``improved_plan_gen``, ``rrtconnect_plan_gen`` in s) and the floors measured here.

    The three speed targets: the analytic step, a step of the compiled walk, at most 5 µs
    (floor: its compiled step kernel alone);
    at least 30,000 plans a minute on 2 workers (floor: the rate of the plans' own time,
    nothing else); the improved planner's median plan time at most twice RRT-Connect's on
    the same generated scenarios (floor: RRT-Connect's); and, with OMPL, ``mbm_ur5`` and
    ``mbm_panda`` (s, with their ``_floor``): the median RRT-Connect plan on
    MotionBenchMaker at most 10 times VAMP's (:data:`VAMP_MEDIAN_US`; floor: its checks at
    the compiled batch rate, :func:`mbm_rrtconnect`)."""
    path_ours, path_ref = point_path_times()
    bpass = bullet_pass()
    setup = bullet_setup()
    out = [
        Target(
            "analytic step, the compiled walk (floor: its 27-candidate step kernel alone)",
            measured["walk_step"] * 1e6,
            5.0,
            "µs",
            measured["step_kernel"] * 1e6,
        ),
        Target(
            "point path of Sec. 4.2.1 (floor: its plain-float reference)",
            path_ours * 1e6,
            10.0,
            "µs",
            path_ref * 1e6,
        ),
        Target("paper-5.1 improved plan, analytic", measured["plan51_analytic"] * 1e3, 1.5, "ms"),
        Target(
            "bullet step (floor: PyBullet's own pass)",
            measured["step_bullet"] * 1e6,
            1.5 * bpass * 1e6,
            "µs",
            bpass * 1e6,
        ),
        Target("bullet set-up per plan", setup * 1e3, 3.0, "ms"),
        Target(
            "paper-5.1 improved plan, bullet (goal: 3 x analytic + set-up)",
            measured["plan51_bullet"] * 1e3,
            (3 * measured["plan51_analytic"] + setup) * 1e3,
            "ms",
        ),
        Target(
            "plans per minute, improved, 3 balls, 2 workers (floor: the plans' own time)",
            measured["plans_per_min_2"],
            30000.0,
            "/min",
            measured["plans_per_min_2_ceiling"],
            higher_is_better=True,
        ),
    ]
    if "improved_plan_gen" in measured:
        rrt = measured["rrtconnect_plan_gen"] * 1e3
        what = "improved median plan, 40 generated scenarios (goal: 2 x RRT-Connect's; floor: "
        out.append(
            Target(what + "RRT-Connect's)", measured["improved_plan_gen"] * 1e3, 2 * rrt, "ms", rrt)
        )
    for robot, vamp in VAMP_MEDIAN_US.items():
        if f"mbm_{robot}" in measured:
            what = (
                f"MotionBenchMaker {robot} RRT-Connect median plan, CPU (goal: 10 x VAMP's "
                f"{vamp:g} µs; floor: its checks at the compiled batch rate)"
            )
            value, floor = measured[f"mbm_{robot}"] * 1e3, measured[f"mbm_{robot}_floor"] * 1e3
            out.append(Target(what, value, 10 * vamp * 1e-3, "ms", floor))
    return out


TABLE_HEAD = "| target | measured | goal | floor | ratio to floor | |\n|---|---|---|---|---|---|"
