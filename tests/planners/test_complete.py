"""improved-complete: the improved planner unchanged while it escapes, a complete fallback
where its jump-out does not."""

from __future__ import annotations

import functools

import numpy as np
import pytest
from conftest import shell

import repro.planners.complete as complete
from repro.planners.details import Details
from repro.planners.improved import TRAPPED as WALK_TRAPPED
from repro.planners.improved.invisible import invisible_ball
from repro.planners.lattice_walk import plan_on_chain
from repro.planners.motion import motion_steps
from repro.planners.params import PlannerParams
from repro.planners.problem import ArmSettings, Problem
from repro.planners.registry import PLANNERS
from repro.runs.execute import run_plan
from repro.runs.posed import posed
from repro.scenarios.generator import generate
from repro.scenarios.load import load_scenario
from repro.studies.mbm import MBM_ROOT
from repro.world import AnalyticWorld

OWN = {"fallback", "dense_dx_sum"}
"""The fields only improved-complete fills."""
TRAPPED = [("table5/s4", 0), ("table5/s4", 1), ("table7/s2", 0), ("table7/s3", 0),
           ("table7/s5", 0), ("table7/s5", 1)]
"""Head-on table scenarios and seeds where the improved planner spends its jump-outs."""
GENERATED = [(7, 0), (36, 0), (80, 1)]
"""Generated head-on scenarios (stream 2024, scenario i of 100) where it does too."""


def table(name: str):
    return load_scenario(f"scenarios/head-on/{name}.toml")


def generated(i: int):
    ss = np.random.SeedSequence(2024).spawn(100)[i]
    return generate(1 + i % 5, np.random.default_rng(ss), f"gen-{i}", "head-on")[0]


def json_of(result) -> dict:
    out = result.to_json()
    out.pop("timing")
    out.pop("planner")
    return {k: v for k, v in out.items() if k not in OWN}


def assert_executed_path_free(scenario, result, step: float = 1e-3) -> None:
    """Every move of the executed path, sampled every ``step`` rad, out of collision by the
    world's own check, and the end within the goal tolerance."""
    world = AnalyticWorld(scenario.balls, result.params.link_radius)
    q = np.asarray(result.joints)[:, :3]
    assert not world.in_collision(q[:1]).any()
    for a, b in zip(q, q[1:], strict=False):
        if np.any(a != b):
            assert not np.any(world.in_collision(motion_steps(a, b, step))), (a, b)
    assert result.final_distance <= result.params.goal_tolerance


def check_solved(scenario, seed: int, fallback: str) -> None:
    before = run_plan(scenario, "improved", seed, "analytic")
    assert not before.success
    r = run_plan(scenario, "improved-complete", seed, "analytic")
    assert r.success and r.reason == "reached the goal"
    assert r.fallback.started and r.fallback.planner == fallback
    assert set(r.fallback.started) <= set(r.fallback.moves)
    assert r.dense_dx_sum >= r.dx_sum - 1e-12
    first = r.fallback.started[0]  # the same plan up to the first fallback's move
    assert np.array_equal(r.joints[:first], before.joints[:first])
    same = [s for s in before.extreme_points if s <= first]
    assert r.extreme_points[: len(same)] == same
    assert_executed_path_free(scenario, r)


def test_registered_without_an_extra():
    assert PLANNERS["improved-complete"].extra is None
    assert PLANNERS["lattice-astar"].extra is None


def test_the_former_trap_s2_needs_no_fallback():
    """``head-on/table5/s2`` froze the improved planner only under the old sampled motion
    test; with the exact one the improved planner solves it, so improved-complete must
    solve it without a fallback, as the improved planner does."""
    sc = table("table5/s2")
    for seed in range(3):
        before = run_plan(sc, "improved", seed, "analytic")
        r = run_plan(sc, "improved-complete", seed, "analytic")
        assert before.success and r.success and r.fallback.started == ()
        assert json_of(before) == json_of(r)
        assert_executed_path_free(sc, r)


def test_a_goal_with_no_way_to_it_costs_one_exhaustive_search(monkeypatch):
    """Without OMPL, a walled-off goal: the lattice A* proves no path once, and no further
    query is made at later extreme points (each would search the lattice again)."""
    monkeypatch.setattr(complete, "ompl_installed", lambda: False)
    calls = []
    real = complete.lattice_path

    def spy(checker, T, st):
        calls.append(T.copy())
        return real(checker, T, st)

    monkeypatch.setattr(complete, "lattice_path", spy)
    goal = (0.35, -0.25, 0.40)
    params = PlannerParams().replace(step=0.2, goal_tolerance=0.1, complete_escapes=1)
    world = AnalyticWorld(shell(goal, 0.2), params.link_radius)
    r = complete.plan_improved_complete(world, Problem(goal, name="walled"), params, 0)
    assert not r.success and "the fallback found no path" in r.reason
    assert len(calls) == 1 and len(r.fallback.failed) == 1


@pytest.mark.parametrize("name,seed", TRAPPED)
def test_solves_the_trapped_table_scenarios(name, seed):
    check_solved(table(name), seed, "rrtconnect")


@pytest.mark.parametrize("i,seed", GENERATED)
def test_solves_the_trapped_generated_scenarios(i, seed):
    check_solved(generated(i), seed, "rrtconnect")


@pytest.mark.parametrize("name,seed", [("table7/s2", 0), ("table7/s3", 0), ("table7/s5", 1)])
def test_the_lattice_astar_fallback_without_ompl(monkeypatch, name, seed):
    monkeypatch.setattr(complete, "ompl_installed", lambda: False)
    check_solved(table(name), seed, "lattice-astar")


@pytest.mark.parametrize("name", ["paper-5.1", "paper-5.2", "table5/s1", "table6/s3"])
def test_identical_to_improved_without_a_fallback(name):
    sc = load_scenario(name) if name.startswith("paper") else table(name)
    a = run_plan(sc, "improved", 0, "analytic")
    b = run_plan(sc, "improved-complete", 0, "analytic")
    assert b.planner == "improved-complete"
    assert b.fallback.started == () and b.fallback.failed == ()
    assert json_of(a) == json_of(b)


def test_the_same_seed_gives_the_same_plan():
    sc = table("table7/s5")
    a, b = (run_plan(sc, "improved-complete", 1, "analytic").to_json() for _ in range(2))
    a.pop("timing")
    b.pop("timing")
    assert a["fallback"]["started"] and a == b


def test_every_fallback_move_is_counted_by_the_planners_checker(monkeypatch):
    """The fallback's checks are the plan's: every shortcut asks the planner's own checker,
    whose counts are the result's."""
    sc = table("table7/s2")
    calls = []
    real = complete.reduce_vertices

    def spy(checker, path):
        calls.append(checker)
        return real(checker, path)

    monkeypatch.setattr(complete, "reduce_vertices", spy)
    r = run_plan(sc, "improved-complete", 0, "analytic")
    assert r.success and len(calls) == len(r.fallback.started)
    assert all(c is calls[0] for c in calls)
    assert r.checks == calls[0].checks and r.motion_checks == calls[0].motion_checks


def test_shortcut_keeps_only_provably_free_motions():
    sc = load_scenario("paper-5.1")
    r = run_plan(sc, "improved", 0, "analytic")
    world = AnalyticWorld(sc.balls, r.params.link_radius)
    path = np.asarray(r.joints)[:, :3]
    out = complete.reduce_vertices(complete.Checker(world), path)
    assert out is not None and 2 <= len(out) < len(path)
    assert np.array_equal(out[0], path[0]) and np.array_equal(out[-1], path[-1])
    fresh = complete.Checker(world)
    assert all(fresh.free(a, b) for a, b in zip(out, out[1:], strict=False))
    rng = np.random.default_rng(0)
    qs = rng.uniform(-2.0, 2.0, (2000, 3))
    hit = qs[np.asarray(world.in_collision(qs), dtype=bool)][0]
    assert complete.reduce_vertices(complete.Checker(world), np.stack([path[0], hit])) is None


@pytest.mark.parametrize("has_goal", [True, False])
def test_another_arm_hands_over_at_a_trap_only_with_a_goal_to_go_to(has_goal):
    """On the UR5, with ``complete_escapes`` = 1, step 34's extreme point is a trap: the walk
    ends there when the fallback has a goal configuration; when it has none (a goal point
    without an IK solution), the jump-outs go on until their budget is spent, as on the
    PUMA560 when a query finds no path."""
    spec = MBM_ROOT / "ur5" / "box" / "box-0001.toml"
    p = posed(spec.read_text(encoding="utf-8"), str(spec), "")
    params = PlannerParams().replace(max_jumpouts=3, complete_escapes=1)
    hand = complete.HandOver(p.problem, ArmSettings(), 0)
    goal = np.asarray(p.problem.goal, dtype=float) if has_goal else None
    hand.solved = (goal, Details())
    walk = functools.partial(complete.trap_walk, hand)
    walked = plan_on_chain(walk, invisible_ball, p.world, p.problem, params, ArmSettings(), 0)
    assert walked.extreme == [28, 33, 34]
    assert walked.reason == (WALK_TRAPPED if has_goal else "jump-out budget of 3 spent")
