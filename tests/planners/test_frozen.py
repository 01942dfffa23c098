"""No lattice planner freezes against an obstacle while it could still move.

Before the exact motion validation, an arm within about 1.4 mm of a ball could not pass
any motion check, and spent its whole jump-out budget at one configuration
(``scenarios/head-on/table5/s2.toml``, improved, seed 0, froze at step 31)."""

from collections import Counter
from pathlib import Path

import numpy as np
import pytest

from repro.planners.motion import FREE, Checker
from repro.planners.neighbours import CURRENT, OFFSETS
from repro.robot.model import within_limits
from repro.runs.execute import run_plan
from repro.scenarios.generator import generate
from repro.scenarios.load import load_scenario
from repro.world import AnalyticWorld

ROOT = Path(__file__).resolve().parents[2]
COMMITTED = sorted(
    str(p.relative_to(ROOT)) for p in (ROOT / "scenarios").glob("**/table[5-7]/*.toml")
)


def generated(n: int = 20):
    """Scenarios from the seeded generator that no planner was tuned on."""
    out = []
    for i, ss in enumerate(np.random.SeedSequence(909).spawn(n)):
        sc, _ = generate(1 + i % 5, np.random.default_rng(ss), f"frozen-{i}", "head-on")
        out.append(sc)
    return out


def frozen_at(record) -> int | None:
    """The step at which the run ended with five or more jump-outs (traps) in a row with
    the arm unmoved, or None."""
    tail = record.extreme_points[-5:]
    if len(tail) == 5 and len(set(tail)) == 1 and tail[0] == record.s_sum + 1:
        return tail[0]
    return None


def free_neighbour_exists(scenario, record, step: int) -> bool:
    """Has the configuration after ``step - 1`` steps a neighbour within the limits, out of
    collision, with a provably free motion?"""
    world = AnalyticWorld(scenario.balls, record.params.link_radius)
    T = np.asarray(record.joints)[step - 1, :3]
    checker = Checker(world)
    for i, d in enumerate(OFFSETS):
        q = T + record.params.step * d
        if i == CURRENT or not within_limits(q) or checker.colliding(q):
            continue
        if checker.motion(T, q) == FREE:
            return True
    return False


def test_table5_s2_is_no_longer_frozen():
    r = run_plan(load_scenario("scenarios/head-on/table5/s2.toml"), "improved", 0, "analytic")
    assert frozen_at(r) is None and max(Counter(r.extreme_points).values(), default=0) < 5
    assert r.motion_unproven == 0


@pytest.fixture(scope="module")
def scenarios():
    """The committed scenarios and the generated ones, made once for both planners (the
    generator takes seconds)."""
    return [load_scenario(s) for s in COMMITTED] + generated()


@pytest.mark.slow
@pytest.mark.parametrize("planner", ["improved", "baseline"])
def test_no_planner_freezes_while_a_free_move_exists(planner, scenarios):
    frozen = 0
    for sc in scenarios:
        r = run_plan(sc, planner, 0, "analytic")
        step = frozen_at(r)
        if step is not None:
            frozen += 1
            assert not r.success
            assert not free_neighbour_exists(sc, r, step), (sc.name, step, r.extreme_points)
    assert frozen <= len(scenarios) // 4  # the test exercises planners that mostly move
