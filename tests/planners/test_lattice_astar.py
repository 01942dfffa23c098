"""The optimal path on the lambda-lattice of Sec. 4.3 (A*): optimality against Dijkstra, the
heuristics' admissibility and consistency, proofs of no path, and the returned path."""

from __future__ import annotations

import dataclasses
import heapq

import numpy as np
import pytest
from conftest import shell

from repro.kernels import astar as K
from repro.kernels import checks as C
from repro.kernels import lattice as L
from repro.kernels.geometry import arm_points_one
from repro.planners import lattice_astar
from repro.planners.improved import plan_improved
from repro.planners.lattice_astar import (
    make_lattice,
    plan_lattice_astar,
    search_lattice,
)
from repro.planners.motion import COLLIDES, FREE, UNPROVEN, Checker
from repro.planners.params import PlannerParams
from repro.planners.problem import Problem
from repro.robot.kinematics import link_sweep_bounds, wrist_centre
from repro.robot.model import PUMA560
from repro.scenarios.load import load_scenario
from repro.world import AnalyticWorld
from repro.world.obstacles import Ball

COARSE = 0.2  # rad: a box of 28 x 24 x 24 nodes
TOL = 0.1  # m, large enough for goal nodes on the coarse lattice
GOAL = np.array([0.35, -0.25, 0.40])  # Sec. 5.1's X_g0
BALL = Ball((0.40, -0.30, -0.15), 0.25)  # Sec. 5.1's obstacle
COSTS = ("dtheta", "steps", "dx")
UNIT = {"dtheta": COARSE, "steps": 1.0, "dx": 1.0}


def coarse(balls=()):
    world = AnalyticWorld(balls, 0.05)
    return world, make_lattice(np.zeros(3), COARSE)


@pytest.mark.parametrize("balls", [(), (BALL,)], ids=["free", "ball"])
@pytest.mark.parametrize("cost", COSTS)
def test_astar_finds_dijkstras_optimum(cost, balls):
    world, lat = coarse(balls)
    a = search_lattice(Checker(world), lat, GOAL, TOL, cost)
    d = search_lattice(Checker(world), lat, GOAL, TOL, cost, informed=False)
    assert a.status == d.status == "optimal path on the lattice"
    assert a.optimal_cost == pytest.approx(d.optimal_cost, rel=1e-12, abs=1e-12)
    assert a.counts["expanded"] <= d.counts["expanded"]


@pytest.mark.parametrize("cost", COSTS)
def test_heuristic_never_exceeds_the_cost_to_go(cost):
    world, lat = coarse((BALL,))
    a = search_lattice(Checker(world), lat, GOAL, TOL, cost, keep=True)
    settled = np.flatnonzero(a.arrays["flags"] & L.CLOSED)
    rng = np.random.default_rng(5)
    for n in rng.choice(settled, size=min(12, len(settled)), replace=False):
        togo = search_lattice(Checker(world), lat, GOAL, TOL, cost, start=int(n), informed=False)
        assert togo.status == "optimal path on the lattice"
        assert a.arrays["h"][n] * UNIT[cost] <= togo.optimal_cost + 1e-12


@pytest.mark.parametrize("cost", COSTS)
def test_heuristic_is_consistent_and_dominates_the_workspace_bound(cost):
    world, lat = coarse()
    a = search_lattice(Checker(world), lat, GOAL, TOL, cost, keep=True, max_expansions=0)
    h = a.arrays["h"].reshape(tuple(lat.shape))
    x = wrist_centre(lat.config(np.arange(lat.size)), PUMA560).reshape(tuple(lat.shape) + (3,))
    s = tuple(lat.shape)
    for d in L.MOVES:
        src = tuple(slice(max(0, -c), s[i] - max(0, c)) for i, c in enumerate(d))
        dst = tuple(slice(max(0, c), s[i] - max(0, -c)) for i, c in enumerate(d))
        step = {"dtheta": np.abs(d).sum(), "steps": 1.0}.get(cost)
        if step is None:
            step = np.linalg.norm(x[src] - x[dst], axis=-1)
        assert np.all(h[src] <= step + h[dst] + 1e-12)
    assert np.all(h[(a.arrays["flags"].reshape(s) & L.GOAL) > 0] == 0.0)
    R = link_sweep_bounds(PUMA560)[2]  # the wrist centre's distances from the joint axes
    gap = np.maximum(np.linalg.norm(x - GOAL, axis=-1) - TOL, 0.0)
    if cost == "dtheta":
        assert np.all(h * COARSE >= gap / R.max() - 1e-12)
    elif cost == "steps":
        assert np.all(h >= gap / (COARSE * R.sum()) - 1e-12)


def test_the_workspace_bound_holds_along_moves():
    """|x(a) - x(b)| <= sum_i R_i |a_i - b_i| for straight joint motions (the wrist-centre
    rows of the sweep bounds), on random pairs and their midpoints."""
    rng = np.random.default_rng(3)
    R = link_sweep_bounds(PUMA560)[2]
    a = rng.uniform(PUMA560.lower[:3], PUMA560.upper[:3], (2000, 3))
    b = a + rng.uniform(-0.05, 0.05, a.shape)
    for lo, hi in ((a, b), (a, 0.5 * (a + b))):
        moved = np.linalg.norm(wrist_centre(lo) - wrist_centre(hi), axis=1)
        assert np.all(moved <= np.abs(lo - hi) @ R + 1e-15)


def test_the_distance_transforms_equal_the_brute_force_minimum():
    _, lat = coarse()
    flags, dist = np.zeros(lat.size, np.uint8), np.empty(lat.size)
    consts = np.array([0.4318, 0.02032, 0.14909, 0.43307])  # Table 1's a2, a3, d2, d4
    L.goal_nodes(lat.kernel(), consts, GOAL, TOL, flags, dist)
    idx = np.stack(np.unravel_index(np.arange(lat.size), tuple(lat.shape)), -1)
    goals = idx[(flags & L.GOAL) > 0]
    assert 0 < len(goals) < lat.size
    gap = np.abs(idx[:, None, :] - goals[None, :, :])
    out = np.empty(lat.size)
    L.l1_distance(flags, lat.shape, out)
    assert np.array_equal(out, gap.sum(axis=2).min(axis=1))
    L.linf_distance(flags, lat.shape, out)
    assert np.array_equal(out, gap.max(axis=2).min(axis=1))
    x = wrist_centre(lat.config(np.arange(lat.size)), PUMA560)
    assert np.allclose(dist, np.linalg.norm(x - GOAL, axis=1), rtol=0, atol=1e-12)


@pytest.mark.parametrize("shape", [(5, 5, 5), (3, 4, 2), (7, 1, 3), (1, 1, 1), (9, 8, 7)])
def test_the_distance_transforms_on_odd_and_flat_boxes(shape):
    rng = np.random.default_rng(sum(shape))
    n = int(np.prod(shape))
    idx = np.stack(np.unravel_index(np.arange(n), shape), -1)
    for _ in range(5):
        flags = np.zeros(n, np.uint8)
        flags[rng.choice(n, rng.integers(1, 4))] = L.GOAL
        gap = np.abs(idx[:, None, :] - idx[flags > 0][None, :, :])
        out = np.empty(n)
        L.l1_distance(flags, np.array(shape), out)
        assert np.array_equal(out, gap.sum(axis=2).min(axis=1))
        L.linf_distance(flags, np.array(shape), out)
        assert np.array_equal(out, gap.max(axis=2).min(axis=1))


def test_a_walled_off_goal_has_no_path_on_the_lattice():
    params = dataclasses.replace(PlannerParams(), step=COARSE, goal_tolerance=TOL)
    problem = Problem(tuple(GOAL), name="walled")
    world = AnalyticWorld(shell(GOAL, 0.2), params.link_radius)
    r = plan_lattice_astar(world, problem, params, 0)
    assert not r.success and r.reason == "no path on the lattice"
    assert r.details.status == "no path on the lattice"
    assert r.details.goal_nodes > 0 and r.details.expanded > 100
    assert r.joints.shape == (1, 6)
    d = search_lattice(Checker(world), make_lattice(np.zeros(3), COARSE), GOAL, TOL, informed=False)
    assert d.status == "no path on the lattice" and d.counts["expanded"] == r.details.expanded
    free = plan_lattice_astar(AnalyticWorld((), params.link_radius), problem, params, 0)
    assert free.success


def test_a_goal_off_the_lattice_is_no_path_without_a_search():
    world, lat = coarse()
    s = search_lattice(Checker(world), lat, GOAL, 1e-6)
    assert s.status == "no path on the lattice" and s.goal_nodes == 0
    assert s.counts["expanded"] == 0 and len(s.joints) == 1


def test_budget_and_start_in_collision():
    world, lat = coarse((BALL,))
    assert search_lattice(Checker(world), lat, GOAL, TOL, max_expansions=3).status == (
        "expansion budget spent"
    )
    inside = AnalyticWorld((Ball((0.0, 0.1, 0.0), 0.1),), 0.05)
    assert search_lattice(Checker(inside), lat, GOAL, TOL).status == "start in collision"


@pytest.fixture(scope="module")
def paper51():
    sc = load_scenario("paper-5.1")
    params = sc.params()
    return sc, params, AnalyticWorld(sc.balls, params.link_radius)


@pytest.mark.parametrize("cost", COSTS)
def test_the_path_is_lattice_moves_free_and_ends_at_the_goal(paper51, cost):
    sc, params, world = paper51
    r = plan_lattice_astar(world, sc.problem, params, 0, cost=cost)
    assert r.success and r.details.status == "optimal path on the lattice"
    q = r.joints[:, :3]
    assert np.all(r.joints[:, 3:] == 0.0) and np.all(q[0] == np.asarray(sc.problem.start)[:3])
    d = np.diff(q, axis=0) / params.step
    assert np.all(np.abs(d - np.round(d)) < 1e-9) and np.all(np.abs(np.round(d)) <= 1)
    assert np.all(np.abs(np.round(d)).sum(axis=1) >= 1)
    assert np.all((q >= PUMA560.lower[:3]) & (q <= PUMA560.upper[:3]))
    checker = Checker(world)
    for qa, qb in zip(q[:-1], q[1:], strict=True):
        assert checker.free(qa, qb)
        n = int(np.ceil(np.abs(qb - qa).max() / 1e-3))
        dense = qa + np.linspace(0.0, 1.0, n + 1)[:, None] * (qb - qa)
        assert not world.in_collision(dense).any()
    assert r.final_distance <= params.goal_tolerance
    metric = {"dtheta": r.dtheta_sum, "steps": r.s_sum, "dx": r.dx_sum}[cost]
    assert r.details.optimal_cost == pytest.approx(metric, rel=1e-9)
    assert r.checks > 0 and r.motion_checks >= r.s_sum


def test_the_optimum_is_no_worse_than_the_improved_planner(paper51):
    sc, params, world = paper51
    improved = plan_improved(world, sc.problem, params, 0)
    assert improved.success
    best = plan_lattice_astar(world, sc.problem, params, 0)
    assert best.dtheta_sum <= improved.dtheta_sum + 1e-9


def _reference_dijkstra(world, lat, cost):
    """Dijkstra in plain Python over the coarse lattice, on the planners' own Checker (its
    configuration verdict and exact motion test), independent of the compiled search."""
    checker = Checker(world)
    moves = [tuple(int(c) - 1 for c in d) for d in np.ndindex(3, 3, 3) if d != (1, 1, 1)]
    shape = tuple(int(n) for n in lat.shape)
    start = tuple(int(-k) for k in lat.kmin)
    best = {start: 0.0}
    heap = [(0.0, start)]
    done = set()
    nodes = {}  # a node's joints, wrist centre and verdict, computed once per node

    def node(i):
        if i not in nodes:
            q = lat.origin + lat.step * (lat.kmin + np.array(i))
            nodes[i] = q, wrist_centre(q), checker.colliding(q)
        return nodes[i]

    while heap:
        g, i = heapq.heappop(heap)
        if i in done:
            continue
        done.add(i)
        q, x, _ = node(i)
        if np.linalg.norm(x - GOAL) <= TOL:
            return g
        for d in moves:
            j = (i[0] + d[0], i[1] + d[1], i[2] + d[2])
            if not all(0 <= j[a] < shape[a] for a in range(3)) or j in done:
                continue
            qj, xj, hit = node(j)
            if cost == "dx":
                step = float(np.linalg.norm(xj - x))
            else:
                step = lat.step * sum(map(abs, d)) if cost == "dtheta" else 1.0
            # the motion is tested only when the move would improve j: the same optimum
            if not hit and g + step < best.get(j, np.inf) and checker.free(q, qj):
                best[j] = g + step
                heapq.heappush(heap, (g + step, j))
    return None


@pytest.mark.slow
@pytest.mark.parametrize("cost", COSTS)
def test_astar_equals_an_independent_dijkstra(cost):
    world, lat = coarse((BALL,))
    a = search_lattice(Checker(world), lat, GOAL, TOL, cost)
    assert a.optimal_cost == pytest.approx(_reference_dijkstra(world, lat, cost), abs=1e-9)


def test_the_searchs_verdicts_and_counts_are_the_checkers_on_the_same_queries(rng):
    """The compiled search asks what the checker's Python methods ask, through the same
    kernels: for lattice moves u -> v, its node verdict, its two end clearances and its
    motion test give the checker's verdicts and add to a counts array exactly what the
    checker adds for the same queries (a motion asked of a checker that remembers no
    clearance)."""
    world, lat = coarse((BALL, Ball((0.2, 0.4, 0.3), 0.2)))
    checker, counts = Checker(world), C.new_counts()
    geo = checker.geometry
    nodes = rng.integers(0, lat.size, 400)
    moves = L.MOVES[rng.integers(0, 26, 400)]
    seen = set()
    for n, d in zip(nodes, moves, strict=True):
        qu = lat.config([n])[0]
        qv = qu + lat.step * d
        pu, pv = np.empty((4, 3)), np.empty((4, 3))
        arm_points_one(qu, geo.arm.consts, pu)
        arm_points_one(qv, geo.arm.consts, pv)
        flags = np.zeros(1, dtype=np.uint8)
        free = K.node_free(0, pv, geo, flags, counts)
        assert free == (not checker.colliding(qv))
        if not free:
            continue
        cu, cv = np.empty((3, 2)), np.empty((3, 2))
        C.clearances(pu, geo.balls, cu, counts)
        C.clearances(pv, geo.balls, cv, counts)
        code = C.motion(qu, qv, cu, cv, geo, counts)
        checker.forget()
        verdict = checker.motion(qu, qv)
        assert {0: FREE, 1: COLLIDES, 2: UNPROVEN}[code] == verdict
        seen.add(verdict)
        assert counts.tolist() == checker.counts.tolist()
    assert {FREE, COLLIDES} <= seen and counts[C.CHECKS] > 3 * counts[C.MOTIONS] > 0


def test_a_plans_checks_are_its_checkers_counts(paper51, monkeypatch):
    """plan_lattice_astar reports what the search added to its checker's counts, and the
    search adds them to the checker it is given (improved-complete's fallback)."""
    sc, params, world = paper51
    made = []
    real = lattice_astar.Checker

    def spy(*a, **k):
        made.append(real(*a, **k))
        return made[-1]

    monkeypatch.setattr(lattice_astar, "Checker", spy)
    r = plan_lattice_astar(world, sc.problem, params, 0)
    (checker,) = made
    assert (r.checks, r.motion_checks, r.motion_unproven) == (
        checker.checks, checker.motion_checks, checker.unproven
    )
    assert r.checks > r.details.expanded and r.motion_checks > 0


def _same_search(a, b):
    assert (a.status, a.goal_nodes, a.counts) == (b.status, b.goal_nodes, b.counts)
    np.testing.assert_array_equal(a.nodes, b.nodes)
    assert a.optimal_cost == b.optimal_cost or (
        np.isnan(a.optimal_cost) and np.isnan(b.optimal_cost)
    )
    for name in ("flags", "g", "h"):
        np.testing.assert_array_equal(a.arrays[name], b.arrays[name])


@pytest.mark.slow
@pytest.mark.parametrize("cost", COSTS)
def test_a_search_in_chunks_is_the_search_in_one(cost):
    """The compiled search returns to Python every ``chunk`` expansions (a signal stops it
    there); its path, counts and arrays are those of one uninterrupted call."""
    walled = AnalyticWorld(shell(GOAL, 0.2), 0.05)
    queries = [(coarse((BALL,))[0], {}), (walled, {}), (coarse((BALL,))[0], {"max_expansions": 50})]
    lat = make_lattice(np.zeros(3), COARSE)
    for world, kw in queries:
        one = search_lattice(Checker(world), lat, GOAL, TOL, cost, keep=True, chunk=10**9, **kw)
        assert one.counts["expanded"] > 7
        for chunk in (1, 7):
            _same_search(
                search_lattice(Checker(world), lat, GOAL, TOL, cost, keep=True, chunk=chunk, **kw),
                one,
            )


def test_no_path_with_unproven_motions_is_not_called_a_proof():
    """A start 1e-13 m from a ball passes the check, but no motion from it is provably free:
    the search finds nothing and says it proved nothing."""
    params = dataclasses.replace(PlannerParams(), step=COARSE, goal_tolerance=TOL)
    start = np.zeros(6)
    probe = AnalyticWorld((Ball((0.3, 0.3, 0.3), 0.05),), params.link_radius)
    gap = float(np.min(probe.clearance(start)))
    world = AnalyticWorld((Ball((0.3, 0.3, 0.3), 0.05 + gap - 1e-13),), params.link_radius)
    assert not world.colliding(start)
    r = plan_lattice_astar(world, Problem(tuple(GOAL), name="grazing"), params, 0)
    assert not r.success and r.motion_unproven > 0
    assert r.reason == (
        f"no path found on the lattice, but {r.motion_unproven} motions were not provably "
        "free, so the search proves nothing"
    )
