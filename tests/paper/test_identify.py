"""repro identify: Table 4's states, the teacher-forced scorer, its floor, the reading space,
its CSV and JSON, its determinism (the batch, the Jacobian readings, the behaviours and the
verdict: test_identify_batch.py)."""

from __future__ import annotations

import itertools
import json
import math

import numpy as np
import pytest

from repro.cli import main
from repro.paper import data as paper
from repro.paper.identify.jumps import lattice_jump, valid_box
from repro.paper.identify.run import RANKED, identify
from repro.paper.identify.scoring import Probe, floor, log_score, score_transition
from repro.paper.identify.space import (
    FIXED_RHO0,
    JACOBIAN_RULES,
    RULE_POINTS,
    SHORT_RANGE,
    params_of,
    plannable,
    readings,
    split,
    text,
)
from repro.paper.identify.states import (
    JUMPS,
    STATES,
    Transition,
    in_tube,
    joints,
    position,
)
from repro.paper.report.identify import (
    counts,
    identify_csv,
    identify_lines,
    read_counts,
    write_identification,
)
from repro.planners.params import PlannerParams
from repro.robot.ik import solutions
from repro.robot.kinematics import wrist_centre
from repro.robot.model import within_limits
from repro.world import AnalyticWorld

DETERMINISTIC = (
    ("b", 0.3),
    ("invisible_rho0", 1.0),
    ("selection", "eq17"),
    ("virtual_target", False),
)


@pytest.fixture(scope="module")
def probe() -> Probe:
    return Probe()


def test_states_decode_to_table4() -> None:
    """Every known row's lattice joints give its printed wrist centre within 1e-3 m (the
    table prints 0.1 mm), and the closed-form IK of the decoded point returns the joints
    (the inverse's residual is below 1e-8 rad)."""
    for row, xyz in paper.TABLE4:
        if row not in STATES:
            continue
        x = position(row)
        assert np.linalg.norm(x - np.asarray(xyz)) < 1e-3, row
        sols = np.asarray(solutions(x))
        assert np.abs(sols[:, :3] - joints(row)).sum(axis=1).min() < 1e-8, row


def test_scorer_deterministic_move_is_one_and_impossible_is_zero(probe: Probe) -> None:
    """Without the virtual target a reading's move is certain: p = 1 for the move it
    makes, p = 0 for a move it cannot make (a 2-lambda move is no neighbour)."""
    p = params_of(DETERMINISTIC)
    made = score_transition(probe, p, Transition(0, 1, "move"))
    assert made.draws == 1 and made.probability == 1.0
    assert made.chosen.most_common(1)[0][0] == str((0, -1, 1))
    impossible = score_transition(probe, p, Transition(0, 2, "move"))
    assert impossible.probability == 0.0


def test_floor() -> None:
    assert floor(200) == 1 / 400
    assert log_score([1.0, 0.0], 200) == pytest.approx(math.log(1 / 400))
    assert log_score([0.5], 200) == pytest.approx(math.log(0.5))


def test_tube_rule() -> None:
    """The paper's tube: theta_2 -1 a step, ending on row 19 (theta_1, theta_3 free)."""
    walk = [(0 if i < 5 else -1, -4 - i, 3 + (10 * (i + 1)) // 16) for i in range(16)]
    assert in_tube(walk)
    assert not in_tube([*walk[:-1], (-1, -19, 12)])
    assert in_tube([(-1, -4, 3), (0, -5, 3), *walk[2:]])  # theta_1 back and forth
    assert not in_tube([(0, -4, 3), (0, -4, 4), *walk[2:]])  # theta_2 stays
    assert not in_tube(walk[:-1])


def test_space_and_defaults() -> None:
    space = readings()
    assert len(space) >= 300 and len(set(space)) == len(space)
    assert space[0] == () and text(()) == "defaults"
    assert text((("b", 0.5), ("virtual_target", False))) == "b=0.5;virtual_target=false"
    assert (
        text((("jacobian", "work"), ("jacobian_at", "wrist"))) == "jacobian=work;jacobian_at=wrist"
    )
    assert params_of(()) == PlannerParams()
    for over in space[:: max(1, len(space) // 2000)]:  # every part is one the batch scores
        assert split(over) is not None and params_of(over).validated() is not None


def _without(over, *keys) -> tuple:
    return tuple((k, v) for k, v in over if k not in keys)


@pytest.mark.slow
def test_the_space_holds_the_new_readings() -> None:
    """The virtual target is searched over the same grid as without it, the inflated ball
    over the same grid as the ball itself, and every Jacobian rule with both force points
    is in it (scored only: not plannable); the shorter arc range and the fixed rho0 cover
    every rule."""
    space = readings()
    d = [dict(o) for o in space]
    main = [
        (o, x)
        for o, x in zip(space, d, strict=True)
        if not {"vt_range_min", "rho0_variable"} & x.keys()
    ]
    off = {_without(o, "virtual_target") for o, x in main if x.get("virtual_target") is False}
    on = {o for o, x in main if x.get("virtual_target", True)}
    assert off == on and len(off) > 40_000
    plain = {o for o, x in zip(space, d, strict=True) if "repulse_inflated" not in x}
    inflated = {
        _without(o, "repulse_inflated")
        for o, x in zip(space, d, strict=True)
        if x.get("repulse_inflated")
    }
    assert inflated == plain and 2 * len(inflated) == len(space)
    jac = {(x["jacobian"], x["jacobian_at"]) for x in d if "jacobian" in x}
    assert jac == {(r["jacobian"], r["jacobian_at"]) for r in JACOBIAN_RULES} and len(jac) == 6
    assert not plannable(next(o for o, x in zip(space, d, strict=True) if "jacobian" in x))
    rule_keys = ("selection", "eq17_step", "force_at", "jacobian", "jacobian_at")
    for extra in (SHORT_RANGE, FIXED_RHO0):
        rules = {
            tuple((k, x[k]) for k in rule_keys if k in x) for x in d if extra.items() <= x.items()
        }
        assert len(rules) == len(RULE_POINTS)


def _small(seed: int):
    space = [
        (),
        DETERMINISTIC,
        (*DETERMINISTIC[:-1], ("jacobian", "work"), ("jacobian_at", "wrist"), DETERMINISTIC[-1]),
    ]
    return identify(draws=3, seed=seed, space=[tuple(sorted(o)) for o in space])


@pytest.mark.slow
def test_csv_json_format_and_determinism(tmp_path) -> None:
    a, b = _small(7), _small(7)
    csv = identify_csv(a)
    assert csv == identify_csv(b)
    lines = csv.splitlines()
    names = [t.name for t in RANKED]
    lattice = [f"{t.name} lattice-optimum" for t in JUMPS]
    assert lines[0].split(",") == ["reading", "behaviour", "vt_draws", *names, *lattice]
    assert len(lines) == 1 + len(a.readings)
    for line in lines[1:]:
        reading, beh, draws, *rest = line.split(",")
        assert reading == "defaults" or "=" in reading
        assert 0 <= int(beh) < len(a.behaviours) and int(draws) in (1, 3)
        p, lat = rest[: len(names)], rest[len(names) :]
        assert all(0.0 <= float(v) <= 1.0 for v in p)
        assert all(v in ("0", "1") for v in lat) if int(draws) == 1 else lat == ["", ""]
    md = "\n".join(identify_lines(a))
    assert md == "\n".join(identify_lines(b)) and "Transition by transition" in md
    assert f"{len(a.behaviours)} distinct behaviours" in md
    paths = write_identification(a, tmp_path)
    assert {p.name for p in paths} >= {
        "identify.md",
        "identify.csv",
        "identify.json",
        "identify.png",
    }
    got = read_counts(tmp_path / "identify.json")
    assert got["readings"] == 3 and got["behaviours"] == len(a.behaviours)
    assert got == json.loads(json.dumps(counts(a)))


def test_cli_bad_input_is_one_line_and_exit_2(tmp_path, capsys) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert main(["identify", "--no-forward", "--out", str(blocker / "sub")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("repro: error:")
    with pytest.raises(SystemExit) as exc:
        main(["identify", "--draws", "0"])
    assert exc.value.code == 2


def test_invisible_rho0_sets_only_the_invisible_balls_reach(probe: Probe) -> None:
    """invisible_rho0 > 0 gives the invisible ball (last in the field) that reach, m; the
    balls keep b r; 0 (the default) keeps b's rule for it too."""
    base = probe.setup(PlannerParams()).search.field
    own = probe.setup(PlannerParams(invisible_rho0=0.7)).search.field
    assert own.rho0[-1] == 0.7
    assert np.array_equal(own.rho0[:-1], base.rho0[:-1])
    assert base.rho0[-1] == PlannerParams().b * base.radii[-1]


def test_workers_do_not_change_the_identification() -> None:
    space = readings()
    sample = [space[0], space[1], space[len(space) // 2], *space[-3:], DETERMINISTIC]
    one = identify(draws=3, seed=5, space=sample, workers=1)
    two = identify(draws=3, seed=5, space=sample, workers=2)
    assert identify_csv(one) == identify_csv(two)


def test_lattice_jump_is_the_brute_force_optimum(probe: Probe) -> None:
    """The box optimum against an independent sweep: every move of the box, its wrist
    centre by the reference kinematics, the world's own collision verdict, |F| by the
    reference field."""
    params = params_of(DETERMINISTIC)
    st = probe.setup(params)
    world = AnalyticWorld(probe.scenario.balls, params.link_radius)
    tr = JUMPS[0]
    got = lattice_jump(st, tr, valid_box(st, tr.a))
    T, best, best_f, n = joints(tr.a), None, np.inf, 0
    for m in itertools.product(range(-5, 6), repeat=3):
        if m == (0, 0, 0):
            continue
        q = T + params.step * np.array(m, dtype=float)
        if not within_limits(np.r_[q, 0, 0, 0]) or world.colliding(q):
            continue
        n += 1
        x = wrist_centre(np.r_[q, 0, 0, 0])
        F = st.search.field.forces(x[None, :], st.goal)[0]
        if np.linalg.norm(F) < best_f:
            best, best_f = m, np.linalg.norm(F)
    assert got.valid == n and got.best_force == best
    assert (got.rank_force == 1) == (best == tr.move)


def test_best_towards_is_best_for_each_target(probe: Probe) -> None:
    """The many-targets step of the after-jump transition chooses as the planner's step."""
    st = probe.setup(params_of(DETERMINISTIC))
    rng = np.random.default_rng(3)
    for row in (19, 22, 64):
        T, x = joints(row), position(row)
        targets = [x + rng.normal(0.0, 0.2, 3) for _ in range(40)]
        many = st.search.best_towards(T, x, targets)
        for Xg, got in zip(targets, many, strict=True):
            want = st.search.best(T, x, Xg)
            assert (got is None) == (want is None)
            if got is not None:
                assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1])


def test_the_step_after_a_jump_out_heads_for_the_rrt_node(probe: Probe) -> None:
    from repro.paper.identify.scoring import after_targets
    from repro.paper.identify.states import SINGLE

    (tr,) = [t for t in SINGLE if t.name == "22->23"]
    st = probe.setup(params_of(DETERMINISTIC))
    targets = after_targets(probe, st, tr, 20, 5)
    assert len(targets) == 20 and not np.allclose(targets[0], targets[1])
    again = after_targets(probe, st, tr, 20, 5)
    assert all(np.array_equal(a, b) for a, b in zip(targets, again, strict=True))
    o = score_transition(probe, params_of(DETERMINISTIC), tr, draws=20, seed=5)
    assert o.draws == 20 and 0 <= o.hits <= 20
