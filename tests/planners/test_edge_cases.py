"""Plans at the edges: a start already at the goal, a path made mostly of uncounted moves."""

import dataclasses

import numpy as np
import pytest

from repro.planners.extras import installed
from repro.planners.registry import PLANNERS
from repro.robot.kinematics import wrist_centre
from repro.scenarios.load import load_scenario
from repro.world import AnalyticWorld


@pytest.fixture(scope="module")
def paper51():
    sc = load_scenario("paper-5.1")
    return sc, sc.params()


@pytest.mark.parametrize("name", list(PLANNERS))
def test_a_start_at_the_goal_is_the_path_with_no_move(paper51, name):
    spec = PLANNERS[name]
    if spec.extra and not installed(spec.extra):
        pytest.skip(f"needs the [{spec.extra}] extra")
    sc, params = paper51
    start = np.asarray(sc.problem.start, dtype=float)
    problem = dataclasses.replace(sc.problem, goal=tuple(wrist_centre(start[:3])))
    r = spec.solve(AnalyticWorld(sc.balls, params.link_radius), problem, params, 0)
    assert r.success and r.s_sum == 0
    np.testing.assert_array_equal(r.joints, start[None])


def test_a_path_of_uncounted_moves_is_warned_of(paper51):
    sc, params = paper51
    params = dataclasses.replace(
        params, record_repeat=True, count_jumpouts=False, repeat_tolerance=0.1
    )
    r = PLANNERS["improved"].solve(
        AnalyticWorld(sc.balls, params.link_radius), sc.problem, params, 0
    )
    n = len(r.joints) - 1
    assert r.success and 2 * r.s_sum < n
    assert (
        f"the metrics count {r.s_sum} of the {n} executed moves: count_jumpouts = false "
        f"leaves out the {n - r.s_sum} jump-out moves and recorded repeats"
    ) in r.warnings
    plain = PLANNERS["improved"].solve(
        AnalyticWorld(sc.balls, params.link_radius), sc.problem, sc.params(), 0
    )
    assert plain.warnings == []
