"""The verdicts: their statistics, their rules on runs whose answer is known, the file and
its renderings, and the committed verdict scenarios."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass

import pytest

from repro.paper.config import FAMILY_NAMES, PaperConfig
from repro.paper.verdicts.abstract import abstract
from repro.paper.verdicts.draw import read_verdicts, write_verdicts
from repro.paper.verdicts.judge import (
    ABOVE,
    BELOW,
    HOLDS,
    NOT_REPRODUCED,
    NOT_SHOWN,
    REPRODUCED,
    REVERSED,
    WITHIN,
    adjust,
    claim_verdicts,
    published,
)
from repro.paper.verdicts.render import BEGIN, END, readme_block, update_readme
from repro.paper.verdicts.runs import (
    ABLATIONS,
    ARMS,
    COMPARISONS,
    PUBLISHED_READINGS,
    READINGS,
    ensure_verdict_scenarios,
    verdict_files,
)
from repro.studies.stats import cluster_bootstrap, holm, percentile_of, sign_test

KEYS = set(
    "section claim metric reading family n_seeds n_scenarios paper estimate ci percentile "
    "estimand method verdict why".split()
)
TEST_KEYS = {"p_raw", "p_adjusted", "adjustment", "size", "distinct_readings", "sign"}


@dataclass
class Run:
    success: bool = True
    s_sum: int = 60
    dtheta_sum: float = 4.0
    dx_sum: float = 1.3
    extreme_points: tuple = ()
    goal_tolerance: float = 0.03


def test_cluster_bootstrap_weighs_each_cluster_once_and_is_seeded():
    est, lo, hi = cluster_bootstrap([[1.0, 1.0, 1.0, 1.0], [0.0]])
    assert est == 0.5 and lo == 0.0 and hi == 1.0
    a = cluster_bootstrap([[x] for x in range(20)])
    assert a == cluster_bootstrap([[x] for x in range(20)])
    assert a[1] < 9.5 < a[2] and a[0] == 9.5
    assert all(math.isnan(v) for v in cluster_bootstrap([]))


def test_sign_test_and_percentile_with_ties_within_the_printed_precision():
    assert sign_test([1, 2, 3, 0, 4, 5, 6, 7, 8]) == (8, 0, pytest.approx(2 / 256))
    assert sign_test([0, 0]) == (0, 0, 1.0)
    assert percentile_of([1, 2, 3, 4], 0) == 0 and percentile_of([1, 2, 3, 4], 5) == 100
    assert percentile_of([1, 2, 2, 3], 2) == 50
    # 133 lambda = 4.178318... is printed 4.1783: a tie, not a value above it
    runs = [4.0] * 10 + [133 * 0.01 * math.pi] * 4 + [4.3] * 6
    assert percentile_of(runs, 4.1783) == 50.0  # counted as above the paper's
    assert percentile_of(runs, 4.1783, tol=5e-5) == 60.0  # half of the four ties below


def test_holm_against_a_hand_computation():
    # sorted: 0.005 x 4, 0.01 x 3, 0.03 x 2, 0.04 x 1, each at least the one before
    assert holm([0.01, 0.04, 0.03, 0.005]) == pytest.approx([0.03, 0.06, 0.06, 0.02])
    assert holm([0.9, 0.8]) == [1.0, 1.0]
    assert holm([]) == []


def _scenarios(n, imp, base, balls=2, seeds=10):
    """n scenarios of ``balls`` balls, each with (improved, baseline) runs over seeds."""
    return [(balls, [(imp(i, s), base(i, s)) for s in range(seeds)]) for i in range(n)]


def _judged(family, reading, scenarios):
    return {v["claim"]: v for v in adjust(claim_verdicts(family, reading, scenarios))}


def test_a_planner_that_never_traps_against_one_that_always_does_holds():
    good = lambda i, s: Run(s_sum=50, dtheta_sum=3.0, dx_sum=1.0)  # noqa: E731
    bad = lambda i, s: Run(s_sum=100 + i, dtheta_sum=6.0, dx_sum=2.0, extreme_points=(9,))  # noqa: E731
    vs = _judged("paper-like", READINGS[0], _scenarios(40, good, bad))
    ext = vs["fewer extreme points"]
    assert ext["verdict"] == HOLDS and ext["estimate"] == 100.0 and ext["size"] == BELOW
    assert vs["fewer failures"]["verdict"] == NOT_SHOWN  # nobody failed
    steps = vs["fewer steps"]  # the paper's estimand: 1 - 50 / (100 + i) over scenarios i
    expected = 100 * (1 - sum(50 / (100 + i) for i in range(40)) / 40)
    assert steps["verdict"] == HOLDS and steps["estimate"] == pytest.approx(expected)
    assert steps["ci"][0] > 45 and steps["n_dropped"] == 0 and steps["n_pairs"] == 400
    c = steps["composite"]  # always better; every pair both solved
    assert c["estimate"] == 1.0 and c["parts"]["both solved"]["estimate"] == 1.0
    assert c["parts"]["one failed"]["estimate"] == 0.0
    assert steps["untrapped"]["n_pairs"] == 0  # the baseline is always trapped
    assert vs["smaller angle change"]["estimate"] == pytest.approx(50.0)
    for v in vs.values():
        assert KEYS | TEST_KEYS <= set(v) and v["family"] == "paper-like"
        assert v["n_seeds"] == 10 and v["reading"] == {}
        assert v["p_adjusted"] >= v["p_raw"] and "Holm" in v["adjustment"]


def test_failures_count_against_the_planner_that_fails():
    """The referee's case: the improved planner fails most scenarios the baseline solves,
    and is better where both solve: the paper's estimand (both solved) favours it and
    holds, with the dropped pairs counted; the composite that keeps every run is negative,
    all of it from the failures, which the failure claim judges once."""
    imp = lambda i, s: Run(success=i % 4 == 0, s_sum=40)  # noqa: E731
    base = lambda i, s: Run(s_sum=60)  # noqa: E731
    vs = _judged("paper-like", READINGS[5], _scenarios(40, imp, base))
    steps = vs["fewer steps"]
    assert steps["verdict"] == HOLDS and steps["estimate"] == pytest.approx(100 / 3)
    assert steps["n_dropped"] == 300 and steps["n_scenarios"] == 10
    c = steps["composite"]
    assert c["estimate"] == pytest.approx(0.25 - 0.75)
    assert c["parts"]["one failed"]["estimate"] == pytest.approx(-0.75)
    assert c["parts"]["both solved"]["estimate"] == pytest.approx(0.25)
    # 33.3 [33.3, 33.3] against the paper's 27.37 with its own uncertainty: compatible
    assert steps["size"] == WITHIN and 0 < steps["size_z"] < 1.96
    assert vs["fewer failures"]["verdict"] == REVERSED


def test_an_interval_above_zero_is_not_enough_without_the_adjusted_test():
    better = lambda i, s: Run(s_sum=50)  # noqa: E731
    worse = lambda i, s: Run(s_sum=60)  # noqa: E731
    vs = _judged("head-on", READINGS[1], _scenarios(5, better, worse))  # sign p = 1/16
    steps = vs["fewer steps"]
    assert steps["ci"][0] > 0 and steps["p_raw"] == pytest.approx(0.0625)
    assert steps["verdict"] == NOT_SHOWN and "adjusted sign test" in steps["why"]
    assert steps["reading"] == {"selection": "eq17"}


def test_identical_readings_are_one_test_and_the_family_is_corrected():
    good = lambda i, s: Run(s_sum=50)  # noqa: E731
    bad = lambda i, s: Run(s_sum=60, extreme_points=(3,))  # noqa: E731
    data = _scenarios(12, good, bad)
    vs = claim_verdicts("paper-like", READINGS[0], data)
    vs += claim_verdicts("paper-like", READINGS[6], data)  # the same runs
    other = _scenarios(12, good, lambda i, s: Run(s_sum=50 + s % 2))
    vs += claim_verdicts("paper-like", READINGS[3], other)
    adjust(vs)
    ext = [v for v in vs if v["claim"] == "fewer extreme points"]
    assert ext[0]["distinct_readings"] == ["defaults", "BQGA on the lattice"]
    assert ext[2]["distinct_readings"] == ["b = 0.5"]
    distinct = {(v["claim"], v["behaviour"]) for v in vs}
    m = len(distinct)
    assert "over the " + str(m) + " distinct" in ext[0]["adjustment"]
    p = ext[0]["p_raw"]
    assert ext[0]["p_adjusted"] == pytest.approx(min(1.0, m * p))  # the smallest p


def test_size_says_where_the_paper_lies():
    from repro.paper.verdicts.judge import size_of

    assert size_of(27.78, 10.0, 40.0) == WITHIN
    assert size_of(27.78, 30.0, 40.0) == BELOW
    assert size_of(27.78, 0.0, 20.0) == ABOVE
    assert size_of(None, 0.0, 1.0) is None and size_of(1.0, math.nan, 1.0) is None


def test_size_is_judged_against_the_papers_own_uncertainty():
    """The paper's figures come from 18 scenarios: resampled, the failure figure's 22.22 %
    spans about [6, 44]; our +10 [+4, +15] is compatible with it, +66 [+54, +78] extreme
    points is not.  The printed path figures are not those of the paper's own tables."""
    from repro.paper import data
    from repro.paper.headline import paper_uncertainty
    from repro.paper.verdicts.judge import size_against_paper

    u = paper_uncertainty(data.TABLES)
    assert u["failure"]["recomputed"] == pytest.approx(400 / 18)
    assert 4 < u["failure"]["lo"] < 8 and 40 < u["failure"]["hi"] < 48
    assert u["steps"]["recomputed"] == pytest.approx(27.63, abs=0.01) != data.HEADLINE["steps"]
    fail = size_against_paper("failure", 10.0, 4.0, 15.0)
    assert fail["size"] == WITHIN and fail["size_z"] == pytest.approx(-1.2, abs=0.1)
    ext = size_against_paper("extreme", 66.0, 54.0, 78.0)
    assert ext["size"] == BELOW and ext["size_z"] > 1.96
    assert size_against_paper("extreme", 0.0, -1.0, 1.0)["size"] == ABOVE
    assert size_against_paper("steps", math.nan, math.nan, math.nan)["size"] is None


def test_a_published_outcome_is_shared_only_by_a_run_that_succeeds_with_exactly_it():
    """Sec. 5.2's jump-outs at steps 21 and 24, then a success: a failed run with them,
    or a run with another extreme point beside them, does not share it; and mostly failed
    runs reproduce no outcome."""
    runs = [Run(success=False, extreme_points=(21, 24))] * 60
    runs += [Run(extreme_points=(21, 24, 30))] * 30 + [Run(extreme_points=(21, 24))] * 10
    vs = {v["claim"]: v for v in published("5.2", runs)}
    at = vs["Sec. 5.2: jump-outs at steps 21, 24"]
    assert at["share_as_paper"] == pytest.approx(0.10) and at["share_with"] == pytest.approx(0.7)
    assert at["verdict"] == NOT_REPRODUCED and "60% of the runs failed" in at["why"]
    some = runs[60:] + [Run()] * 60  # 10 % with exactly them, none failed
    at = {v["claim"]: v for v in published("5.2", some)}["Sec. 5.2: jump-outs at steps 21, 24"]
    assert at["verdict"] == REPRODUCED and at["estimate"] == pytest.approx(0.10)
    none = [Run(success=False)] * 40 + [Run()] * 60  # Sec. 5.1: no jump-out, and a success
    v = {v["claim"]: v for v in published("5.1", none)}["Sec. 5.1: any jump-out"]
    assert v["share_as_paper"] == pytest.approx(0.6) and v["verdict"] == REPRODUCED


def test_published_numbers_are_judged_with_their_precision_and_failures():
    runs = [Run(s_sum=50 + i % 11, dtheta_sum=4.0 + 0.01 * i, dx_sum=1.2) for i in range(100)]
    vs = {v["claim"]: v for v in published("5.1", runs)}
    s = vs["Sec. 5.1's published s_sum"]  # the paper's 52 lies inside 50-60
    assert s["verdict"] == REPRODUCED and 0 < s["percentile"] < 100 and s["n_seeds"] == 100
    x = vs["Sec. 5.1's published dx_sum"]  # 1.2232 above every one of ours
    assert x["verdict"] == NOT_REPRODUCED and x["percentile"] == 100
    assert x["verdict_with_slack"] == REPRODUCED  # within the goal tolerance's 3 cm
    assert s["joint"] == NOT_REPRODUCED  # not all three
    none = vs["Sec. 5.1: any jump-out"]  # the paper had none, nor do we
    assert none["verdict"] == REPRODUCED and none["paper"] == 0.0
    vs52 = {v["claim"]: v for v in published("5.2", runs)}
    assert vs52["Sec. 5.2: jump-outs at steps 21, 24"]["verdict"] == NOT_REPRODUCED
    # s_sum 52.4 would print as 52; a run at 51.6 as 52 too: the tolerance decides
    near = [Run(s_sum=52.6 + 0.01 * i, dtheta_sum=4.1783, dx_sum=1.2232) for i in range(40)]
    v = {v["claim"]: v for v in published("5.1", near)}
    assert v["Sec. 5.1's published s_sum"]["verdict"] == NOT_REPRODUCED
    near = [Run(s_sum=52.4 + 0.01 * i, dtheta_sum=4.1783, dx_sum=1.2232) for i in range(40)]
    v = {v["claim"]: v for v in published("5.1", near)}
    assert v["Sec. 5.1's published s_sum"]["verdict"] == REPRODUCED
    assert v["Sec. 5.1's published s_sum"]["joint"] == REPRODUCED


def test_mostly_failed_runs_reproduce_nothing():
    runs = [Run(success=i < 30, s_sum=52, dtheta_sum=4.1783, dx_sum=1.2232) for i in range(100)]
    vs = [v for v in published("5.1", runs, "no virtual target") if "tolerance" in v]
    assert all(v["verdict"] == NOT_REPRODUCED and "70% of the runs failed" in v["why"] for v in vs)
    assert all(v["failure_share"] == 0.7 and v["reading_name"] == "no virtual target" for v in vs)


def test_the_runs_plan_every_arm_once_and_every_comparison_has_its_arms():
    assert len(ARMS) == len(set(ARMS))
    for r in COMPARISONS:
        assert all(a in ARMS for a in r.arms) and r.arms[0] != r.arms[1]
    assert {r.section for r in ABLATIONS} == {"4.2.1", "4.2.2", "4.2.3", "4.2.4"}
    assert len(PUBLISHED_READINGS) >= 7
    assert len({tuple(sorted(o.items())) for _, o in PUBLISHED_READINGS}) == len(PUBLISHED_READINGS)


def test_the_file_round_trips_and_the_readme_names_every_reversed_verdict(tmp_path):
    vs = published("5.1", [Run(s_sum=52 + i % 3) for i in range(100)])
    good = lambda i, s: Run(s_sum=50)  # noqa: E731
    fails = lambda i, s: Run(success=False)  # noqa: E731
    for fam in FAMILY_NAMES:
        for r in COMPARISONS:
            bad = r.name == "eq17 selection" and fam == "head-on"
            data = _scenarios(30, fails if bad else good, good)
            vs += claim_verdicts(fam, r, data)
    write_verdicts(tmp_path, adjust(vs))
    back = read_verdicts(tmp_path)
    assert len(back) == len(vs) and json.loads(json.dumps(back)) == back
    readme = tmp_path / "README.md"
    readme.write_text(f"# x\n\n{BEGIN}\nSTALE TEXT\n{END}\n\nkept\n")
    assert update_readme(readme, back) == readme
    text = readme.read_text()
    assert "STALE TEXT" not in text and text.endswith("\n\nkept\n")
    assert "\n".join(readme_block(back)) in text
    assert "Over all readings: holds in 0 of" in text
    assert "**reversed** under eq17 selection on head-on" in text
    published_ = published("5.2", [Run(s_sum=70) for i in range(100)])
    lines = abstract(back + published_, "no reading takes every step")
    assert len([x for x in lines[1:] if x]) <= 15 and lines[0] == "## Abstract"  # 15 lines
    text = "\n".join(lines)
    assert "[¬Re] Sec. 5.2" in text and "[¬Re] Table 4**: no reading takes every step" in text
    assert "Reversed** (the baseline better, significantly) under: eq17 selection" in text
    assert update_readme(tmp_path / "missing.md", back) is None


@pytest.mark.slow
def test_the_committed_verdict_scenarios_are_regenerated_byte_for_byte(tmp_path):
    committed = PaperConfig()
    fresh = PaperConfig(scenarios=tmp_path)
    written = ensure_verdict_scenarios(fresh)
    assert len(written) == len(FAMILY_NAMES) * 100
    for fam in FAMILY_NAMES:
        pairs = zip(verdict_files(fresh, fam), verdict_files(committed, fam), strict=True)
        for mine, theirs in pairs:
            assert mine.read_bytes() == theirs.read_bytes(), theirs
    assert ensure_verdict_scenarios(fresh) == []  # existing files are left alone


def test_the_committed_verdicts_meet_their_own_rules():
    """``figures/verdicts.json`` as ``make reproduce`` left it: every Sec. 5.3 verdict
    names its estimand, its seeds, its raw and adjusted p with the rule, the paper's size
    and the readings it stands for, and no "holds" has an adjusted p above the level."""
    verdicts = read_verdicts(PaperConfig().figures)
    tests = [v for v in verdicts if v["section"] == "5.3"]
    assert tests and {v["kind"] for v in tests} == {"reading", "ablation"}
    for v in tests:
        assert TEST_KEYS | {"estimand"} <= set(v), v["claim"]
        assert v["n_seeds"] >= 10 and "Holm" in v["adjustment"]
        assert v["p_adjusted"] >= v["p_raw"]
        if v["verdict"] in (HOLDS, REVERSED):
            assert v["p_adjusted"] <= 0.05
        if v["kind"] == "reading":
            assert v["size"] in (WITHIN, ABOVE, BELOW)
        assert v["reading_name"] in v["distinct_readings"]
    published_ = [v for v in verdicts if v["section"] in ("5.1", "5.2")]
    assert len({v["reading_name"] for v in published_}) >= 7
    assert all("failure_share" in v and "joint" in v for v in published_ if "tolerance" in v)


def test_resources_name_the_machine_and_every_step(tmp_path):
    from repro.paper.resources import disk_use, resources_text, write_resources

    (tmp_path / "r").mkdir()
    (tmp_path / "r" / "a.json").write_text("x" * 2048)
    assert disk_use(tmp_path / "r") == (1, 2048)
    text = resources_text(
        "repro reproduce", 75.0, {"planning": 60.5, "fig02": 1.25}, tmp_path / "r", 2
    )
    assert "1 min 15 s" in text and "| fig02 | 1.2 |" in text and "cores" in text
    assert write_resources(tmp_path, text).read_text() == text
