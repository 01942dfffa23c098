from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from repro.errors import ReproError
from repro.robot.kinematics import wrist_centre
from repro.scenarios.families import FAMILIES, PaperLikeSettings
from repro.scenarios.features import features
from repro.scenarios.generator import (
    MAX_BALLS,
    MAX_COUNT,
    TABLE_SETS,
    generate,
    satisfies,
    write_random,
    write_set,
)
from repro.scenarios.load import load_scenario

ROOT = Path(__file__).resolve().parents[2]
FOLDERS = {"paper-like": ROOT / "scenarios", "head-on": ROOT / "scenarios" / "head-on"}


@pytest.mark.parametrize("fam", FAMILIES)
@settings(max_examples=8, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(1, 4))
def test_generator_output_satisfies_its_constraints(fam, seed, n):
    sc, q_goal = generate(n, np.random.default_rng(seed), "t", fam)
    assert len(sc.balls) == n
    assert satisfies(sc, q_goal, fam) == []
    assert_allclose(wrist_centre(q_goal), sc.goal, atol=1e-4)


def test_paper_like_features_lie_in_the_documented_ranges():
    s = PaperLikeSettings()
    for seed in range(40):
        sc, _ = generate(1 + seed % 4, np.random.default_rng(seed), "t", "paper-like")
        f = features(sc)
        assert s.min_goal_distance - 1e-3 <= f.length <= s.max_goal_distance + 1e-3
        assert f.goal_gap >= s.margin - 1e-3
        assert f.through == 0  # the straight line misses every ball
        for r, ratio, along in zip(f.radius, f.ratio, f.along, strict=True):
            assert s.radius_min <= r <= s.radius_max
            assert s.ratio_min - 1e-2 <= ratio <= s.ratio_max + 1e-2
            assert s.along_min - 1e-3 <= along <= s.along_max + 1e-3


def test_the_published_scenarios_lie_in_the_paper_like_ranges():
    """The ranges cover the features of Sec. 5.1 and 5.2 (numbers from the paper's data)."""
    f51, f52 = features(load_scenario("paper-5.1")), features(load_scenario("paper-5.2"))
    assert_allclose([f51.length, f52.length], [0.929, 1.201], atol=1e-3)
    assert_allclose(f51.ratio + f52.ratio, [1.13, 2.21, 1.98, 2.61], atol=1e-2)
    assert_allclose(f51.along + f52.along, [0.49, 0.21, 0.67, 0.17], atol=1e-2)
    s = PaperLikeSettings()
    for f in (f51, f52):
        assert s.min_goal_distance <= f.length <= s.max_goal_distance and f.goal_gap > 0
        assert all(s.ratio_min <= x <= s.ratio_max for x in f.ratio)
        assert all(s.along_min <= x <= s.along_max for x in f.along)
        assert all(s.radius_min <= x <= s.radius_max for x in f.radius)


def test_head_on_sets_put_balls_on_the_straight_line():
    """The head-on family is what the tables used before: the line passes through 16 of
    its 39 balls, in 13 of its 18 scenarios."""
    fs = [features(load_scenario(str(p))) for p in FOLDERS["head-on"].glob("table*/*.toml")]
    assert sum(len(f.ratio) for f in fs) == 39
    assert sum(f.through for f in fs) == 16 and sum(f.through > 0 for f in fs) == 13


@pytest.mark.parametrize("fam", FAMILIES)
def test_committed_scenario_sets_are_the_generators_output(tmp_path, fam):
    for table in TABLE_SETS:
        paths = write_set(tmp_path / table, table, 6, 2020, fam)
        for p in paths:
            committed = FOLDERS[fam] / table / p.name
            assert committed.read_text() == p.read_text(), f"regenerate {committed}"
            sc = load_scenario(str(committed))
            lo, hi = TABLE_SETS[table]
            assert lo <= len(sc.balls) <= hi


def test_cli_scenarios_is_deterministic_and_rejects_bad_targets(tmp_path, capsys):
    from repro.cli import main

    for out in ("a", "b"):
        args = ["scenarios", "random", "--balls", "2", "--count", "2", "--seed", "5"]
        assert main([*args, "--out", str(tmp_path / out)]) == 0
    a = sorted((tmp_path / "a").iterdir())
    b = sorted((tmp_path / "b").iterdir())
    assert [p.read_bytes() for p in a] == [p.read_bytes() for p in b] and len(a) == 2
    assert main(["scenarios", "random", "--out", str(tmp_path)]) == 2
    assert main(["figures", "fig99", "--results", str(tmp_path / "r")]) == 2
    assert "unknown target 'fig99'" in capsys.readouterr().err


@pytest.mark.parametrize(
    "call,message",
    [
        (lambda d: write_set(d, "table5", 0, 1), "--count"),
        (lambda d: write_set(d, "table5", MAX_COUNT + 1, 1), "--count"),
        (lambda d: write_random(d, 0, 1, 1, "r"), "--balls"),
        (lambda d: write_random(d, MAX_BALLS["head-on"] + 1, 1, 1, "r", "head-on"), "--balls"),
        (lambda d: write_random(d, 2, 1, 1, "a/b"), "--prefix"),
        (lambda d: write_random(d, 2, -1, 1, "r"), "--count"),
    ],
)
def test_writers_refuse_counts_outside_the_documented_ranges(call, message, tmp_path):
    with pytest.raises(ReproError, match=message):
        call(tmp_path)
    assert list(tmp_path.iterdir()) == []
