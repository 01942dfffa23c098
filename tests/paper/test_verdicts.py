"""The verdicts: their statistics, their rules on runs whose answer is known, the file and
its renderings, and the committed verdict scenarios."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass

import pytest

from repro.paper.config import FAMILY_NAMES, PaperConfig
from repro.paper.verdicts.draw import read_verdicts, write_verdicts
from repro.paper.verdicts.judge import (
    HOLDS,
    NOT_REPRODUCED,
    NOT_SHOWN,
    REPRODUCED,
    REVERSED,
    claim_verdicts,
    published,
)
from repro.paper.verdicts.render import BEGIN, END, readme_block, update_readme
from repro.paper.verdicts.runs import READINGS, ensure_verdict_scenarios, verdict_files
from repro.studies.stats import cluster_bootstrap, percentile_of, sign_test

KEYS = set(
    "section claim metric reading family n_seeds n_scenarios paper estimate ci percentile "
    "method verdict".split()
)


@dataclass
class Run:
    success: bool = True
    s_sum: int = 60
    dtheta_sum: float = 4.0
    dx_sum: float = 1.3
    extreme_points: tuple = ()


def test_cluster_bootstrap_weighs_each_cluster_once_and_is_seeded():
    est, lo, hi = cluster_bootstrap([[1.0, 1.0, 1.0, 1.0], [0.0]])
    assert est == 0.5 and lo == 0.0 and hi == 1.0
    a = cluster_bootstrap([[x] for x in range(20)])
    assert a == cluster_bootstrap([[x] for x in range(20)])
    assert a[1] < 9.5 < a[2] and a[0] == 9.5
    assert all(math.isnan(v) for v in cluster_bootstrap([]))


def test_sign_test_and_percentile():
    assert sign_test([1, 2, 3, 0, 4, 5, 6, 7, 8]) == (8, 0, pytest.approx(2 / 256))
    assert sign_test([0, 0]) == (0, 0, 1.0)
    assert percentile_of([1, 2, 3, 4], 0) == 0 and percentile_of([1, 2, 3, 4], 5) == 100
    assert percentile_of([1, 2, 2, 3], 2) == 50


def _pairs(n, imp, base, balls=2):
    return [(balls, imp(i), base(i)) for i in range(n)]


def _by_claim(vs):
    return {v["claim"]: v for v in vs}


def test_a_planner_that_never_traps_against_one_that_always_does_holds():
    good = lambda i: Run(s_sum=50, dtheta_sum=3.0, dx_sum=1.0)  # noqa: E731
    bad = lambda i: Run(s_sum=100 + i, dtheta_sum=6.0, dx_sum=2.0, extreme_points=(9,))  # noqa: E731
    vs = _by_claim(claim_verdicts("paper-like", READINGS[0], _pairs(40, good, bad)))
    assert vs["fewer extreme points"]["verdict"] == HOLDS
    assert vs["fewer extreme points"]["estimate"] == 100.0
    assert vs["fewer failures"]["verdict"] == NOT_SHOWN  # nobody failed
    assert vs["fewer steps"]["verdict"] == HOLDS and vs["fewer steps"]["ci"][0] > 45
    assert vs["smaller angle change"]["estimate"] == pytest.approx(50.0)
    for v in vs.values():
        assert KEYS <= set(v) and v["family"] == "paper-like" and v["reading"] == {}


def test_the_reversed_and_the_dropped_are_reported():
    pairs = _pairs(30, lambda i: Run(success=i % 3 != 0, s_sum=90), lambda i: Run(s_sum=60))
    pairs += _pairs(10, lambda i: Run(), lambda i: Run(), balls=1)  # not in the reductions
    vs = _by_claim(claim_verdicts("head-on", READINGS[1], pairs))
    assert vs["fewer failures"]["verdict"] == REVERSED
    steps = vs["fewer steps"]
    assert steps["verdict"] == REVERSED and steps["n_dropped"] == 10
    assert steps["n_scenarios"] == 20 and "10 scenarios not solved" in steps["method"]
    assert vs["fewer failures"]["reading"] == {"selection": "eq17"}


def test_published_numbers_are_judged_by_the_central_95_percent():
    runs = [Run(s_sum=50 + i % 11, dtheta_sum=4.0 + 0.01 * i, dx_sum=1.2) for i in range(100)]
    vs = {v["claim"]: v for v in published("5.1", runs)}
    s = vs["Sec. 5.1's published s_sum"]  # the paper's 52 lies inside 50-60
    assert s["verdict"] == REPRODUCED and 0 < s["percentile"] < 100 and s["n_seeds"] == 100
    x = vs["Sec. 5.1's published dx_sum"]  # 1.2232 above every one of ours
    assert x["verdict"] == NOT_REPRODUCED and x["percentile"] == 100
    none = vs["Sec. 5.1: any jump-out"]  # the paper had none, nor do we
    assert none["verdict"] == REPRODUCED and none["paper"] == 0.0
    vs52 = {v["claim"]: v for v in published("5.2", runs)}
    assert vs52["Sec. 5.2: jump-outs at steps 21, 24"]["verdict"] == NOT_REPRODUCED


def test_the_file_round_trips_and_the_readme_block_is_rewritten(tmp_path):
    vs = published("5.1", [Run(s_sum=52 + i % 3) for i in range(100)])
    for fam in FAMILY_NAMES:
        for r in READINGS:
            vs += claim_verdicts(fam, r, _pairs(10, lambda i: Run(), lambda i: Run()))
    write_verdicts(tmp_path, vs)
    back = read_verdicts(tmp_path)
    assert len(back) == len(vs) and json.loads(json.dumps(back)) == back
    readme = tmp_path / "README.md"
    readme.write_text(f"# x\n\n{BEGIN}\nSTALE TEXT\n{END}\n\nkept\n")
    assert update_readme(readme, back) == readme
    text = readme.read_text()
    assert "STALE TEXT" not in text and text.endswith("\n\nkept\n")
    assert "\n".join(readme_block(back)) in text
    assert "fewer failures: holds in 0 of" in text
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
