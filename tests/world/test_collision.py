import numpy as np
import pytest
from conftest import random_joints
from numpy.testing import assert_allclose

from repro.world import AnalyticWorld, bullet_world
from repro.world.collision import segment_ball_distance, segment_hits_ball
from repro.world.obstacles import Ball

C = np.array([[0.0, 0.0, 0.0]])
R = np.array([1.0])


@pytest.mark.parametrize(
    "p, q, hit",
    [
        ((-2, 2, 0), (2, 2, 0), False),  # no real root
        ((-2, 1, 0), (2, 1, 0), True),  # tangent: one root in [0, 1]
        ((2, 1, 0), (4, 1, 0), False),  # tangent line, root t < 0
        ((-2, 0, 0), (0, 0, 0), True),  # one root inside [0, 1]
        ((-0.5, 0, 0), (0.5, 0, 0), True),  # inside the ball: t1 < 0 and t2 > 1
        ((2, 0, 0), (3, 0, 0), False),  # both roots below 0
        ((-3, 0, 0), (-2, 0, 0), False),  # both roots above 1
        ((-2, 0, 0), (2, 0, 0), True),  # both roots inside
    ],
)
def test_table2_cases(p, q, hit):
    got = segment_hits_ball(np.array(p, float), np.array(q, float), C, R)
    assert bool(got[0]) is hit


def test_verdict_matches_distance(rng):
    p = rng.uniform(-2, 2, (5000, 3))
    q = rng.uniform(-2, 2, (5000, 3))
    d = segment_ball_distance(p, q, C)[:, 0]
    hit = segment_hits_ball(p, q, C, R)[:, 0]
    away = np.abs(d - 1.0) > 1e-9
    assert np.array_equal(hit[away], (d < 1.0)[away])


def random_balls(rng, n):
    centers = rng.uniform([-0.8, -0.8, -0.8], [0.8, 0.8, 0.8], (n, 3))
    radii = rng.uniform(0.03, 0.3, n)
    return [Ball(tuple(c), float(r)) for c, r in zip(centers, radii, strict=True)]


def test_analytic_and_bullet_agree(rng):
    """>= 2000 random configurations against random balls: same verdict, same clearance."""
    n_checked = 0
    for _ in range(5):
        balls = random_balls(rng, 3)
        q = random_joints(rng, 420, 3)
        analytic = AnalyticWorld(balls)
        with bullet_world(balls) as bullet:
            clear_b = bullet.clearance(q)
            hit_b = bullet.in_collision(q)
        clear_a = analytic.clearance(q)
        hit_a = analytic.in_collision(q)
        assert_allclose(clear_b, clear_a, atol=1e-6)
        away = np.abs(clear_a) > 1e-6
        assert np.array_equal(hit_a[away], hit_b[away])
        assert 0 < hit_a.sum() < len(q)  # both verdicts occur
        n_checked += len(q)
    assert n_checked >= 2000


def test_no_balls_means_no_collision(rng):
    q = random_joints(rng, 10, 3)
    world = AnalyticWorld([])
    assert not world.in_collision(q).any()
    assert np.isinf(world.clearance(q)).all()
