"""Numeric IK for the shipped arms: it reaches its targets within its tolerances, inside
the limits, and answers what the forward kinematics say."""

from __future__ import annotations

import numpy as np
import pytest

from repro.robot.arms import arm
from repro.robot.numeric_ik import ORIENTATION_TOLERANCE, POSITION_TOLERANCE, descend, solve


@pytest.mark.slow
@pytest.mark.parametrize("robot", ["ur5", "panda", "iiwa"])
def test_pose_ik_reaches_reachable_poses(robot):
    chain = arm(robot)
    rng = np.random.default_rng(11)
    solved = 0
    for _ in range(6):
        target = chain.tip_frame(rng.uniform(chain.lower, chain.upper))
        seed = rng.uniform(chain.lower, chain.upper)
        r = solve(chain, target, seed, np.random.default_rng(0), lambda q: True)
        if r.q is None:
            continue
        solved += 1
        got = chain.tip_frame(r.q)
        assert np.linalg.norm(got[:3, 3] - target[:3, 3]) <= POSITION_TOLERANCE
        assert np.abs(got[:3, :3] - target[:3, :3]).max() < 10 * ORIENTATION_TOLERANCE
        assert np.all(r.q >= chain.lower) and np.all(r.q <= chain.upper)
    assert solved >= 5


def test_point_ik_moves_only_the_lattice_joints():
    chain = arm("ur5")
    rng = np.random.default_rng(12)
    goal = rng.uniform(chain.lower, chain.upper)
    point = chain.frames(goal)[4, :3, 3]
    start = rng.uniform(chain.lower, chain.upper)
    r = solve(chain, point, start, np.random.default_rng(0), lambda q: True, 3, 4)
    assert r.q is not None
    assert np.linalg.norm(chain.frames(r.q)[4, :3, 3] - point) <= POSITION_TOLERANCE
    assert np.array_equal(r.q[3:], start[3:])


def test_an_unreachable_point_is_not_solved():
    chain = arm("ur5")
    q, ok, n = descend(chain, np.array([5.0, 0.0, 1.0]), np.zeros(6), 3, 4)
    assert not ok and n > 0
    r = solve(
        chain,
        np.array([5.0, 0.0, 1.0]),
        np.zeros(6),
        np.random.default_rng(0),
        lambda q: True,
        3,
        4,
        restarts=3,
    )
    assert r.q is None and r.starts == 3
