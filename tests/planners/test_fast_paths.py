"""The planner's fast paths change no result: plans through them and through their
references are the same, bit for bit, in everything a result records but its timing."""

from __future__ import annotations

import functools
import importlib
import json

import numpy as np
import pytest

from repro.planners import motion
from repro.runs.execute import run_plan
from repro.scenarios.generator import generate
from repro.scenarios.load import load_scenario

improved = importlib.import_module("repro.planners.improved")
jump_out = importlib.import_module("repro.planners.improved.jump_out")
virtual_target = importlib.import_module("repro.planners.improved.virtual_target")


@functools.lru_cache(maxsize=4)
def scenarios(per_count: int) -> tuple:
    """The paper's two scenarios and ``per_count`` generated ones per ball count (1-5) of
    each family (generated once per module: they are the same every time)."""
    out = [load_scenario("paper-5.1"), load_scenario("paper-5.2")]
    for fam in ("head-on", "paper-like"):
        for c in (1, 2, 3, 4, 5):
            for i, ss in enumerate(np.random.SeedSequence([24, c]).spawn(per_count)):
                out.append(generate(c, np.random.default_rng(ss), f"fast-{fam}-{c}-{i}", fam)[0])
    return tuple(out)


def result_json(scenario, planner: str, seed: int, overrides=None, backend="analytic") -> str:
    d = run_plan(scenario, planner, seed, backend, overrides).to_json()
    d.pop("timing")
    return json.dumps(d, sort_keys=True)


def both_ways(monkeypatch, owner, flag: str, scenario, planner: str, seed: int, **kw) -> dict:
    """The result of a plan through the fast path (``owner.flag`` true) after asserting it
    equals the plan through the reference (``owner.flag`` false), timing aside."""
    fast = result_json(scenario, planner, seed, **kw)
    monkeypatch.setattr(owner, flag, False)
    ref = result_json(scenario, planner, seed, **kw)
    monkeypatch.setattr(owner, flag, True)
    assert fast == ref, (scenario.name, planner, seed, kw)
    return json.loads(fast)


@pytest.mark.slow
@pytest.mark.parametrize(
    ("planner", "overrides"),
    [("improved", None), ("improved-complete", None), ("improved", {"bqga_quantum": 0.01})],
)
def test_fused_bqga_gives_the_same_plans(planner, overrides, monkeypatch):
    jumped = 0
    for sc in scenarios(3):
        for seed in (0, 1):
            kw = {"overrides": overrides}
            d = both_ways(monkeypatch, jump_out, "FUSED_BQGA", sc, planner, seed, **kw)
            jumped += bool(d["extreme_points"])
    assert jumped >= 5  # the jump-out, where the fused fitness runs, was exercised


@pytest.mark.slow
@pytest.mark.parametrize(
    ("planner", "backend"),
    [
        ("improved", "analytic"),
        ("baseline", "analytic"),
        ("improved-complete", "analytic"),
        ("improved", "bullet"),
    ],
)
def test_fused_motion_check_gives_the_same_plans(planner, backend, monkeypatch):
    for k, sc in enumerate(scenarios(3 if backend == "analytic" else 1)):
        for seed in (0, 1) if backend == "analytic" else (k % 2,):
            both_ways(monkeypatch, motion, "FUSED_MOTION", sc, planner, seed, backend=backend)


def test_fused_virtual_target_gives_the_same_plans(monkeypatch):
    for sc in scenarios(3):
        for seed in (0, 1):
            both_ways(monkeypatch, virtual_target, "FUSED", sc, "improved", seed)


WALK_READINGS = [
    ("improved", None),
    ("improved-complete", None),
    ("improved", {"virtual_target": False}),
    ("improved", {"record_repeat": True, "repeat_window": 6}),
    ("improved", {"selection": "eq17", "eq17_step": 0.0087}),
    ("improved", {"selection": "potential", "force_at": "links"}),
    ("improved", {"selection": "scalar_abs", "force_at": "wrist_elbow"}),
    ("improved", {"max_steps": 30, "max_jumpouts": 1}),
]


@pytest.mark.slow
@pytest.mark.parametrize(("planner", "overrides"), WALK_READINGS)
def test_compiled_walk_gives_the_same_plans(planner, overrides, monkeypatch):
    reasons, jumped, grew = set(), 0, 0
    for sc in scenarios(2):
        for seed in (0, 1):
            kw = {"overrides": overrides}
            d = both_ways(monkeypatch, improved, "FUSED_WALK", sc, planner, seed, **kw)
            reasons.add(d["reason"].split(" of ")[0])
            jumped += bool(d["extreme_points"])
            grew += len(d["joints"]) > 64
    # the walk met extreme points and ended for the reason its reading makes likely
    assert jumped
    if overrides and "max_steps" in overrides:
        assert "step budget" in reasons
    else:
        assert "reached the goal" in reasons
    if overrides is None:
        assert grew  # paths longer than the trace's first buffer


def test_compiled_walk_grows_a_full_trace(monkeypatch):
    monkeypatch.setattr(improved.CompiledSteps, "reserve", False)
    d = both_ways(monkeypatch, improved, "FUSED_WALK", load_scenario("paper-5.2"), "improved", 0)
    assert len(d["joints"]) > 64  # past the first buffer: a call ended FULL


@pytest.mark.slow
def test_pruned_path_clearance_is_the_every_sample_minimum():
    from repro.kernels.geometry import path_clearance
    from repro.planners.motion import Checker
    from repro.planners.result import CLEARANCE_STEP
    from repro.world import open_world

    rng = np.random.default_rng(7)
    compared = 0
    for sc in scenarios(2):
        p = sc.params()
        with open_world("analytic", sc.balls, p.link_radius) as world:
            geo = Checker(world).geometry
        r = run_plan(sc, "improved", 0)
        walks = [np.ascontiguousarray(r.joints[:, :3])]
        walks.append(np.cumsum(rng.normal(0.0, 0.05, (40, 3)), axis=0) + r.joints[0, :3])
        for q in walks:
            fast = path_clearance(q, CLEARANCE_STEP, geo.arm, geo.balls, True)
            every = path_clearance(q, CLEARANCE_STEP, geo.arm, geo.balls, False)
            assert fast == every, sc.name
            compared += 1
    assert compared >= 20


def test_compiled_kinematics_of_one_configuration_is_the_reference_bit_for_bit():
    """The trace takes an end point from :func:`arm_points_one` where the reference
    :func:`arm_points` would give it; the two must agree to the last bit."""
    from repro.kernels.geometry import arm_points_one, end_points
    from repro.robot.kinematics import arm_arrays, arm_points, wrist_centre

    consts = arm_arrays().consts
    out = np.empty((4, 3))
    Q = np.random.default_rng(3).uniform(-4.0, 4.0, (5000, 3))
    for q in Q:
        arm_points_one(q, consts, out)
        np.testing.assert_array_equal(out, arm_points(q))
    np.testing.assert_array_equal(end_points(Q, consts), wrist_centre(Q))  # a whole path


def test_the_steps_insertion_sort_is_numpys_stable_argsort():
    from repro.kernels.step import sort_by

    rng = np.random.default_rng(11)
    for n in (1, 2, 5, 27):
        for _ in range(300):
            key = rng.integers(0, 4, n).astype(float)  # many ties
            key[rng.random(n) < 0.1] = np.nan
            key[rng.random(n) < 0.1] = -np.inf
            idx = np.arange(n, dtype=np.intp)
            want = np.argsort(key, kind="mergesort")
            sort_by(idx, key.copy())
            np.testing.assert_array_equal(idx, want)
