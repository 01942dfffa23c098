"""The readings of what the paper leaves open (``PlannerParams``): each default keeps the
planner as it was, and each alternative does what its docstring says.

The two scenarios are written out here so that the tests do not move with the generated
scenario sets: ``S66`` is two balls (jump-outs at one or two steps, by seed) and ``S72``
four balls that trap the arm again and again (the improved planner spends its jump-out
budget with the defaults)."""

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from repro.errors import ReproError
from repro.kernels.field import potential as compiled_potential
from repro.kernels.geometry import arm_constants, neighbour_points, offset_trig
from repro.kernels.step import POTENTIAL, Rule, rank_neighbours
from repro.planners.baseline import plan_baseline
from repro.planners.field import Field, goal_warnings, influence_distances, potential
from repro.planners.improved import plan_improved
from repro.planners.improved.invisible import invisible_obstacle
from repro.planners.improved.jump_out import bqga_move
from repro.planners.lattice_walk import NOT_REACHED, SNAPPED, setup, snap_to_goal
from repro.planners.motion import Checker
from repro.planners.neighbours import CURRENT, FORCE_DIGITS, OFFSETS, NeighbourSearch, select
from repro.planners.overrides import params_from_mapping, parse_set_option
from repro.planners.params import PlannerParams
from repro.planners.problem import Problem
from repro.robot.ik import solutions
from repro.robot.kinematics import arm_points, wrist_centre
from repro.robot.model import PUMA560, within_limits
from repro.runs.record import Record
from repro.world import AnalyticWorld
from repro.world.obstacles import Ball

LAM = 0.01 * np.pi
S66 = (
    (0.4279, -0.1681, 0.6173),
    (Ball((0.5488, -0.0809, 0.1830), 0.1508), Ball((0.3259, 0.0578, 0.1658), 0.1041)),
)
S72 = (
    (0.3908, -0.6541, 0.2620),
    (
        Ball((0.4897, -0.3497, -0.2022), 0.1449),
        Ball((0.3465, -0.0918, -0.1033), 0.0923),
        Ball((0.3744, -0.3411, 0.0548), 0.1014),
        Ball((0.5347, -0.1451, 0.0300), 0.1224),
    ),
)
PLANS = {"improved": plan_improved, "baseline": plan_baseline}


def plan(scenario, planner="improved", seed=0, **readings):
    goal, balls = scenario
    params = PlannerParams().replace(**readings)
    world = AnalyticWorld(balls, params.link_radius)
    return PLANS[planner](world, Problem(goal), params, seed)


# -- the defaults ---------------------------------------------------------------------------


def test_defaults_are_the_readings_the_planner_had():
    p = PlannerParams()
    assert (p.selection, p.rho0_from, p.bqga_quantum) == ("min_force", "surface", 0.0)
    assert (p.goal_snap, p.record_repeat, p.count_jumpouts) == (False, False, True)


@pytest.mark.parametrize(
    "planner,seed,s_sum,dtheta,dx,extreme",
    [  # from the planner before the readings were added
        ("improved", 0, 57, 3.7633006876022197, 1.4957566968973024, [4]),
        ("improved", 1, 75, 3.801496030183556, 1.7318950236659958, [5, 31]),
        ("baseline", 0, 175, 12.032299863248912, 3.2477629260855876, [25, 25, 65, 135] + [136] * 3),
    ],
)
def test_default_plans_are_unchanged(planner, seed, s_sum, dtheta, dx, extreme):
    r = plan(S66, planner, seed)
    assert (r.s_sum, r.extreme_points) == (s_sum, extreme)
    assert_allclose([r.dtheta_sum, r.dx_sum], [dtheta, dx], rtol=1e-12)
    assert r.goal_snap is None
    assert r.to_json()["jumpout_moves"] == (r.extreme_points if planner == "improved" else [])


@pytest.mark.parametrize(
    "changes,key",
    [
        ({"selection": "smallest"}, "'selection'"),
        ({"rho0_from": "center"}, "'rho0_from'"),
        ({"bqga_quantum": -0.01}, "'bqga_quantum'"),
        ({"goal_snap": 1}, "'goal_snap'"),
        ({"record_repeat": "yes"}, "'record_repeat'"),
        ({"count_jumpouts": 0}, "'count_jumpouts'"),
    ],
)
def test_bad_readings_are_named(changes, key):
    with pytest.raises(ReproError, match=key):
        PlannerParams().replace(**changes)


def test_rho0_from_centre_needs_b_above_one():
    with pytest.raises(ReproError, match="'rho0_from'.*'b' > 1"):
        PlannerParams().replace(rho0_from="centre")
    assert PlannerParams().replace(rho0_from="centre", b=1.5).rho0_from == "centre"


def test_readings_are_read_from_toml_and_the_command_line():
    got = parse_set_option(["goal_snap=true", "selection=potential", "bqga_quantum=0.0314"])
    assert got == {"goal_snap": True, "selection": "potential", "bqga_quantum": 0.0314}
    p = params_from_mapping({"count_jumpouts": False, "rho0_from": "centre", "b": 2})
    assert (p.count_jumpouts, p.rho0_from, p.b) == (False, "centre", 2.0)
    with pytest.raises(ReproError, match="'record_repeat' must be true or false"):
        params_from_mapping({"record_repeat": "true"})


# -- selection = "potential" ------------------------------------------------------------------


def random_balls(rng, m):
    return tuple(
        Ball(tuple(rng.uniform(-0.6, 0.6, 3)), float(rng.uniform(0.05, 0.25))) for _ in range(m)
    )


def test_compiled_potential_matches_eqs_6_and_12(rng):
    f = Field(random_balls(rng, 4), PlannerParams(b=2.0), invisible_obstacle(PlannerParams()))
    X, Xg = rng.uniform(-0.7, 0.7, (500, 3)), rng.uniform(-0.5, 0.5, 3)
    want = potential(X, Xg, f.centers, f.radii, f.rho0, f.k_att, f.eta)
    got = [compiled_potential(*x, *Xg, f.arrays) for x in X]
    assert_allclose(got, want, rtol=1e-12)
    assert (want > 0.5 * f.k_att * np.sum((X - Xg) ** 2, axis=1)).any()  # repulsion counts


def test_potential_ranking_matches_select(rng):
    params = PlannerParams(selection="potential", b=2.0)
    offsets, pts = LAM * OFFSETS, np.empty((27, 4, 3))
    trig, consts = offset_trig(offsets), arm_constants(PUMA560)
    for T in rng.uniform(PUMA560.lower[:3], PUMA560.upper[:3], (300, 3)):
        f = Field(random_balls(rng, 3), params, None)
        neighbour_points(T, trig, consts, pts)
        valid = rng.random(27) < 0.8
        Xg, x_now = rng.uniform(-0.5, 0.5, 3), pts[CURRENT, 3]
        idx = np.flatnonzero(valid)
        want = idx[select(f, pts[idx, 3], x_now, Xg, "potential", params.eq17_step)]
        rule = Rule(POTENTIAL, params.eq17_step, FORCE_DIGITS, 0)
        got = rank_neighbours(valid, pts, f.arrays, Xg, x_now, rule)
        assert got.tolist() == want.tolist()


def _potential(f, ends, Xg):
    return potential(ends, Xg, f.centers, f.radii, f.rho0, f.k_att, f.eta)


def _scalar(f, ends, Xg):
    return f.forces(ends, Xg).sum(axis=1)


@pytest.mark.parametrize(
    "selection,key",
    [
        ("potential", _potential),
        ("scalar_sum", _scalar),  # Eq. (15) read as F_x + F_y + F_z
        ("scalar_abs", lambda f, ends, Xg: np.abs(_scalar(f, ends, Xg))),
    ],
)
def test_rule_steps_to_the_smallest_key(selection, key):
    """The step taken has the smallest key (the potential, Eq. 15's scalar sum signed or
    absolute) of the neighbours within the limits and out of collision."""
    goal, balls = S66
    params = PlannerParams(selection=selection)
    world = AnalyticWorld(balls, params.link_radius)
    f = Field(balls, params, invisible_obstacle(params))
    search = NeighbourSearch(world, f, params)
    T, Xg = np.array([0.15, -0.25, 0.14]), np.asarray(goal)
    q, x = search.best(T, wrist_centre(T), Xg)
    cand = T + params.step * OFFSETS
    ok = np.array([within_limits(c) and not world.colliding(c) for c in cand])
    k = key(f, arm_points(cand)[:, 3], Xg)
    assert_allclose(q, cand[ok][np.argmin(k[ok])])


def test_bqga_fitness_stays_the_force_whatever_the_selection():
    goal, balls = S66
    moves = []
    for rule in ("min_force", "potential"):
        params = PlannerParams(selection=rule)
        world = AnalyticWorld(balls, params.link_radius)
        search = NeighbourSearch(world, Field(balls, params, invisible_obstacle(params)), params)
        T = np.array([0.15, -0.25, 0.14])
        moves.append(bqga_move(search, T, np.asarray(goal), params, np.random.default_rng(5)))
    assert moves[0] is not None and np.array_equal(moves[0], moves[1])


def test_potential_rule_plans():
    r = plan(S66, selection="potential")
    assert r.success and r.params.selection == "potential"


# -- rho0_from ------------------------------------------------------------------------------


def test_rho0_from_centre_is_surface_with_b_minus_one(rng):
    balls = random_balls(rng, 3)
    centre = PlannerParams(rho0_from="centre", b=2.5)
    surface = PlannerParams(b=1.5)
    r = np.array([b.radius for b in balls])
    assert_array_equal(influence_distances(r, 2.5, "centre"), 1.5 * r)
    fc = Field(balls, centre, invisible_obstacle(centre))
    fs = Field(balls, surface, invisible_obstacle(surface))
    assert_array_equal(fc.rho0, fs.rho0)  # the invisible obstacle's too (the last entry)
    assert fc.rho0[-1] == 1.5 * invisible_obstacle(centre).radius
    goal = np.array(S66[0])
    assert [w.split(" m)")[0] for w in goal_warnings(balls, goal, centre)] == [
        w.split(" m)")[0].replace("b*r", "(b-1)*r") for w in goal_warnings(balls, goal, surface)
    ]


@pytest.mark.parametrize("planner", ["improved", "baseline"])
def test_rho0_from_centre_plans_as_surface_with_b_minus_one(planner):
    a = plan(S66, planner, 1, rho0_from="centre", b=2.5)
    b = plan(S66, planner, 1, b=1.5)
    assert_array_equal(a.joints, b.joints)
    assert a.extreme_points == b.extreme_points and a.warnings == [
        w.replace("b*r", "(b-1)*r") for w in b.warnings
    ]
    assert not np.array_equal(a.joints, plan(S66, planner, 1, b=2.5).joints)


# -- goal_snap ------------------------------------------------------------------------------


@pytest.mark.parametrize("planner", ["improved", "baseline"])
def test_goal_snap_ends_on_a_free_ik_solution_of_the_goal(planner):
    goal, balls = S66
    r, plain = plan(S66, planner, goal_snap=True), plan(S66, planner)
    assert r.success and r.goal_snap == SNAPPED
    assert_array_equal(r.joints[:-1], plain.joints)  # the walk itself is unchanged
    q_prev, q = r.joints[-2, :3], r.joints[-1, :3]
    assert np.max(np.abs(r.end_points[-1] - goal)) < 1e-9 and r.final_distance < 1e-9
    sols = solutions(goal)
    assert np.min(np.max(np.abs(sols - q), axis=1)) == 0.0
    checker = Checker(AnalyticWorld(balls, r.params.link_radius))
    assert checker.free(q_prev, q)
    nearer = [s for s in sols if np.abs(s - q_prev).sum() < np.abs(q - q_prev).sum()]
    assert not any(checker.free(q_prev, s) for s in nearer)
    # the snap is a step of Eqs. (18)-(21)
    assert r.s_sum == plain.s_sum + 1
    assert_allclose(r.dtheta_sum, plain.dtheta_sum + np.abs(q - q_prev).sum(), rtol=1e-12)
    assert r.dx_sum > plain.dx_sum


def test_goal_snap_only_after_reaching_the_tolerance():
    r = plan(S72, goal_snap=True)
    assert not r.success and r.goal_snap == NOT_REACHED
    assert_array_equal(r.joints, plan(S72).joints)


def test_goal_snap_without_a_free_motion_does_not_move():
    goal, balls = S66
    params = PlannerParams(goal_snap=True)
    world = AnalyticWorld(balls, params.link_radius)
    st = setup(world, Problem(goal), params, 0, PUMA560, invisible_obstacle(params))
    st.search.checker.free = lambda qa, qb, *pts: False
    assert snap_to_goal(st) == "no free IK motion" and st.trace.steps == 0


# -- record_repeat and count_jumpouts ---------------------------------------------------------


def test_record_repeat_adds_one_zero_move_per_jumpout():
    plain, r = plan(S66, seed=1), plan(S66, seed=1, record_repeat=True)
    n = len(plain.extreme_points)
    assert n == 2
    assert r.s_sum == plain.s_sum + n
    assert_allclose([r.dtheta_sum, r.dx_sum], [plain.dtheta_sum, plain.dx_sum], rtol=1e-12)
    # the k-th jump-out comes k steps later, and its step is the recorded repeat
    assert r.extreme_points == [e + k for k, e in enumerate(plain.extreme_points)]
    for e in r.extreme_points:
        assert_array_equal(r.joints[e], r.joints[e - 1])
        assert e in r.jumpout_moves and e + 1 in r.jumpout_moves
    kept = np.delete(r.joints, r.extreme_points, axis=0)
    assert_array_equal(kept, plain.joints)


def test_record_repeat_keeps_repeat_detection():
    plain, r = plan(S72, seed=2), plan(S72, seed=2, record_repeat=True)
    assert len(r.extreme_points) == len(plain.extreme_points) == plain.params.max_jumpouts
    assert r.reason == plain.reason
    assert r.s_sum == plain.s_sum + len(plain.extreme_points)
    assert_array_equal(np.delete(r.joints, r.extreme_points, axis=0), plain.joints)


def moves(r):
    """|dtheta| summed per move (s_sum,) and |dX| per move."""
    return (
        np.abs(np.diff(r.joints[:, :3], axis=0)).sum(axis=1),
        np.linalg.norm(np.diff(r.end_points, axis=0), axis=1),
    )


@pytest.mark.parametrize("record_repeat", [False, True])
def test_count_jumpouts_false_leaves_out_exactly_the_jumpout_moves(record_repeat):
    full = plan(S72, seed=1, record_repeat=record_repeat)
    r = plan(S72, seed=1, record_repeat=record_repeat, count_jumpouts=False)
    assert_array_equal(r.joints, full.joints)
    assert_array_equal(r.end_points, full.end_points)
    jumps = np.asarray(r.jumpout_moves) - 1
    assert len(jumps) == (2 if record_repeat else 1) * len(r.extreme_points)
    dth, dx = moves(full)
    assert r.s_sum == full.s_sum - len(jumps)
    assert_allclose(r.dtheta_sum, full.dtheta_sum - dth[jumps].sum(), rtol=1e-12)
    assert_allclose(r.dx_sum, full.dx_sum - dx[jumps].sum(), rtol=1e-12)
    assert r.dtheta_sum < full.dtheta_sum
    rec = Record.from_json(r.to_json())
    assert rec.jumpout_moves == tuple(r.jumpout_moves)
    assert (rec.s_sum, rec.dtheta_sum, rec.dx_sum) == (r.s_sum, r.dtheta_sum, r.dx_sum)


def test_count_jumpouts_false_with_record_repeat_counts_as_without():
    a = plan(S72, seed=1, record_repeat=True, count_jumpouts=False)
    b = plan(S72, seed=1, count_jumpouts=False)
    assert a.s_sum == b.s_sum
    assert_allclose([a.dtheta_sum, a.dx_sum], [b.dtheta_sum, b.dx_sum], rtol=1e-12)


# -- bqga_quantum ---------------------------------------------------------------------------


@pytest.mark.parametrize("scenario,seed", [(S66, 0), (S72, 0)])
def test_bqga_quantum_makes_jumpouts_lattice_moves(scenario, seed):
    r = plan(scenario, seed=seed, bqga_quantum=LAM)
    assert r.extreme_points and r.jumpout_moves
    for s in r.jumpout_moves:
        k = (r.joints[s, :3] - r.joints[s - 1, :3]) / LAM
        assert_allclose(k, np.round(k), atol=1e-9)
        assert np.abs(np.round(k)).sum() >= 1  # never a zero move
    n = r.dtheta_sum / LAM
    assert abs(n - round(n)) < 1e-9
    plain = plan(scenario, seed=seed)
    assert abs(plain.dtheta_sum / LAM - round(plain.dtheta_sum / LAM)) > 1e-6


def test_bqga_quantum_rounding_to_zero_is_infeasible():
    goal, balls = S66
    params = PlannerParams(bqga_quantum=1.0)  # every displacement in the box rounds to 0
    world = AnalyticWorld(balls, params.link_radius)
    search = NeighbourSearch(world, Field(balls, params, invisible_obstacle(params)), params)
    T = np.array([0.15, -0.25, 0.14])
    assert bqga_move(search, T, np.asarray(goal), params, np.random.default_rng(0)) is None


# -- the identification's readings: Eq. (15) as a scalar, control points, the invisible
# obstacle's place, the repeat window ----------------------------------------------------


@pytest.mark.parametrize(
    "changes,key",
    [
        ({"force_at": "elbow"}, "'force_at'"),
        ({"invisible_at": "shoulder"}, "'invisible_at'"),
        ({"repeat_window": -1}, "'repeat_window'"),
        ({"selection": "eq17", "force_at": "links"}, "'force_at'.*Eq. \\(17\\)"),
    ],
)
def test_identification_readings_are_checked(changes, key):
    with pytest.raises(ReproError, match=key):
        PlannerParams().replace(**changes)


@pytest.mark.parametrize(
    "changes",
    [
        {"selection": "scalar_sum"},
        {"selection": "scalar_abs"},
        {"force_at": "wrist_elbow"},
        {"force_at": "links", "selection": "potential"},
        {"invisible_at": "start_end"},
        {"invisible_at": "off"},
        {"repeat_window": 2},
    ],
)
def test_identification_readings_plan(changes):
    r = plan(S66, **changes)
    assert r.s_sum > 0 and all(getattr(r.params, k) == v for k, v in changes.items())


def test_invisible_obstacle_places():
    start = np.array([0.0, -0.3, 0.4])
    base = invisible_obstacle(PlannerParams())
    assert base.center == (0.0, 0.0, 0.0) and base.radius == 1.5 * PlannerParams().link_radius
    end = invisible_obstacle(PlannerParams(invisible_at="start_end"), PUMA560, start)
    assert_allclose(end.center, wrist_centre(np.r_[start, 0, 0, 0]), atol=1e-15)
    assert invisible_obstacle(PlannerParams(invisible_at="off"), PUMA560, start) is None


def test_repeat_window_looks_at_the_last_positions_only():
    from repro.planners.trace import Trace

    trace = Trace()
    for q in (np.zeros(3), np.array([0.0, -LAM, LAM]), np.array([0.0, -2 * LAM, 2 * LAM])):
        trace.add(q)
    first = trace.points[0]
    assert trace.repeats(first, 1e-9) and trace.repeats(first, 1e-9, 0)
    assert trace.repeats(first, 1e-9, 3) and not trace.repeats(first, 1e-9, 2)
    assert trace.repeats(trace.points[-1], 1e-9, 1)
