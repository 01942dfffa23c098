"""The compiled kernels against their numpy and plain-float references."""

import numpy as np
import pytest
from conftest import random_joints

from repro.kernels.field import point_path as compiled_point_path
from repro.kernels.geometry import (
    arm_constants,
    arms_hit,
    config_hits,
    configs_hit,
    neighbour_points,
    offset_trig,
    pair_clearances,
)
from repro.kernels.motion import certify as compiled_certify
from repro.kernels.step import AT_ELBOW, AT_WRIST, MIN_FORCE, Rule, rank_neighbours
from repro.planners.field import Field
from repro.planners.improved.virtual_target import point_path
from repro.planners.motion import (
    COLLIDES,
    FREE,
    MAX_EVALUATIONS,
    MIN_RESOLUTION,
    UNPROVEN,
    Checker,
    certify,
)
from repro.planners.neighbours import FORCE_AT, FORCE_DIGITS, OFFSETS, RULES, select
from repro.planners.params import PlannerParams
from repro.robot.kinematics import NeighbourKinematics, arm_points, link_sweep_bounds
from repro.robot.model import PUMA560
from repro.world import AnalyticWorld
from repro.world.collision import arm_hits_balls, pair_clearance
from repro.world.obstacles import Ball, ball_arrays

CONSTS = arm_constants(PUMA560)
LAM = 0.01 * np.pi


def random_balls(rng, m):
    return [
        Ball(tuple(rng.uniform(-0.6, 0.6, 3)), float(rng.uniform(0.05, 0.25))) for _ in range(m)
    ]


def test_neighbour_points_match_the_reference_kinematics(rng):
    offsets = LAM * OFFSETS
    kin = NeighbourKinematics(offsets)
    out = np.empty((27, 4, 3))
    for T in random_joints(rng, 300, 3):
        neighbour_points(T, offset_trig(offsets), CONSTS, out)
        assert np.max(np.abs(out - kin.points(T))) < 1e-13
        assert np.max(np.abs(out - arm_points(T + offsets))) < 1e-13


@pytest.mark.parametrize("m", [0, 1, 4])
def test_table2_and_clearances_match_numpy(rng, m):
    balls = random_balls(rng, m)
    centers, radii = ball_arrays(balls)
    rl = 0.05
    q = random_joints(rng, 3000, 3)
    pts = arm_points(q)
    want = arm_hits_balls(pts, centers, radii, rl)
    assert np.array_equal(arms_hit(pts, centers, radii + rl), want)
    assert np.array_equal(configs_hit(q, CONSTS, centers, radii + rl), want)
    assert np.array_equal(
        [config_hits(x, CONSTS, centers, radii + rl) for x in q[:300]], want[:300]
    )
    c = np.empty((3, m))
    ref = pair_clearance(pts, centers, radii, rl)
    for i in range(0, 3000, 10):
        pair_clearances(pts[i], centers, radii, rl, c)
        assert np.array_equal(c, ref[i])
    if m:
        assert 0.02 < want.mean() < 0.98


def test_point_path_is_bit_identical_to_the_plain_float_reference(rng):
    params = PlannerParams()
    for _ in range(200):
        field_ = Field(tuple(random_balls(rng, int(rng.integers(0, 5)))), params, None)
        x, goal = rng.uniform(-0.5, 0.5, 3), rng.uniform(-0.5, 0.5, 3)
        want, reached = point_path(x, goal, field_, 0.02, 0.6, 150)
        got, n, r = compiled_point_path(x, goal, field_.arrays, 0.02, 0.6, 150)
        assert r == reached and n == len(want)
        assert got[:n].tolist() == [list(p) for p in want]


RULE_CASES = [
    (rule, at)
    for rule in RULES
    for at in FORCE_AT
    if at == "wrist" or rule != "eq17"
]


@pytest.mark.parametrize(("rule", "at"), RULE_CASES)
def test_ranking_matches_select(rng, rule, at):
    params = PlannerParams(selection=rule, force_at=at)
    offsets = LAM * OFFSETS
    pts = np.empty((27, 4, 3))
    for T in random_joints(rng, 300, 3):
        f = Field(tuple(random_balls(rng, 3)), params, None)
        neighbour_points(T, offset_trig(offsets), CONSTS, pts)
        valid = rng.random(27) < 0.8
        Xg, x_now = rng.uniform(-0.5, 0.5, 3), pts[13, 3]
        idx = np.flatnonzero(valid)
        want = idx[select(f, pts[idx, 3], x_now, Xg, rule, params.eq17_step, pts[idx], at)]
        rule_ = Rule(RULES[rule], params.eq17_step, FORCE_DIGITS, FORCE_AT[at])
        got = rank_neighbours(valid, pts, f.arrays, Xg, x_now, rule_)
        assert got.tolist() == want.tolist()


def test_control_points_add_only_their_repulsion():
    """Off the balls' zones the elbow and the links add nothing: the ranking is the end's."""
    params = PlannerParams()
    f = Field((Ball((5.0, 5.0, 5.0), 0.1),), params, None)
    offsets = LAM * OFFSETS
    pts = np.empty((27, 4, 3))
    neighbour_points(np.array([0.1, -0.4, 0.3]), offset_trig(offsets), CONSTS, pts)
    valid = np.ones(27, dtype=bool)
    Xg = np.array([0.3, -0.1, 0.5])
    ranks = {
        at: rank_neighbours(
            valid, pts, f.arrays, Xg, pts[13, 3], Rule(MIN_FORCE, 0.025, FORCE_DIGITS, code)
        ).tolist()
        for at, code in FORCE_AT.items()
    }
    assert ranks["wrist"] == ranks["wrist_elbow"] == ranks["links"]
    near = Field((Ball(tuple(pts[13, 2] + [0.0, 0.0, 0.08]), 0.05),), params, None)
    elbow = rank_neighbours(
        valid, pts, near.arrays, Xg, pts[13, 3], Rule(MIN_FORCE, 0.025, FORCE_DIGITS, AT_ELBOW)
    )
    wrist = rank_neighbours(
        valid, pts, near.arrays, Xg, pts[13, 3], Rule(MIN_FORCE, 0.025, FORCE_DIGITS, AT_WRIST)
    )
    assert elbow.tolist() != wrist.tolist()


def test_compiled_motion_test_gives_the_reference_verdict_and_count(rng):
    bounds = link_sweep_bounds()
    codes = {0: FREE, 1: COLLIDES, 2: UNPROVEN}
    seen = set()
    for qa in random_joints(rng, 1500, 3):
        balls = random_balls(rng, 2)
        world = AnalyticWorld(balls)
        checker = Checker(world)
        qb = qa + rng.uniform(-1, 1, 3) * 10 ** rng.uniform(-3, 0)
        ca, cb = checker.clearances(np.vstack([qa, qb]))
        want = certify(qa, qb, ca, cb, bounds, checker.clearances)
        geo = checker.geometry
        got = compiled_certify(qa, qb, ca, cb, geo.arm, geo.balls, MIN_RESOLUTION, MAX_EVALUATIONS)
        assert (codes[got[0]], got[1]) == want
        seen.add(want[0])
    assert {FREE, COLLIDES} <= seen


def test_workspace_rrt_growth_matches_the_numpy_reference(rng):
    from repro.kernels.jump import grow_tree as compiled_grow_tree
    from repro.planners.rrt import grow_tree_reference, sample_workspace

    for _ in range(50):
        balls = random_balls(rng, int(rng.integers(0, 5)))
        centers, radii = ball_arrays(balls)
        start = rng.uniform(-0.3, 0.3, 3)
        samples = sample_workspace(rng, PUMA560.reach, 60)
        nodes, parents = grow_tree_reference(start, samples, centers, radii + 0.05, 0.05)
        got_nodes, got_parents, k = compiled_grow_tree(start, samples, centers, radii + 0.05, 0.05)
        assert k == len(nodes) and np.array_equal(got_parents[:k], parents)
        assert np.max(np.abs(got_nodes[:k] - nodes)) < 1e-12


def test_bqga_fitness_pieces_match_the_reference(rng):
    from repro.kernels.geometry import segment_hits
    from repro.kernels.jump import bqga_points, force_norms
    from repro.robot.model import within_limits
    from repro.world.collision import segment_hits_ball

    T = random_joints(rng, 1, 3)[0]
    lam = rng.uniform(-0.3, 0.3, (200, 3))
    ok, pts = bqga_points(T, lam, PUMA560.lower[:3], PUMA560.upper[:3], CONSTS, 1e-12)
    assert np.array_equal(ok, within_limits(T + lam))
    assert np.max(np.abs(pts - arm_points(T + lam))) < 1e-13
    f = Field(tuple(random_balls(rng, 3)), PlannerParams(), None)
    Xg = rng.uniform(-0.5, 0.5, 3)
    ends = np.ascontiguousarray(pts[:, 3])
    want = np.sqrt((f.forces(ends, Xg) ** 2).sum(axis=1))
    got = force_norms(ends, Xg, f.arrays)
    assert np.allclose(got, want, rtol=1e-13, atol=0)
    centers, radii = ball_arrays(random_balls(rng, 4))
    for p, q in rng.uniform(-0.6, 0.6, (500, 2, 3)):
        assert segment_hits(p, q, centers, radii) == segment_hits_ball(p, q, centers, radii).any()
    assert segment_hits(centers[0], centers[0], centers, radii)  # a point inside a ball


def test_bqga_generation_steps_are_bit_identical_to_numpy(rng):
    from repro.kernels.jump import bloch_solutions, rotate_and_mutate
    from repro.planners.improved.bqga import bloch_reference, rotate_reference

    lower, upper = np.array([-0.2, -0.1, -0.3]), np.array([0.2, 0.3, 0.1])
    for _ in range(100):
        phi = rng.uniform(0, 2 * np.pi, (10, 3))
        theta = rng.uniform(0, np.pi, (10, 3))
        assert np.array_equal(bloch_solutions(phi, theta, lower, upper),
                              bloch_reference(phi, theta, lower, upper))
        g_phi, g_theta = phi[3].copy(), theta[3].copy()
        flip = rng.random((10, 3)) < 0.1
        got = rotate_and_mutate(phi, theta, g_phi, g_theta, 0.05, flip)
        want = rotate_reference(phi, theta, g_phi, g_theta, 0.05, flip)
        assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1])


def test_arc_point_matches_the_plain_float_reference(rng):
    import math

    from repro.kernels.field import arc_point
    from repro.planners.improved.virtual_target import at_arc_length

    for _ in range(300):
        n = int(rng.integers(1, 40))
        pts = np.cumsum(rng.normal(scale=0.02, size=(n, 3)), axis=0)
        s = float(rng.uniform(0, 0.8))
        lst = pts.tolist()
        length = sum(math.dist(a, b) for a, b in zip(lst, lst[1:], strict=False))
        got_length, got = arc_point(pts, n, s)
        assert abs(got_length - length) < 1e-14
        assert np.max(np.abs(got - at_arc_length(lst, min(s, length)))) < 1e-14
