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
from ..planners.neighbours import OFFSETS, select
from ..robot.kinematics import NeighbourKinematics
from ..runs.execute import run_plan
from ..scenarios.generator import generate
from ..scenarios.load import load_scenario
from ..scenarios.model import Scenario
from ..world import open_world
from ..world.collision import arm_hits_balls
from ..world.obstacles import ball_arrays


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


def targets(measured: dict[str, float]) -> list[Target]:
    """The targets, from what ``make bench`` measured (``walk_step`` with its kernel's own
    ``step_kernel``, ``step_bullet``, ``plan51_analytic``, ``plan51_bullet`` in
    s; ``plans_per_min_2`` with its ``plans_per_min_2_ceiling``; and, with OMPL,
    ``improved_plan_gen``, ``rrtconnect_plan_gen`` in s) and the floors measured here.

    The three speed targets: the analytic step, a step of the compiled walk, at most 5 µs
    (floor: its compiled step kernel alone);
    at least 30,000 plans a minute on 2 workers (floor: the rate of the plans' own time,
    nothing else); the improved planner's median plan time at most twice RRT-Connect's on
    the same generated scenarios (floor: RRT-Connect's)."""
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
    return out


TABLE_HEAD = "| target | measured | goal | floor | ratio to floor | |\n|---|---|---|---|---|---|"
