from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from repro.planners.params import PlannerParams
from repro.robot.kinematics import wrist_centre
from repro.scenarios.generator import TABLE_SETS, GeneratorSettings, generate, satisfies, write_set
from repro.scenarios.load import load_scenario

ROOT = Path(__file__).resolve().parents[2]


@settings(max_examples=8, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(1, 4))
def test_generator_output_satisfies_its_constraints(seed, n):
    s = GeneratorSettings()
    sc, q_goal = generate(n, np.random.default_rng(seed), "t", s)
    assert len(sc.balls) == n
    assert satisfies(sc, q_goal, s, PlannerParams()) == []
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
