"""The arm planners' geometry and planners: compiled kernels against their numpy
references, the motion test's soundness, the paper's planners on n joints and OMPL's in
the full joint space, on MotionBenchMaker's problems."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from repro import plan as repro_plan
from repro.errors import ReproError
from repro.kernels import chain as KC
from repro.planners.extras import ompl_installed
from repro.planners.motion import FREE, ArmChecker, certify_reference
from repro.planners.params import PlannerParams
from repro.planners.problem import ArmProblem, ArmSettings
from repro.planners.registry import plan_arm
from repro.planners.result import dense, measure
from repro.robot.arms import arm
from repro.robot.chain import segment_spheres
from repro.robot.dh import chain_from_dh
from repro.robot.model import DEFAULT_LINK_RADIUS, PUMA560
from repro.scenarios.arm import load_arm_scenario, paper_scene_for
from repro.scenarios.load import load_scenario
from repro.studies.mbm import MBM_ROOT
from repro.world.arm_world import ArmWorld
from repro.world.primitives import (
    Primitive,
    PrimitiveSet,
    cover_balls,
    prims_arrays,
    quaternion_of,
    rotation_of,
)

BOX = MBM_ROOT / "ur5" / "box" / "box-0001.toml"
SHELF = MBM_ROOT / "panda" / "bookshelf_small" / "bookshelf_small-0001.toml"
EXTRA = Primitive("sphere", (0.3, -0.4, 0.5), (0, 0, 0, 1), (0.12,), "ball")


def world_of(path, robot=None, extra=()):
    sc = load_arm_scenario(path)
    return sc, ArmWorld(arm(robot or sc.robot), sc.obstacles + tuple(extra))


@pytest.mark.parametrize("robot", ["ur5", "panda", "iiwa"])
def test_compiled_clearances_equal_the_numpy_reference(robot):
    sc, world = world_of(BOX, robot, (EXTRA,))
    chain = world.chain
    Q = np.random.default_rng(3).uniform(chain.lower, chain.upper, (300, chain.dof))
    out = np.empty((300, len(chain.spheres) + len(chain.self_pairs)))
    KC.clearances_many(Q, chain.arrays(), prims_arrays(world.obstacles), out)
    assert bool(chain.self_pairs) == (robot != "iiwa")  # the iiwa's rough model: none
    assert np.abs(out - world.clearances(Q)).max() < 1e-12
    verdicts = ArmChecker(world).in_collision(Q)
    assert verdicts.any() and not verdicts.all()
    assert (verdicts == (world.clearance(Q) <= 0)).all()


def test_primitive_set_equals_each_primitive():
    sc, world = world_of(SHELF, extra=(EXTRA,))
    pts = np.random.default_rng(0).uniform(-1.2, 1.2, (500, 3))
    ref = np.stack([p.distance(pts) for p in world.obstacles], axis=1)
    got = PrimitiveSet(world.obstacles).distances(pts)
    # grouped by kind: compare the sorted rows' minima and the full set of columns
    assert np.allclose(np.sort(got, axis=1), np.sort(ref, axis=1), atol=1e-12)


def test_ball_cover_covers_every_primitive():
    sc, world = world_of(SHELF, extra=(EXTRA,))
    balls = cover_balls(world.obstacles)
    c = np.array([b.center for b in balls])
    r = np.array([b.radius for b in balls])
    rng = np.random.default_rng(1)
    for p in world.obstacles:
        if p.kind == "cylinder":
            half = np.array([p.dims[1], p.dims[1], p.dims[0] / 2])
        else:
            half = np.asarray(p.dims) / 2 if p.kind == "box" else np.full(3, p.dims[0])
        local = rng.uniform(-1, 1, (3000, 3)) * half
        pts = local @ rotation_of(p.quat_xyzw).T + np.asarray(p.center)
        inside = pts[p.distance(pts) < 0]
        assert len(inside) > 1000
        d = np.linalg.norm(inside[:, None] - c[None], axis=2) - r[None]
        assert (d.min(axis=1) <= 1e-9).all(), p.name


def test_lever_arms_bound_the_spheres_speed():
    chain = arm("panda")
    L = chain.lever_arms()
    rng = np.random.default_rng(2)
    for _ in range(50):
        q = rng.uniform(chain.lower, chain.upper)
        dq = rng.normal(size=chain.dof) * 1e-6
        moved = np.linalg.norm(chain.sphere_centres(q + dq) - chain.sphere_centres(q), axis=1)
        assert (moved <= np.abs(dq) @ L.T + 1e-12).all()


@pytest.mark.slow
def test_compiled_motion_test_equals_its_reference():
    sc, world = world_of(BOX)
    checker = ArmChecker(world)
    rng = np.random.default_rng(4)
    verdicts = set()
    for _ in range(150):
        qa = np.asarray(sc.start) + rng.normal(0, 0.4, 6)
        qb = qa + rng.normal(0, 0.4, 6)
        before = checker.checks
        verdict = checker.motion(qa, qb)
        assert (verdict, checker.checks - before) == certify_reference(world, qa, qb)
        verdicts.add(verdict)
    assert len(verdicts) >= 2


def test_the_motion_test_grows_its_buffers_to_the_same_verdicts():
    """Long motions bisect into more halves than the kernel's first buffers hold: they
    grow, and verdicts and counts stay the reference's."""
    sc, world = world_of(BOX)
    checker = ArmChecker(world)
    rng = np.random.default_rng(6)
    deepest = 0
    for _ in range(60):
        qa = np.asarray(sc.start) + rng.normal(0, 0.5, 6)
        qb = qa + rng.normal(0, 2.0, 6)
        before = checker.checks
        verdict = checker.motion(qa, qb)
        assert (verdict, checker.checks - before) == certify_reference(world, qa, qb)
        deepest = max(deepest, checker.checks - before)
    assert deepest > 4 * KC.FIRST_ROWS  # some motion needed grown buffers


@pytest.mark.slow
def test_a_free_motion_is_free_when_sampled_densely():
    sc, world = world_of(SHELF)
    checker = ArmChecker(world)
    rng = np.random.default_rng(5)
    free = 0
    for _ in range(120):
        qa = np.asarray(sc.goal) + rng.normal(0, 0.3, 7)
        qb = qa + rng.normal(0, 0.3, 7)
        if checker.motion(qa, qb) == FREE:
            free += 1
            assert (world.clearance(dense(np.stack([qa, qb]), 0.002)) > 0).all()
    assert free > 10


def test_control_point_is_the_first_frame_joints_beyond_k_do_not_move():
    chain = arm("ur5")
    q = np.random.default_rng(6).uniform(chain.lower, chain.upper, (20, 6))
    out = np.empty((20, 3))
    KC.frame_origins(q, chain.arrays(), 4, out)
    assert np.allclose(out, chain.frames(q)[:, 4, :3, 3], atol=1e-12)
    q2 = q.copy()
    q2[:, 3:] += 1.0
    KC.frame_origins(q2, chain.arrays(), 4, out2 := np.empty((20, 3)))
    assert np.allclose(out, out2, atol=1e-12)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["improved", "baseline"])
@pytest.mark.parametrize("wrist", ["goal", "start"])
def test_paper_planners_on_an_arm_give_valid_reproducible_paths(name, wrist):
    sc, world = world_of(MBM_ROOT / "ur5" / "table_pick" / "table_pick-0001.toml")
    problem = ArmProblem(sc.start, sc.goal, sc.name)
    settings = ArmSettings(wrist=wrist)
    a = plan_arm(name, world, problem, PlannerParams(), settings, 7)
    b = plan_arm(name, world, problem, PlannerParams(), settings, 7)
    assert a.path.tobytes() == b.path.tobytes() and a.reason == b.reason
    assert (world.clearance(dense(a.path)) > 0).all()
    assert a.checker.checks > 0 and a.checker.motion_checks > 0
    r = measure(a, world, name, problem, 7, PlannerParams(), settings)
    assert r.dense_valid and r.success == (a.success and r.at_goal)
    if a.success:
        assert np.allclose(a.path[-1], sc.goal, atol=0)
    if wrist == "start":  # the joints off the lattice stay until the last move
        assert np.all(a.path[:-1, 3:] == np.asarray(sc.start)[3:]) or not a.success


def test_arm_settings_are_validated():
    with pytest.raises(ReproError, match="moved_joints = 7"):
        ArmSettings(moved_joints=7).moved("panda", 7)
    with pytest.raises(ReproError, match="wrist"):
        ArmSettings(wrist="end")
    with pytest.raises(ReproError, match="time_limit"):
        ArmSettings(time_limit=0)
    assert ArmSettings().moved("panda", 7) == 4 and ArmSettings().moved("ur5", 6) == 3


def test_a_colliding_start_fails_every_planner_alike():
    sc, world = world_of(BOX)
    shoulder = tuple(world.chain.sphere_centres(np.asarray(sc.start))[1])
    blob = Primitive("sphere", shoulder, (0, 0, 0, 1), (0.2,), "blob")  # around the shoulder
    world = ArmWorld(world.chain, world.obstacles + (blob,))
    problem = ArmProblem(sc.start, sc.goal)
    for name in ("improved", "baseline"):
        r = plan_arm(name, world, problem, PlannerParams(), ArmSettings(), 0)
        assert not r.success and len(r.path) == 1, r.reason
        assert r.reason == "the start configuration collides"


@pytest.mark.skipif(not ompl_installed(), reason="needs the [ompl] extra")
def test_ompl_on_an_arm_reaches_the_goal_configuration():
    sc, world = world_of(BOX)
    problem = ArmProblem(sc.start, sc.goal, sc.name)
    for name in ("rrtconnect", "improved-complete"):
        plan = plan_arm(name, world, problem, PlannerParams(), ArmSettings(), 1)
        r = measure(plan, world, name, problem, 1, PlannerParams(), ArmSettings())
        assert r.success and r.at_goal and r.dense_valid, (name, r.reason)


@pytest.mark.skipif(not ompl_installed(), reason="needs the [ompl] extra")
def test_an_arms_time_limit_bounds_ompls_query():
    """RRT* finds no first solution on box-0001 in its 5,000 polls (2 s here, each poll a
    Python callback with exact motion checks): within the shortest time limit, 0.1 s, its
    query stops at the plan's limit (not at the 10-s guard) and says so."""
    sc, world = world_of(BOX)
    problem = ArmProblem(sc.start, sc.goal, sc.name)
    settings = ArmSettings(time_limit=0.1)
    plan = plan_arm("ompl-rrtstar", world, problem, PlannerParams(), settings, 0)
    assert not plan.success and plan.reason == "time limit reached"
    assert plan.details.time_guard_hit


def _length(path) -> float:
    return float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())


@pytest.mark.skipif(not ompl_installed(), reason="needs the [ompl] extra")
def test_ompl_paths_on_an_arm_are_simplified_with_the_raw_path_kept():
    """box-0001, seed 0: RRT-Connect's 6 states (13.37 rad, L2) simplify to 8.86 rad, every
    new move proved free by a fresh checker, the ends kept, the same for the same seed."""
    sc, world = world_of(BOX)
    problem = ArmProblem(sc.start, sc.goal, sc.name)
    plan = plan_arm("rrtconnect", world, problem, PlannerParams(), ArmSettings(), 0)
    d = plan.details
    raw = np.array(d.raw_path).reshape(d.path_states, 6)
    assert d.raw_joint_length == pytest.approx(_length(raw)) == pytest.approx(13.3727, abs=1e-4)
    assert _length(plan.path) == pytest.approx(8.855, abs=1e-3)
    assert np.array_equal(plan.path[[0, -1]], raw[[0, -1]])
    fresh = ArmChecker(world)
    assert all(fresh.free(a, b) for a, b in zip(plan.path, plan.path[1:], strict=False))
    assert d.simplify_motion_checks > 0 and d.simplify_s > 0
    again = plan_arm("rrtconnect", world, problem, PlannerParams(), ArmSettings(), 0)
    assert np.array_equal(again.path, plan.path)


def test_a_paper_scene_is_placed_at_the_arms_joint_1():
    scenario = load_scenario("paper-5.2")
    chain = arm("ur5")
    obstacles, problem = paper_scene_for(scenario, chain)
    shoulder = chain.shoulder
    assert shoulder[2] > 0.9  # MotionBenchMaker's UR5 stands on a pedestal
    assert len(obstacles) == len(scenario.obstacles)
    for ball, prim in zip(scenario.obstacles, obstacles, strict=True):
        assert np.allclose(prim.center, np.asarray(ball.center) + shoulder, atol=0)
        assert prim.kind == "sphere" and prim.dims == (ball.radius,)
    assert np.allclose(problem.goal_point, np.asarray(scenario.goal) + shoulder, atol=0)
    assert problem.goal is None and problem.start == (0.0,) * 6


def test_quaternions_round_trip():
    for q in Rotation.random(100, random_state=2).as_quat():
        R = rotation_of(q)
        assert np.allclose(rotation_of(quaternion_of(R)), R, atol=1e-12)


def _plan(*argv):
    return subprocess.run(
        [sys.executable, "-m", "repro.cli", "plan", *map(str, argv)],
        capture_output=True,
        text=True,
    )


@pytest.mark.slow
def test_repro_plan_on_an_arm_scenario_writes_a_rechecked_result(tmp_path):
    out = tmp_path / "r.json"
    p = _plan(BOX, "--planner", "baseline", "--out", out)
    assert p.returncode == 1, p.stderr  # box-0001 traps the baseline: its steps run out
    assert "(ur5, 6 joints, lattice joints 1-3): FAILED: step budget of 400 spent" in p.stderr
    assert "dense re-check: free" in p.stderr
    r = json.loads(out.read_text())
    assert r["planner"] == "baseline" and r["robot"] == "ur5" and r["dense_valid"] is True
    assert len(r["joints"]) == 401 and r["scenario_data"]["name"] == "box-0001"


@pytest.mark.slow
def test_repro_plan_poses_a_paper_scene_to_another_arm():
    p = _plan("paper-5.1", "--robot", "iiwa", "--planner", "baseline")
    assert p.returncode == 0, p.stderr
    assert "paper-5.1 baseline seed 0 (iiwa, 7 joints, lattice joints 1-4): reached the goal" in (
        p.stderr
    )


@pytest.mark.slow
@pytest.mark.parametrize(
    "argv, words",
    [
        ((BOX, "--robot", "panda"), "'start' must be 7 joint angles (rad) for the arm panda"),
        ((BOX, "--robot", "puma560"), "is an arm scenario"),
        ((BOX, "--robot", "nope"), "not a shipped arm"),
        ((BOX, "--backend", "analytic"), "--backend analytic: chooses the PUMA560's"),
        ((BOX, "--planner", "lattice-astar"), "unknown arm planner 'lattice-astar'"),
        ((BOX, "--moved-joints", "6"), "must be <= 5, got 6"),
        (("paper-5.1", "--robot", "ur5", "--moved-joints", "5", "--planner", "rrtconnect"), ""),
    ],
)
def test_repro_plan_refuses_bad_arm_input_in_one_line(argv, words):
    p = _plan(*argv)
    if not words:  # a valid request: RRT-Connect reaches the IK goal of 5 moved joints
        assert p.returncode == 0 and "(ur5, 6 joints, lattice joints 1-5): reached" in p.stderr
        return
    assert p.returncode == 2 and words in p.stderr, p.stderr
    assert p.stderr.count("\n") == 1 and "Traceback" not in p.stderr


@pytest.mark.slow
def test_an_arm_scenario_nested_too_deeply_is_refused_in_one_line(tmp_path):
    f = tmp_path / "deep.toml"
    f.write_text('robot = "ur5"\nx = ' + "[" * 100_000 + "]" * 100_000 + "\n")
    p = _plan(f)
    assert p.returncode == 2 and "nests too deeply" in p.stderr, p.stderr
    assert p.stderr.count("\n") == 1


def test_table_1_as_a_dh_chain_makes_the_puma560s_plans():
    """The arm planners on the PUMA560 rebuilt from Table 1's rows (spheres along its
    links for its capsules) plan what the PUMA560's own planners plan: the same moves,
    joint for joint, on the paper's scenes and on Table 5's, away from contact (where the
    spheres, a little thinner than the capsules between their centres, may decide
    otherwise)."""
    rows = [dict(a=k.a, alpha=k.alpha, d=k.d, lower=k.lower, upper=k.upper) for k in PUMA560.dh]
    chain = chain_from_dh(rows, "modified", "puma-dh")
    chain = dataclasses.replace(chain, spheres=segment_spheres(chain, DEFAULT_LINK_RADIUS, 0.04))
    compared = 0
    for name in ("paper-5.1", "paper-5.2", "scenarios/table5/s1.toml"):
        scenario = load_scenario(name)
        obstacles, problem = paper_scene_for(scenario, chain)
        world = ArmWorld(chain, obstacles)
        for planner in ("improved", "baseline"):
            puma = repro_plan(name, planner=planner, backend="analytic", seed=0)
            mine = plan_arm(planner, world, problem, scenario.params(), ArmSettings(), 0)
            if puma.min_clearance < 0.005:
                continue
            compared += 1
            assert mine.success == puma.success, (name, planner)
            assert np.allclose(mine.path, puma.joints, atol=1e-9), (name, planner)
    assert compared >= 4


THREE_JOINTS = """<robot name="three">
<link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="tool">
<collision><geometry><sphere radius="0.03"/></geometry></collision></link>
<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
  <axis xyz="0 0 1"/><limit lower="-3" upper="3"/></joint>
<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
  <origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3"/></joint>
<joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
  <origin xyz="0.4 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3"/></joint>
<joint name="tool" type="fixed"><parent link="l3"/><child link="tool"/>
  <origin xyz="0.35 0 0"/></joint>
</robot>
"""


def test_a_three_joint_arm_steers_its_tip_within_its_true_reach(tmp_path):
    """Three joints on the lattice by default, the control point the tool point (not the
    elbow), the reach that point's: 0.3 m up to joint 2, then 0.4 + 0.35 m of arm, 1.05 m;
    a goal point 0.81 m away is reached by both of the paper's planners."""
    from repro.planners.neighbours import control_reach
    from repro.planners.ompl import out_of_reach
    from repro.robot.arms import robot_of

    f = tmp_path / "three.urdf"
    f.write_text(THREE_JOINTS)
    chain = robot_of(str(f))
    assert chain.dof == 3 and ArmSettings().moved(chain.name, 3) == 3
    assert np.allclose(chain.control_point(np.zeros(3), 3), [0.75, 0.0, 0.3])
    assert np.allclose(chain.control_point(np.zeros(3), 2), [0.4, 0.0, 0.3])  # the elbow
    assert control_reach(chain, 3) == pytest.approx(1.05, abs=1e-6)
    problem = ArmProblem((0.0, 0.0, 0.0), None, "reach", goal_point=(0.5, 0.2, 0.6))
    assert out_of_reach(chain, problem, ArmSettings()) == ""
    far = ArmProblem((0.0, 0.0, 0.0), None, "far", goal_point=(0.0, 0.0, 1.5))
    assert "beyond the control point's reach 1.050 m" in out_of_reach(chain, far, ArmSettings())
    world = ArmWorld(chain, ())
    for name in ("improved", "baseline"):
        plan = plan_arm(name, world, problem, PlannerParams(), ArmSettings(), 0)
        tip = chain.control_point(plan.path[-1], 3)
        assert plan.success, (name, plan.reason)
        assert np.linalg.norm(tip - problem.goal_point) <= PlannerParams().goal_tolerance
