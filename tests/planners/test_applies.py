"""Which parameters each planner reads (:mod:`repro.planners.applies`): every field the
declaration leaves out is refused in one line; the code reads no field the declaration
leaves out (its attribute reads traced on plans that exercise each mechanism) and every
field it names is read; and a few declared fields per planner change the plan, pinned."""

from __future__ import annotations

import math
from dataclasses import fields
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import repro.planners.complete as complete
from repro.errors import ReproError
from repro.planners.applies import (
    ARM_READS,
    ARM_WALK_WHY,
    OWNERS,
    PUMA,
    PUMA_READS,
    READ_WITHOUT_EFFECT,
    declared,
    refuse_unused,
    unused,
)
from repro.planners.catalogue import ARM_PLANNERS
from repro.planners.extras import ompl_installed
from repro.planners.lattice_astar import NAME as LATTICE_ASTAR
from repro.planners.ompl import OMPL_PLANNERS
from repro.planners.overrides import field_types
from repro.planners.params import (
    ASTAR_COSTS,
    FORCE_AT,
    INVISIBLE_AT,
    RANGES,
    RHO0_FROM,
    SELECTIONS,
    PlannerParams,
)
from repro.planners.problem import ArmProblem, ArmSettings
from repro.planners.registry import PLANNERS, plan_arm
from repro.robot.arms import arm
from repro.runs import execute
from repro.scenarios.arm import load_arm_scenario, paper_scene_for
from repro.scenarios.load import load_scenario
from repro.studies.mbm import MBM_ROOT
from repro.world.arm_world import ArmWorld

NAMES = [f.name for f in fields(PlannerParams)]
DEFAULTS = {f.name: f.default for f in fields(PlannerParams)}
OMPL = {p.name for p in OMPL_PLANNERS}
ARMS = ("ur5", "panda")
TRAP = "scenarios/head-on/table7/s2.toml"
"""A PUMA560 scenario where the improved planner spends its jump-outs and improved-complete
starts its fallback (seed 0)."""
UR5_BOX = MBM_ROOT / "ur5" / "box" / "box-0001.toml"
"""The UR5's walks meet extreme points here (the improved one spends its jump-outs, the
baseline its traps) and improved-complete's RRT-Connect takes over."""
PANDA_BOX = MBM_ROOT / "panda" / "box" / "box-0001.toml"
"""With ``wrist = "start"`` the Panda's walks meet extreme points here."""

needs_ompl = pytest.mark.skipif(not ompl_installed(), reason="the optional extra [ompl] is missing")


def ompl_case(planner: str, *rest: Any, fallback: bool = False, id: str | None = None):
    """A parametrize case, skipped without OMPL when ``planner`` needs it (``fallback``:
    improved-complete's fallback must be RRT-Connect, as on an arm)."""
    needs = planner in OMPL or (fallback and planner == "improved-complete")
    return pytest.param(planner, *rest, marks=needs_ompl if needs else (), id=id)


# -- the declaration and the refusal ---------------------------------------------------------

CHOICES = {
    "selection": SELECTIONS,
    "force_at": FORCE_AT,
    "invisible_at": INVISIBLE_AT,
    "rho0_from": RHO0_FROM,
    "astar_cost": ASTAR_COSTS,
}
NEEDS = {"rho0_from": {"b": 2.0}}
"""What another value of a field needs to be valid: 'centre' needs b > 1."""


def other_value(name: str) -> dict[str, Any]:
    """Another valid value of the field ``name`` (with what it needs)."""
    default, kind = DEFAULTS[name], field_types()[name]
    if kind is bool:
        value: Any = not default
    elif name in CHOICES:
        value = next(c for c in CHOICES[name] if c != default)
    else:
        lo, hi, _ = RANGES[name]
        value = kind(2 * default) if default and lo <= 2 * default <= hi else kind((lo + hi) / 2)
    return {**NEEDS.get(name, {}), name: value}


def kinds() -> list[str]:
    return [PUMA, *(arm(a).name for a in ARMS)]


def test_the_declaration_covers_every_built_in_planner_and_field():
    assert set(PUMA_READS) == set(PLANNERS)
    assert set(ARM_READS) == {*ARM_PLANNERS, LATTICE_ASTAR}
    assert set(OWNERS) == set(NAMES)
    assert set(READ_WITHOUT_EFFECT) <= set(PLANNERS)
    for kind in kinds():
        for planner in PLANNERS:
            reads = declared(planner, kind)
            assert reads <= set(NAMES), (planner, kind)
            if kind == PUMA:
                assert not reads & set(READ_WITHOUT_EFFECT.get(planner, {})), planner


@pytest.mark.parametrize("kind", [PUMA, *ARMS])
@pytest.mark.parametrize("planner", list(PLANNERS))
def test_every_field_not_declared_is_refused(planner, kind):
    robot = kind if kind == PUMA else arm(kind).name
    reads = declared(planner, robot)
    on = "PUMA560" if robot == PUMA else robot
    for name in NAMES:
        changes = other_value(name)
        params = PlannerParams().replace(**changes)
        left = [n for n in NAMES if n in changes and n not in reads]
        assert unused(planner, robot, params) == left, name
        if not left:
            refuse_unused(planner, robot, params)  # read: accepted
            continue
        with pytest.raises(ReproError) as err:
            refuse_unused(planner, robot, params, where="[planner]")
        text = str(err.value)
        assert "\n" not in text
        assert text.startswith(f"[planner] {left[0]}=")
        assert f": planner {planner!r} on the {on} never reads {left[0]} (" in text
        assert "); leave it out" in text


def test_the_refusal_of_the_measured_case():
    """``repro plan scenarios/mbm/ur5/box/box-0001.toml --planner baseline --set
    force_at=links`` planned as without it: now it is refused."""
    with pytest.raises(ReproError) as err:
        refuse_unused("baseline", "ur5", PlannerParams(force_at="links"))
    assert str(err.value) == (
        "--set force_at=links: planner 'baseline' on the ur5 never reads force_at (the arm walk "
        "steers a control point; its force is the field's at that point); leave it out"
    )


def test_several_fields_are_refused_in_one_line():
    params = PlannerParams(force_at="links", goal_snap=True, count_jumpouts=False)
    with pytest.raises(ReproError) as err:
        refuse_unused("improved", "panda", params)
    text = str(err.value)
    assert text.startswith("--set force_at=links: planner 'improved' on the panda never reads")
    assert text.endswith("(nor goal_snap, count_jumpouts, which it never reads either)")
    assert "\n" not in text


def test_defaults_and_declared_fields_pass():
    for kind in kinds():
        for planner in PLANNERS:
            refuse_unused(planner, kind, PlannerParams())
    refuse_unused("improved", PUMA, PlannerParams(force_at="links", goal_snap=True))
    refuse_unused("rrtconnect", "ur5", PlannerParams(ompl_iterations=10))


def test_plug_ins_are_not_judged():
    params = PlannerParams(force_at="links", astar_cost="dx")
    for kind in kinds():
        assert declared("my-plug-in", kind) is None
        assert unused("my-plug-in", kind, params) == []
        refuse_unused("my-plug-in", kind, params)


def test_an_arm_named_puma560_is_judged_as_the_arm_planners_plan_it():
    params = PlannerParams(force_at="links")
    refuse_unused("baseline", PUMA, params)  # the PUMA560's walk reads it
    with pytest.raises(ReproError, match="on the puma560 never reads force_at"):
        refuse_unused("baseline", PUMA, params, arm=True)  # e.g. urdf/puma560.urdf


@pytest.mark.parametrize("with_ompl", [True, False])
def test_improved_complete_reads_its_fallback_s_fields(monkeypatch, with_ompl):
    monkeypatch.setattr(complete, "ompl_installed", lambda: with_ompl)
    reads = declared("improved-complete", PUMA)
    astar, ompl = {"astar_cost", "astar_max_expansions"}, {"ompl_iterations", "ompl_time_guard"}
    assert (astar <= reads, ompl <= reads) == (not with_ompl, with_ompl)
    assert not astar & declared("improved-complete", "ur5")
    stray = PlannerParams(astar_cost="dx") if with_ompl else PlannerParams(ompl_iterations=10)
    with pytest.raises(ReproError, match="its fallback is"):
        refuse_unused("improved-complete", PUMA, stray)


# -- the declaration is true: the fields the code reads --------------------------------------


def traced(params: PlannerParams) -> tuple[PlannerParams, set[str]]:
    """A copy of ``params`` that records the name of every field read from it."""
    reads: set[str] = set()
    names = set(NAMES)

    class Traced(PlannerParams):
        def __getattribute__(self, name: str) -> Any:
            if name in names:
                reads.add(name)
            return object.__getattribute__(self, name)

    return Traced(**params.as_dict()), reads


def reads_on_puma(monkeypatch, spec: str, planner: str, changes=(), backend="analytic"):
    """The fields ``planner`` reads planning ``spec`` through :func:`run_plan`."""
    scenario = load_scenario(spec)
    params, reads = traced(scenario.params().replace(**dict(changes)))
    with monkeypatch.context() as m:
        m.setattr(execute, "resolve_params", lambda *args, **kwargs: params)
        execute.run_plan(scenario, planner, 0, backend)
    assert reads, "no parameter read: run_plan no longer takes them from resolve_params"
    return set(reads)  # before the result's metrics read count_jumpouts too


def arm_case(spec, robot: str | None = None) -> tuple[ArmWorld, ArmProblem]:
    """An arm scenario file, or a PUMA560 scenario posed to the arm ``robot``."""
    if robot is None:
        sc = load_arm_scenario(spec)
        return ArmWorld(arm(sc.robot), sc.obstacles), ArmProblem(sc.start, sc.goal, sc.name)
    chain = arm(robot)
    obstacles, problem = paper_scene_for(load_scenario(spec), chain)
    return ArmWorld(chain, obstacles), problem


def reads_on_arm(planner: str, world, problem, changes=(), wrist="goal"):
    params, reads = traced(PlannerParams().replace(**dict(changes)))
    plan_arm(planner, world, problem, params, ArmSettings(wrist=wrist), 0)
    return set(reads)


def check_reads(planner: str, robot: str, reads: set[str], exact: bool) -> None:
    """Nothing read beyond the declaration but the declared reads without effect; with
    ``exact``, every declared field read too, and every read without effect."""
    want = declared(planner, robot)
    idle = set(READ_WITHOUT_EFFECT.get(planner, {})) if robot == PUMA else set()
    assert reads - want <= idle, f"read but not declared: {sorted(reads - want - idle)}"
    if exact:
        assert want - reads == set(), f"declared but not read: {sorted(want - reads)}"
        assert reads - want == idle, f"never read: {sorted(idle - reads)}"


PUMA_RUNS = {
    "improved": ("paper-5.1", "paper-5.2", TRAP),
    "baseline": ("paper-5.1", "paper-5.2", TRAP),
    "improved-complete": ("paper-5.1", "paper-5.2", TRAP),
    LATTICE_ASTAR: ("paper-5.1", "paper-5.2"),
    "rrtconnect": ("paper-5.1", "paper-5.2"),
    "rrtconnect-simplify": ("paper-5.1", "paper-5.2"),
}
"""The PUMA560 plans, by planner, whose reads together are the declaration."""


@pytest.mark.parametrize("planner", [ompl_case(p) for p in PUMA_RUNS])
def test_the_puma_planners_read_what_they_declare(monkeypatch, planner):
    union: set[str] = set()
    for spec in PUMA_RUNS[planner]:
        reads = reads_on_puma(monkeypatch, spec, planner)
        check_reads(planner, PUMA, reads, exact=False)
        union |= reads
    check_reads(planner, PUMA, union, exact=True)


def test_improved_complete_without_ompl_reads_the_lattice_astar_s_fields(monkeypatch):
    monkeypatch.setattr(complete, "ompl_installed", lambda: False)
    reads = reads_on_puma(monkeypatch, TRAP, "improved-complete")
    check_reads("improved-complete", PUMA, reads, exact=True)


ARM_RUNS = {
    "improved": ((UR5_BOX, "goal"), (PANDA_BOX, "start")),
    "baseline": ((UR5_BOX, "goal"), (PANDA_BOX, "start")),
    "improved-complete": ((UR5_BOX, "goal"),),
    "rrtconnect": ((UR5_BOX, "goal"),),
    "rrtconnect-simplify": ((UR5_BOX, "goal"),),
}
"""The arm plans, by planner, whose reads together are the declaration."""


@pytest.mark.slow
@pytest.mark.parametrize("planner", [ompl_case(p, fallback=True) for p in ARM_RUNS])
def test_the_arm_planners_read_what_they_declare(planner):
    union: set[str] = set()
    for spec, wrist in ARM_RUNS[planner]:
        world, problem = arm_case(spec)
        reads = reads_on_arm(planner, world, problem, wrist=wrist)
        check_reads(planner, world.chain.name, reads, exact=False)
        union |= reads
    check_reads(planner, "ur5", union, exact=True)


VARIANTS = (
    {
        "selection": "potential",
        "force_at": "links",
        "goal_snap": True,
        "record_repeat": True,
        "count_jumpouts": False,
        "invisible_at": "start_end",
        "invisible_rho0": 0.1,
        "bqga_quantum": 0.01 * math.pi,
        "rho0_variable": False,
        "repulse_inflated": True,
    },
    {
        "selection": "eq17",
        "virtual_target": False,
        "invisible_at": "off",
        "repeat_window": 5,
        "rho0_from": "centre",
        "b": 2.0,
    },
    {"selection": "scalar_abs", "force_at": "wrist_elbow", "max_jumpouts": 0},
)
"""Readings that take the other branches of the walks (and a few refused ones: a planner
that does not read them plans all the same)."""


@pytest.mark.slow
@pytest.mark.parametrize("backend", ["analytic", "bullet"])
@pytest.mark.parametrize("planner", ["improved", "baseline", ompl_case("improved-complete")])
def test_the_puma_walks_read_what_they_declare_under_every_reading(monkeypatch, planner, backend):
    for changes in VARIANTS:
        for spec in ("paper-5.1", TRAP):
            reads = reads_on_puma(monkeypatch, spec, planner, changes, backend)
            check_reads(planner, PUMA, reads, exact=False)


@pytest.mark.slow
@pytest.mark.parametrize("planner", [ompl_case(p.name) for p in OMPL_PLANNERS])
def test_every_ompl_planner_reads_what_it_declares(monkeypatch, planner):
    union: set[str] = set()
    for spec in ("paper-5.1", "paper-5.2"):
        union |= reads_on_puma(monkeypatch, spec, planner)
    check_reads(planner, PUMA, union, exact=True)
    world, problem = arm_case(UR5_BOX)
    check_reads(planner, "ur5", reads_on_arm(planner, world, problem), exact=True)


@pytest.mark.slow
@pytest.mark.parametrize(
    "planner", ["improved", "baseline", ompl_case("improved-complete", fallback=True)]
)
def test_the_arm_walks_read_what_they_declare_under_every_reading(planner):
    box = arm_case(UR5_BOX)
    posed = arm_case("paper-5.2", "ur5")  # a goal point, not a goal configuration
    for changes in ({}, *VARIANTS):
        for world, problem in (box, posed):
            reads = reads_on_arm(planner, world, problem, changes)
            check_reads(planner, "ur5", reads, exact=False)


@pytest.mark.slow
@needs_ompl
def test_ompl_on_a_posed_goal_point_reads_what_it_declares():
    world, problem = arm_case("paper-5.2", "ur5")  # numeric IK for the goal configuration
    check_reads("rrtconnect", "ur5", reads_on_arm("rrtconnect", world, problem), exact=True)


# -- declared fields change the plan ---------------------------------------------------------

PI = math.pi
PUMA_EFFECTS = {
    # (planner, scenario, base readings): (outcome with them, {field: (value, outcome)});
    # an outcome is (success, s_sum, checks), seed 0, the analytic world
    ("improved", TRAP, ()): (
        (False, 68, 15222),
        {
            "bqga_box": (0.1, (False, 60, 14924)),
            "bqga_quantum": (0.01 * PI, (True, 108, 9583)),
            "rrt_iterations": (120, (False, 67, 15136)),
            "record_repeat": (True, (False, 88, 15222)),
            "count_jumpouts": (False, (False, 48, 15222)),
            "max_jumpouts": (3, (False, 26, 2929)),
        },
    ),
    ("improved", "paper-5.1", ()): (
        (True, 56, 1569),
        {
            "goal_snap": (True, (True, 57, 1570)),
            "force_at": ("links", (True, 59, 1653)),
            "invisible_at": ("start_end", (True, 90, 3151)),
            "invisible_rho0": (0.5, (True, 51, 1429)),
            "virtual_target": (False, (False, 51, 14260)),
            "vt_range_max": (0.3, (True, 54, 1513)),
            "k_att": (5.0, (True, 60, 1681)),
            "step": (0.02, (True, 82, 2297)),
        },
    ),
    ("improved", "paper-5.1", (("selection", "eq17"),)): (
        (True, 69, 1933),
        {"eq17_step": (0.05, (True, 63, 1765))},
    ),
    ("baseline", "paper-5.1", ()): (
        (True, 175, 5032),
        {
            "baseline_vt_steps": (10, (False, 172, 5398)),
            "baseline_vt_tolerance": (0.1, (False, 362, 11489)),
            "rrt_step": (0.1, (True, 182, 5206)),
            "force_at": ("links", (True, 61, 1709)),
            "goal_snap": (True, (True, 176, 5033)),
            "max_jumpouts": (2, (False, 24, 772)),
        },
    ),
    (LATTICE_ASTAR, "paper-5.1", ()): (
        (True, 50, 1886),
        {
            "astar_cost": ("steps", (True, 50, 2022)),
            "astar_max_expansions": (10, (False, 0, 383)),
            "goal_tolerance": (0.06, (True, 48, 1746)),
            "link_radius": (0.08, (True, 50, 2179)),
        },
    ),
    ("rrtconnect", "paper-5.2", ()): (
        (True, 3, 41),
        {
            "ompl_iterations": (1, (False, 0, 7)),
            "goal_tolerance": (2.0, (True, 0, 2)),  # the start is within it: no query
            "link_radius": (0.08, (True, 3, 55)),
        },
    ),
    ("rrtconnect-simplify", "paper-5.2", ()): (
        (True, 2, 658),
        {"ompl_simplify_checks": (1, (True, 3, 509))},
    ),
    ("improved-complete", TRAP, ()): (
        (True, 37, 5325),
        {
            "complete_escapes": (1, (True, 29, 2782)),
            "complete_escape_distance": (0.01, (True, 70, 15296)),
            "ompl_iterations": (1, (False, 65, 15700)),
            "bqga_box": (0.1, (True, 37, 6647)),
        },
    ),
}
"""A few declared fields per PUMA560 planner and what changing each does (improved-complete
with its RRT-Connect fallback)."""

ARM_EFFECTS = {
    # (planner, arm scenario, wrist, base readings): as PUMA_EFFECTS, an outcome
    # (success, moves, checks; a walk's first check is its start's; self-collision checked)
    ("improved", UR5_BOX, "goal", (("max_jumpouts", 3),)): (
        (False, 35, 3078),
        {
            "bqga_box": (0.1, (False, 34, 3205)),
            "bqga_quantum": (0.01 * PI, (False, 37, 3226)),
            "rrt_iterations": (120, (False, 38, 3264)),
            "virtual_target": (False, (False, 28, 3023)),
            "invisible_at": ("start_end", (False, 25, 2823)),
            "link_radius": (0.08, (False, 34, 3025)),
            "step": (0.02, (False, 55, 5679)),
            # each of the 3 repeats recorded as a step where the arm stays: no new check
            "record_repeat": (True, (False, 38, 3078)),
        },
    ),
    ("baseline", UR5_BOX, "goal", (("max_steps", 100),)): (
        (False, 100, 7629),
        {
            "baseline_vt_steps": (10, (False, 100, 3231)),
            "baseline_vt_tolerance": (0.1, (False, 100, 2993)),
            "link_radius": (0.08, (False, 18, 1081)),
        },
    ),
    ("improved-complete", UR5_BOX, "goal", (("max_jumpouts", 3),)): (
        (True, 42, 4114),  # its jump-out budget spent at steps 28, 33, 34, then RRT-Connect
        {
            "ompl_iterations": (1, (False, 35, 3083)),
            "bqga_box": (0.1, (True, 41, 4388)),
            # step 34's extreme point within 0.05 m of step 33's: trapped, RRT-Connect
            "complete_escapes": (1, (True, 40, 3544)),
        },
    ),
    ("improved-complete", UR5_BOX, "goal", (("max_jumpouts", 3), ("complete_escapes", 1))): (
        (True, 40, 3544),
        {"complete_escape_distance": (0.001, (True, 42, 4114))},  # no trap: the budget
    ),
    # OMPL's solved paths are simplified on another arm (its checks counted in the plan's)
    ("rrtconnect", UR5_BOX, "goal", ()): ((True, 4, 2308), {"ompl_iterations": (1, (False, 0, 6))}),
    ("rrtconnect-simplify", UR5_BOX, "goal", ()): (
        (True, 4, 5873),
        {"ompl_simplify_checks": (1, (True, 4, 6318))},
    ),
    ("improved", PANDA_BOX, "start", (("max_jumpouts", 3),)): (
        (False, 56, 11123),
        {"bqga_box": (0.1, (False, 56, 7842))},
    ),
}
"""A few declared fields per arm planner and what changing each does (seed 0)."""


def effect_cases(table: dict) -> list:
    """One case per (planner, scenario, base readings) and field of ``table`` (pinned with
    improved-complete's RRT-Connect fallback)."""
    return [
        ompl_case(key[0], key, name, fallback=True, id=effect_id(key, name))
        for key, (_, changed) in table.items()
        for name in changed
    ]


def effect_id(key: tuple, name: str) -> str:
    """``planner-scenario[-base readings]-field``, the scenario a file's last three parts."""
    spec = Path(key[1])
    where = "/".join(spec.with_suffix("").parts[-3:]) if spec.suffix else spec.name
    return "-".join([key[0], where, *(f"{k}={v}" for k, v in key[-1]), name])


_OUTCOMES: dict[tuple, tuple] = {}


def puma_outcome(planner: str, spec: str, changes: tuple) -> tuple:
    key = (planner, spec, changes)
    if key not in _OUTCOMES:
        r = execute.run_plan(load_scenario(spec), planner, 0, "analytic", dict(changes))
        _OUTCOMES[key] = (r.success, r.s_sum, r.checks)
    return _OUTCOMES[key]


def arm_plan(planner: str, spec, wrist: str, changes: tuple):
    world, problem = arm_case(spec)
    params = PlannerParams().replace(**dict(changes))
    return plan_arm(planner, world, problem, params, ArmSettings(wrist=wrist), 0)


def arm_outcome(planner: str, spec, wrist: str, changes: tuple) -> tuple:
    key = (planner, str(spec), wrist, changes)
    if key not in _OUTCOMES:
        plan = arm_plan(planner, spec, wrist, changes)
        _OUTCOMES[key] = (plan.success, len(plan.path) - 1, plan.checker.checks)
    return _OUTCOMES[key]


@pytest.mark.parametrize("planner,key,name", effect_cases(PUMA_EFFECTS))
def test_a_declared_field_changes_the_puma_plan(planner, key, name):
    _, spec, base = key
    before, changed = PUMA_EFFECTS[key]
    value, after = changed[name]
    assert name in declared(planner, PUMA)
    assert puma_outcome(planner, spec, base) == before
    assert puma_outcome(planner, spec, (*base, (name, value))) == after != before


@pytest.mark.parametrize("planner,key,name", effect_cases(ARM_EFFECTS))
def test_a_declared_field_changes_the_arm_plan(planner, key, name):
    _, spec, wrist, base = key
    before, changed = ARM_EFFECTS[key]
    value, after = changed[name]
    assert name in declared(planner, arm(spec.parent.parent.name).name)
    assert arm_outcome(planner, spec, wrist, base) == before
    assert arm_outcome(planner, spec, wrist, (*base, (name, value))) == after != before


def test_the_lattice_astar_fallback_s_fields_change_the_plan(monkeypatch):
    monkeypatch.setattr(complete, "ompl_installed", lambda: False)
    sc = load_scenario(TRAP)

    def outcome(**changes):
        r = execute.run_plan(sc, "improved-complete", 0, "analytic", changes)
        assert r.fallback.planner == LATTICE_ASTAR
        return r.success, r.s_sum, r.checks

    assert outcome() == (True, 41, 14862)
    assert outcome(astar_cost="dx") == (True, 43, 602308)
    assert outcome(astar_max_expansions=10) == (False, 68, 15746)  # the fallback found none


def test_what_the_arm_walk_leaves_does_not_change_its_plan():
    """What the refusal stands for: on the UR5 the baseline walks the same path, check for
    check, with the PUMA560 walk's own fields set (``force_at`` is the measured case)."""
    base = (("max_steps", 100),)
    left = tuple((name, other_value(name)[name]) for name in ARM_WALK_WHY)
    a = arm_plan("baseline", UR5_BOX, "goal", base)
    b = arm_plan("baseline", UR5_BOX, "goal", (*base, *left))
    assert np.array_equal(a.path, b.path) and a.checker.checks == b.checker.checks
    assert not ARM_WALK_WHY.keys() & declared("baseline", "ur5")
