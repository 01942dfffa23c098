import copy
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from repro import paper_data
from repro.experiments import Task, code_hash, ensure_results, scenario_data
from repro.figures import fig_arm, fig_bars, fig_bullet, fig_joints
from repro.generator import TABLE_SETS, GeneratorSettings, generate, satisfies, write_set
from repro.headline import headline, run_from_result
from repro.params import PlannerParams
from repro.scenario import load_scenario
from repro.tables import comparison_csv, comparison_markdown, table4_markdown, table4_rows

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def fixture_results(tmp_path_factory):
    """A small result set: a real success, a real jump-out run and a real failure."""
    tmp = tmp_path_factory.mktemp("res")
    tasks = [
        Task("paper-5.1", "improved", 0, "analytic"),
        Task("paper-5.1", "improved", 0, "analytic", (("b", 2.0),)),
        Task("paper-5.2", "baseline", 0, "analytic", (("max_steps", 5),)),
    ]
    return ensure_results(tasks, tmp, workers=1, progress=False)


def test_fixture_has_success_jumpouts_and_failure(fixture_results):
    ok, jumps, failed = fixture_results
    assert ok["success"] and jumps["extreme_points"] and not failed["success"]


def test_figure_builders_write_files(fixture_results, tmp_path):
    ok, jumps, failed = fixture_results
    paths = fig_arm(ok, tmp_path / "a", "t") + fig_joints(jumps, tmp_path / "j", "t")
    paths.append(fig_bullet(ok, tmp_path / "b", "t"))
    pairs = [(ok, failed), (jumps, ok), (failed, failed)]
    paths += fig_bars(pairs, "dx_sum", tmp_path / "bars", "t")
    assert len(paths) == 7
    for p in paths:
        assert p.is_file() and p.stat().st_size > 1000


def _fake(success, s=44, th=3.55, dx=1.4616, ext=()):
    return {
        "success": success,
        "s_sum": s,
        "dtheta_sum": th,
        "dx_sum": dx,
        "extreme_points": list(ext),
        "scenario": "x",
    }


def test_comparison_table_layout_is_exact():
    pairs = [
        (_fake(True), _fake(False)),
        (_fake(True, 58, 4.47261, 1.32544, [21]), _fake(True, 53)),
    ]
    md = comparison_markdown(pairs, "cap").splitlines()
    assert md[4] == "| 1 | 44 (∞) | 3.5500 (∞) | 1.4616 (∞) | No (∞) |"
    assert md[5] == "| 2 | 58 (53) | 4.4726 (3.5500) | 1.3254 (1.4616) | Yes (No) |"
    assert comparison_csv(pairs).splitlines()[0].startswith("sn,scenario,improved_success")


def test_table4_rows_and_layout(fixture_results):
    _, jumps, _ = fixture_results
    rows = table4_rows(jumps)
    assert rows[:3] == [1, 2, 3] and rows[-1] == jumps["s_sum"]
    for e in jumps["extreme_points"]:
        assert e in rows
    md = table4_markdown(jumps, "cap")
    assert "| Steps | TT (x y z) [m] | Steps | TT (x y z) [m] |" in md and "←jump-out" in md


def test_headline_formula_on_the_papers_tables():
    h = headline(paper_data.TABLES)
    assert round(h["extreme"], 2) == 27.78 and round(h["failure"], 2) == 22.22
    assert (round(h["steps"], 2), round(h["angle"], 2), round(h["distance"], 2)) == (
        27.63,
        31.09,
        28.88,
    )
    assert h["n_both"] == 7


def test_headline_counts_failure_as_extreme():
    ok = run_from_result(_fake(True))
    bad = run_from_result(_fake(False))
    h = headline({5: [(ok, bad)], 6: [(ok, ok)]})
    assert h["extreme"] == 50.0 and h["failure"] == 50.0


def test_cache_key_changes_with_parameters_scenario_and_code(tmp_path):
    code = code_hash()
    t = Task("paper-5.1", "improved", 0, "analytic")
    assert t.key(code) == Task("paper-5.1", "improved", 0, "analytic").key(code)
    assert t.key(code) != Task("paper-5.1", "improved", 0, "analytic", (("b", 1.1),)).key(code)
    assert t.key(code) != Task("paper-5.1", "improved", 1, "analytic").key(code)
    assert t.key(code) != t.key("other code")
    src = (ROOT / "repro" / "scenarios" / "paper-5.1.toml").read_text()
    path = tmp_path / "s.toml"
    path.write_text(src)
    k1 = Task(str(path)).key(code)
    path.write_text(src.replace("radius = 0.25", "radius = 0.24"))
    assert Task(str(path)).key(code) != k1


def test_second_run_plans_nothing(tmp_path, monkeypatch):
    tasks = [Task("paper-5.1", "improved", 0, "analytic")]
    first = ensure_results(tasks, tmp_path, workers=1, progress=False)
    import repro.experiments as ex

    def boom(*_):
        raise AssertionError("re-planned a cached task")

    monkeypatch.setattr(ex, "_run_task", boom)
    assert ensure_results(tasks, tmp_path, workers=1, progress=False) == first


def test_results_are_the_same_with_two_workers(tmp_path):
    tasks = [Task("paper-5.1", "improved", s, "analytic") for s in range(3)]
    one = ensure_results(tasks, tmp_path / "a", workers=1, progress=False)
    two = ensure_results(tasks, tmp_path / "b", workers=2, progress=False)
    strip = [{k: v for k, v in r.items() if k != "timing"} for r in one + two]
    assert strip[:3] == strip[3:]


@settings(max_examples=8, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(1, 4))
def test_generator_output_satisfies_its_constraints(seed, n):
    s = GeneratorSettings()
    sc, q_goal = generate(n, np.random.default_rng(seed), "t", s)
    assert len(sc.balls) == n
    assert satisfies(sc, q_goal, s, PlannerParams()) == []
    from repro.kinematics import wrist_centre

    assert_allclose(wrist_centre(q_goal), sc.goal, atol=1e-4)


def test_committed_scenario_sets_are_the_generators_output(tmp_path):
    for table in TABLE_SETS:
        paths = write_set(tmp_path / table, table, 6, 2020)
        for p in paths:
            committed = ROOT / "scenarios" / table / p.name
            assert committed.read_text() == p.read_text(), f"regenerate {committed}"
            sc = load_scenario(str(committed))
            lo, hi = TABLE_SETS[table]
            assert lo <= len(sc.balls) <= hi


def test_scenario_data_lists_the_balls():
    d = scenario_data(load_scenario("paper-5.2"))
    assert len(d["balls"]) == 3 and d["goal"] == [0.30, -0.15, 0.72]
    assert copy.deepcopy(d) == d


def test_cli_scenarios_is_deterministic_and_rejects_bad_targets(tmp_path, capsys):
    from repro.cli import main

    assert (
        main(
            [
                "scenarios",
                "random",
                "--balls",
                "2",
                "--count",
                "2",
                "--seed",
                "5",
                "--out",
                str(tmp_path / "a"),
            ]
        )
        == 0
    )
    assert (
        main(
            [
                "scenarios",
                "random",
                "--balls",
                "2",
                "--count",
                "2",
                "--seed",
                "5",
                "--out",
                str(tmp_path / "b"),
            ]
        )
        == 0
    )
    a = sorted((tmp_path / "a").iterdir())
    b = sorted((tmp_path / "b").iterdir())
    assert [p.read_bytes() for p in a] == [p.read_bytes() for p in b] and len(a) == 2
    assert main(["scenarios", "random", "--out", str(tmp_path)]) == 2
    assert main(["figures", "fig99", "--results", str(tmp_path / "r")]) == 2
    assert "unknown target 'fig99'" in capsys.readouterr().err


def test_reproduce_includes_animations_and_skips_unchanged(tmp_path, monkeypatch):
    from repro import reproduce
    from repro.cli import main

    calls = []

    def fake_animate(result, out, **kw):
        calls.append(out)
        Path(out).parent.mkdir(parents=True, exist_ok=True)
        Path(out).write_bytes(b"GIF89a")
        return Path(out)

    monkeypatch.setattr("repro.animate.animate", fake_animate)
    ctx = reproduce.Context(
        results=tmp_path / "r",
        figures=tmp_path / "f",
        backend="analytic",
        workers=1,
        progress=False,
    )
    assert len(reproduce.build_animations(ctx)) == 2 and len(calls) == 2
    assert reproduce.build_animations(ctx) == [] and len(calls) == 2  # unchanged: skipped
    monkeypatch.setattr(reproduce, "TARGETS", {**reproduce.TARGETS})
    seen = []
    for name in list(reproduce.TARGETS):
        reproduce.TARGETS[name] = lambda ctx, n=name: seen.append(n) or []
    assert main(["reproduce", "--results", str(tmp_path / "r"), "--out", str(tmp_path / "f")]) == 0
    assert "animations" in seen and seen[-1] == "report" and "fig14" in seen and "table7" in seen
