import json

import numpy as np
import pytest
from numpy.testing import assert_allclose

from repro.planners.motion import motion_steps
from repro.planners.params import PlannerParams
from repro.planners.problem import Problem
from repro.planners.registry import PLANNERS
from repro.robot.model import PUMA560, within_limits
from repro.runs.execute import run_plan
from repro.scenarios.load import load_scenario
from repro.world import AnalyticWorld, bullet_world
from repro.world.obstacles import Ball

LAM = 0.01 * np.pi


def dense_check(world, joints, step=LAM / 10):
    """Every joint-space segment of the path, interpolated every <= step per joint."""
    q = np.asarray(joints)[:, :3]
    assert np.all(within_limits(q))
    for a, b in zip(q, q[1:], strict=False):
        if np.array_equal(a, b):
            continue
        dense = np.vstack([a, motion_steps(a, b, step)])
        assert not world.in_collision(dense).any(), "path crosses an obstacle"


@pytest.fixture(scope="module")
def s51():
    return load_scenario("paper-5.1")


@pytest.fixture(scope="module")
def s52():
    return load_scenario("paper-5.2")


def test_paper_51_improved_seed0_matches_paper(s51):
    r = run_plan(s51, "improved", seed=0, backend="analytic")
    assert r.success and r.extreme_points == []
    assert abs(r.s_sum - 52) <= 0.15 * 52
    assert abs(r.dtheta_sum - 4.1783) <= 0.15 * 4.1783
    assert abs(r.dx_sum - 1.2232) <= 0.15 * 1.2232
    assert r.final_distance <= r.params.goal_tolerance


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_paper_52_improved_succeeds(s52, seed):
    r = run_plan(s52, "improved", seed=seed, backend="analytic")
    assert r.success, r.reason


def test_no_jumpout_means_dtheta_is_a_multiple_of_lambda(s51, s52):
    for s in (s51, s52):
        r = run_plan(s, "improved", seed=0, backend="analytic")
        assert r.extreme_points == []
        assert_allclose(r.dtheta_sum / LAM, round(r.dtheta_sum / LAM), atol=1e-9)
        # and each step moves every arm joint by 0 or +-lambda
        steps = np.abs(np.diff(r.joints[:, :3], axis=0)) / LAM
        assert_allclose(steps, np.round(steps), atol=1e-9)


def test_jumpouts_happen_and_the_path_stays_valid(s51):
    r = run_plan(s51, "improved", seed=0, backend="analytic", overrides={"b": 2.0})
    assert r.extreme_points, "b = 2 traps the arm near the goal"
    assert any("influence zone" in w for w in r.warnings)
    dense_check(AnalyticWorld(s51.balls), r.joints)
    steps = np.abs(np.diff(r.joints[:, :3], axis=0)) / LAM
    assert not np.allclose(steps, np.round(steps))  # BQGA moves are not multiples of lambda


@pytest.mark.parametrize("planner", ["improved", "baseline"])
def test_paper_paths_are_valid_on_the_other_backend(s51, s52, planner):
    for s in (s51, s52):
        for seed in (0, 1):
            r = run_plan(s, planner, seed=seed, backend="analytic")
            with bullet_world(s.balls) as bw:
                dense_check(bw, r.joints)
            dense_check(AnalyticWorld(s.balls), r.joints)


def random_scenario(rng):
    world0 = AnalyticWorld([])
    while True:
        q_goal = rng.uniform(PUMA560.lower[:3], PUMA560.upper[:3])
        goal = world0.link_points(q_goal)[3]
        if np.linalg.norm(goal - world0.link_points(np.zeros(3))[3]) > 0.5:
            break
    start_x = world0.link_points(np.zeros(3))[3]
    balls = []
    for _ in range(rng.integers(1, 4)):
        for _ in range(100):
            c = start_x + rng.uniform(0.2, 0.8) * (goal - start_x) + rng.normal(0, 0.1, 3)
            b = Ball(tuple(c), float(rng.uniform(0.06, 0.15)))
            w = AnalyticWorld([*balls, b])
            far_goal = np.linalg.norm(goal - b.c) > 2.2 * b.radius + 0.05
            if (
                not w.in_collision(np.zeros(3))
                and far_goal
                and np.linalg.norm(b.c) > b.radius + 0.2
            ):
                balls.append(b)
                break
    return balls, goal


@pytest.mark.parametrize("planner", ["improved", "baseline"])
def test_random_scenarios_give_valid_paths(planner):
    rng = np.random.default_rng(7)
    params = PlannerParams(max_steps=150, max_jumpouts=5)
    for seed in range(6):
        balls, goal = random_scenario(rng)
        world = AnalyticWorld(balls)
        r = PLANNERS[planner].solve(world, Problem(tuple(goal)), params, seed)
        assert r.reason
        dense_check(world, r.joints)


def test_same_seed_same_result(s52):
    a = run_plan(s52, "improved", seed=3, backend="analytic").to_json()
    b = run_plan(s52, "improved", seed=3, backend="analytic").to_json()
    a.pop("timing"), b.pop("timing")
    assert json.dumps(a) == json.dumps(b)


@pytest.mark.parametrize("planner", ["improved", "baseline"])
def test_bullet_and_analytic_give_the_same_path(s51, planner):
    a = run_plan(s51, planner, seed=0, backend="analytic").to_json()
    b = run_plan(s51, planner, seed=0, backend="bullet").to_json()
    assert a.pop("checked_by") == "configurations: analytic; motions: analytic (exact)"
    assert b.pop("checked_by") == "configurations: bullet; motions: analytic (exact)"
    for d in (a, b):
        d.pop("timing"), d.pop("backend")
    assert json.dumps(a) == json.dumps(b)


def test_budgets_end_a_plan(s52):
    r = run_plan(s52, "improved", backend="analytic", overrides={"max_steps": 5})
    assert not r.success and "step budget" in r.reason and r.s_sum == 5
    r = run_plan(
        s52, "baseline", backend="analytic", overrides={"max_jumpouts": 0, "max_steps": 400}
    )
    assert r.success or "budget" in r.reason


def test_cli_plan_writes_json_and_exit_codes(tmp_path, capsys):
    from repro.cli import main

    out = tmp_path / "r.json"
    code = main(["plan", "paper-5.1", "--backend", "analytic", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 0 and "reached the goal" in err and len(err.strip().splitlines()) == 1
    data = json.loads(out.read_text())
    for key in (
        "success",
        "reason",
        "planner",
        "seed",
        "backend",
        "joints",
        "end_points",
        "s_sum",
        "dtheta_sum",
        "dx_sum",
        "extreme_points",
        "link_radius",
        "goal_tolerance",
        "params",
        "timing",
    ):
        assert key in data
    assert data["joints"][0] == [0.0] * 6 and data["params"]["k_att"] == 10.0
    out2 = tmp_path / "f.json"
    code = main(
        ["plan", "paper-5.2", "--backend", "analytic", "--set", "max_steps=3", "--out", str(out2)]
    )
    assert code == 1 and json.loads(out2.read_text())["success"] is False
    assert main(["plan", "paper-5.1", "--set", "selection=best"]) == 2
    assert main(["plan", "paper-5.1", "--set", "max_steps=many"]) == 2
    assert "selection" in capsys.readouterr().err


def test_eq17_selection_reproduces_table4_first_rows(s52):
    r = run_plan(s52, "improved", seed=0, backend="analytic", overrides={"selection": "eq17"})
    moves = np.round(np.diff(r.joints[:4, :3], axis=0) / LAM)
    assert_allclose(moves, [[0, -1, 1]] * 3)
    want = [(0.4519, 0.1491, -0.4195), (0.4513, 0.1491, -0.4060), (0.4502, 0.1491, -0.3924)]
    assert_allclose(np.round(r.end_points[1:4], 4), want)


OMPL_NAMES = [name for name, spec in PLANNERS.items() if spec.extra == "ompl"]


@pytest.mark.parametrize("name", OMPL_NAMES)
def test_ompl_paths_are_valid_and_counted(name, s52):
    pytest.importorskip("ompl")
    world = AnalyticWorld(s52.balls)
    params = PlannerParams(ompl_iterations=3000)
    r = PLANNERS[name].solve(world, s52.problem, params, 0)
    assert r.success, r.reason
    assert r.final_distance < 1e-9  # closed-form goal configurations
    dense_check(world, r.joints, step=1e-3)
    assert r.checks > 0 and r.motion_checks > 0
    assert set(r.timing) == {"plan_s", "ik_s", "solve_s"}
    assert (
        r.dense_dx_sum
        >= np.sum(np.linalg.norm(np.diff(r.end_points, axis=0), axis=1)) - 1e-9
    )




@pytest.mark.parametrize(
    "spec,planner",
    [
        ("paper-5.1", "improved"),
        ("paper-5.2", "improved"),
        ("paper-5.2", "baseline"),
        ("scenarios/head-on/table7/s2.toml", "improved"),
        ("scenarios/table6/s3.toml", "baseline"),
        ("paper-5.2", "rrtconnect"),
        ("paper-5.1", "lattice-astar"),
    ],
)
def test_min_clearance_agrees_with_a_dense_recheck(spec, planner):
    """Every result's min_clearance is within 1 mm of the smallest clearance along its
    executed path re-checked every 1e-4 rad by the world's numpy clearance (and never
    below it: a sampled minimum can only overstate the true one, by at most 1.1 mm)."""
    if planner == "rrtconnect":
        pytest.importorskip("ompl")
    sc = load_scenario(spec)
    r = run_plan(sc, planner, 0, "analytic")
    world = AnalyticWorld(sc.balls, r.params.link_radius)
    q = np.asarray(r.joints)[:, :3]
    dense = [world.clearance(q[:1]).min()]
    for a, b in zip(q, q[1:], strict=False):
        dense.append(world.clearance(motion_steps(a, b, 1e-4)).min())
    true = float(min(dense))
    assert -1e-12 <= r.min_clearance - true <= 1e-3, (r.min_clearance, true)
    assert r.to_json()["min_clearance"] == r.min_clearance


def test_min_clearance_without_balls_is_none():
    sc = load_scenario("paper-5.1")
    world = AnalyticWorld((), 0.05)
    r = PLANNERS["improved"].solve(world, sc.problem, PlannerParams(), 0)
    assert r.min_clearance is None and json.loads(json.dumps(r.to_json()))["min_clearance"] is None
