"""The improved planner's mechanisms (Sec. 4.2-4.3): its budgets and failure reasons, the
BQGA, the workspace RRT and the dynamic virtual target."""

import numpy as np
from numpy.testing import assert_allclose

from repro.planners.field import Field
from repro.planners.improved.bqga import bqga_minimise
from repro.planners.improved.virtual_target import point_path, virtual_target
from repro.planners.params import PlannerParams
from repro.planners.problem import Problem
from repro.planners.registry import PLANNERS
from repro.planners.rrt import grow_tree
from repro.world import AnalyticWorld
from repro.world.collision import segment_hits_ball
from repro.world.obstacles import Ball


def test_no_valid_candidate_is_reported():
    class Walled(AnalyticWorld):
        def in_collision(self, q, points=None):
            return np.ones(len(np.atleast_2d(q)), dtype=bool)

    r = PLANNERS["improved"].solve(Walled([]), Problem((0.3, -0.15, 0.72)), PlannerParams(), 0)
    assert not r.success and r.reason == "no valid candidate at step 1" and r.s_sum == 0


def test_trapped_arm_spends_its_jumpout_budget():
    class Caged(AnalyticWorld):  # only the start configuration is free
        def in_collision(self, q, points=None):
            return np.any(np.abs(np.atleast_2d(q)[:, :3]) > 1e-12, axis=1)

    r = PLANNERS["improved"].solve(
        Caged([]), Problem((0.3, -0.15, 0.72)), PlannerParams(max_jumpouts=3), 0
    )
    assert not r.success and "jump-out budget of 3" in r.reason and len(r.extreme_points) == 3


def test_bqga_finds_the_minimum_and_is_seeded():
    def f(x):
        return np.sum((x - 0.3) ** 2, axis=1)

    lo, hi = -np.ones(3), np.ones(3)
    a = bqga_minimise(f, lo, hi, 10, 30, 0.05 * np.pi, 0.1, np.random.default_rng(1))
    b = bqga_minimise(f, lo, hi, 10, 30, 0.05 * np.pi, 0.1, np.random.default_rng(1))
    assert_allclose(a.solutions, b.solutions)
    assert f(a.best[None])[0] < 0.05
    assert np.all(np.diff(a.fitness) >= 0) and np.all((a.solutions >= lo) & (a.solutions <= hi))


def test_rrt_edges_miss_inflated_balls():
    c = np.array([[0.5, 0.0, 0.0]])
    r = np.array([0.2])
    tree = grow_tree(
        np.array([0.45, 0.3, -0.4]),
        np.array([0.3, -0.2, 0.5]),
        c,
        r,
        0.88,
        0.05,
        200,
        np.random.default_rng(0),
    )
    for k in range(1, len(tree.nodes)):
        assert not segment_hits_ball(tree.nodes[tree.parents[k]], tree.nodes[k], c, r).any()
    assert len(tree.nodes) > 50 and np.linalg.norm(tree.path()[0] - [0.45, 0.3, -0.4]) == 0


def test_virtual_target_is_goal_when_near_else_on_the_path():
    p = PlannerParams()
    field_ = Field((Ball((0.4, -0.3, -0.15), 0.25),), p, None)
    rng = np.random.default_rng(0)
    goal = np.array([0.35, -0.25, 0.40])
    near = goal + [0.05, 0, 0]
    assert_allclose(virtual_target(near, goal, field_, p, rng), goal)
    x = np.array([0.45212, 0.14909, -0.43307])
    pts, reached = point_path(x, goal, field_, p.vt_point_step, 10.0, 1000)
    assert reached
    xgg = virtual_target(x, goal, field_, p, rng)
    d = np.linalg.norm(np.array(pts) - xgg, axis=1)
    assert d.min() < p.vt_point_step  # on the path
    assert p.vt_range_min - 1e-9 <= np.linalg.norm(xgg - x) <= p.vt_range_max + 1e-9
