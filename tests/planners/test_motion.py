"""The exact adaptive motion validation against dense re-checks."""

import numpy as np
import pytest
from conftest import random_joints

from repro.planners import motion
from repro.planners.motion import (
    COLLIDES,
    FREE,
    UNPROVEN,
    ArmChecker,
    Checker,
    CollisionChecker,
    motion_steps,
)
from repro.robot.arms import arm
from repro.robot.kinematics import arm_points, link_sweep_bounds
from repro.robot.model import DEFAULT_LINK_RADIUS, PUMA560, table1_arm, within_limits
from repro.world import AnalyticWorld
from repro.world.arm_world import ArmWorld
from repro.world.obstacles import Ball
from repro.world.primitives import Primitive

DENSE = 1e-4
"""The dense re-check's resolution, rad per joint."""


def ball_near_arm(rng, q):
    """A ball whose surface is 0.1 mm to 10 mm from a random point of a link at q (the
    other links may come nearer)."""
    pts = arm_points(q)
    k, t = int(rng.integers(3)), rng.uniform()
    p = pts[k] + t * (pts[k + 1] - pts[k])
    axis = (pts[k + 1] - pts[k]) / np.linalg.norm(pts[k + 1] - pts[k])
    n = rng.normal(size=3)
    n -= (n @ axis) * axis  # perpendicular to the link, so p is its point nearest the ball
    n /= np.linalg.norm(n)
    r = rng.uniform(0.05, 0.2)
    gap = 10 ** rng.uniform(-4, -2)
    return Ball(tuple(p + n * (r + DEFAULT_LINK_RADIUS + gap)), r)


@pytest.mark.slow
def test_never_accepts_a_motion_a_dense_recheck_finds_in_collision(rng):
    verdicts = {FREE: 0, COLLIDES: 0, UNPROVEN: 0}
    near_misses = 0
    for qa in random_joints(rng, 3000, 3):
        world = AnalyticWorld([ball_near_arm(rng, qa)])
        qb = qa + rng.uniform(-1, 1, 3) * 10 ** rng.uniform(-3, -1)
        if not within_limits(qb):
            continue
        verdict = Checker(world).motion(qa, qb)
        verdicts[verdict] += 1
        dense = np.vstack([qa, motion_steps(qa, qb, DENSE)])
        clear = world.clearance(dense)
        if verdict == FREE:
            assert not world.in_collision(dense).any()
            near_misses += clear.min() < 1e-3
        elif verdict == COLLIDES:
            # a configuration on the motion is in collision: the dense samples come within
            # the sweep between two of them
            sweep = float(np.abs(qb - qa) @ link_sweep_bounds().max(axis=0)) / len(dense)
            assert clear.min() <= sweep
    assert verdicts[FREE] > 1000 and verdicts[COLLIDES] > 300, verdicts
    assert near_misses > 100  # accepted motions that pass within 1 mm of the ball
    assert verdicts[UNPROVEN] <= 0.01 * sum(verdicts.values())


def away_from_a_ball(gap):
    """A world, and a lambda-long move of one joint that takes the wrist straight away from
    a ball ``gap`` m from its capsule end."""
    qa = np.array([0.3, -0.6, 0.9])
    elbow, wrist = arm_points(qa)[2:]
    out = (wrist - elbow) / np.linalg.norm(wrist - elbow)
    r = 0.1
    world = AnalyticWorld([Ball(tuple(wrist + out * (r + DEFAULT_LINK_RADIUS + gap)), r)])
    assert abs(float(world.clearance(qa)) - gap) < 1e-12
    # the joint move that increases the clearance fastest, lambda = 0.01 pi long
    best = max(
        (s * np.eye(3)[i] for i in range(3) for s in (-1, 1)),
        key=lambda d: float(world.clearance(qa + 1e-6 * d)),
    )
    return world, qa, qa + 0.01 * np.pi * best


def test_accepts_a_motion_straight_away_from_a_ball_at_half_a_millimetre():
    world, qa, qb = away_from_a_ball(0.0005)
    clear = world.clearance(np.vstack([qa, motion_steps(qa, qb, DENSE)]))
    assert np.all(np.diff(clear) > 0)  # straight away from the ball
    checker = Checker(world)
    assert checker.motion(qa, qb) == FREE and checker.checks > 2  # it had to bisect


def test_a_motion_through_a_ball_collides_and_an_empty_world_is_free():
    qa, qb = np.array([-0.5, -0.6, 0.9]), np.array([0.5, -0.6, 0.9])
    mid = arm_points(np.array([0.0, -0.6, 0.9]))[3]
    ball = Ball(tuple(mid), 0.05)
    checker = Checker(AnalyticWorld([ball]))
    assert checker.motion(qa, qb) == COLLIDES
    empty = Checker(AnalyticWorld([]))
    assert empty.motion(qa, qb) == FREE and empty.checks == 2


def test_the_evaluation_budget_ends_in_unproven(monkeypatch):
    world, qa, qb = away_from_a_ball(0.0005)
    monkeypatch.setattr(motion, "MAX_EVALUATIONS", 1)
    checker = Checker(world)
    assert checker.motion(qa, qb) == UNPROVEN and checker.unproven == 1


def test_counts_and_the_single_configuration_path_agree_with_the_batch(rng):
    world = AnalyticWorld([Ball((0.5, 0.1, 0.0), 0.15), Ball((0.3, -0.3, 0.2), 0.1)])
    checker = Checker(world)
    q = random_joints(rng, 2000, 3)
    batch = checker.in_collision(q)
    single = np.array([checker.colliding(x) for x in q])
    assert np.array_equal(batch, single) and 0.05 < batch.mean() < 0.95
    assert (checker.checks, checker.motion_checks, checker.unproven) == (4000, 0, 0)


@pytest.mark.parametrize("link", [0, 1, 2])
def test_link_sweep_bounds_bound_every_link_point(rng, link):
    bounds = link_sweep_bounds()[link]
    for _ in range(200):
        qa = rng.uniform(PUMA560.lower[:3], PUMA560.upper[:3])
        qb = qa + rng.uniform(-0.2, 0.2, 3)
        path = arm_points(np.vstack([qa, motion_steps(qa, qb, 1e-3)]))
        for t in (0.0, 0.5, 1.0):
            p = path[:, link] + t * (path[:, link + 1] - path[:, link])
            travelled = np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1))
            assert travelled <= float(np.abs(qb - qa) @ bounds) + 1e-12


def test_the_checker_refuses_a_robot_of_another_structure():
    import dataclasses

    links = (dataclasses.replace(PUMA560.dh[0], a=0.2), *PUMA560.dh[1:])
    other = table1_arm(links, "other")
    with pytest.raises(ValueError, match="PUMA560 structure"):
        Checker(AnalyticWorld([], robot=other), other)


def test_both_checkers_keep_the_one_protocol():
    """The PUMA560's checker and another arm's answer the same questions, and count a
    configuration's check and a motion's check alike: a free motion from a checked start
    is one motion check, and each answer it computes is a check."""
    puma = Checker(AnalyticWorld([Ball((0.6, 0.6, 0.6), 0.05)]), PUMA560)
    box = Primitive("box", (2.0, 2.0, 2.0), (0, 0, 0, 1), (0.1, 0.1, 0.1), "far")
    ur5 = ArmChecker(ArmWorld(arm("ur5"), (box,)))
    for checker, dof in ((puma, 3), (ur5, 6)):
        assert isinstance(checker, CollisionChecker)
        q = np.zeros(dof)
        assert not checker.colliding(q) and (checker.checks, checker.motion_checks) == (1, 0)
        assert checker.in_collision(np.zeros((2, dof))).tolist() == [False, False]
        assert checker.checks == 3
        assert checker.free(q, q + 0.01) and checker.motion_checks == 1
        assert checker.unproven == 0
