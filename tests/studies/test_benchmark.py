import dataclasses

import pytest
from numpy.testing import assert_allclose

from repro.runs.execute import execute
from repro.runs.store import ResultLines
from repro.studies.benchmark import gap, optima, paired, suite_tasks
from repro.studies.benchmark_figures import write_figures
from repro.studies.benchmark_report import write_markdown
from repro.studies.stats import t_interval, wilson


def test_wilson_and_t_interval():
    assert_allclose(wilson(5, 10), (0.5, 0.2366, 0.7634), atol=1e-4)
    p, lo, hi = wilson(0, 10)
    assert p == 0 and lo == 0 and abs(hi - 0.2775) < 1e-4
    p, lo, hi = wilson(10, 10)
    assert p == 1 and abs(hi - 1) < 1e-12 and abs(lo - 0.7225) < 1e-4
    m, lo, hi = t_interval([1.0, 2.0, 3.0])
    assert m == 2.0 and abs(hi - m - 2.4841) < 1e-3


@pytest.mark.slow
def test_benchmark_outputs_on_a_small_suite(tmp_path):
    pytest.importorskip("ompl")
    ts = suite_tasks(2, seed=3, counts=(1, 2), rrt={"ompl_iterations": 2000})
    records = execute(ts, ResultLines(tmp_path / "b.jsonl"), workers=2, progress=False)
    md = write_markdown(records, tmp_path / "B.md", "repro bench test", 1.0, 2, len(ts))
    text = md.read_text()
    assert "Wilson" in text and "| rrtconnect-simplify |" in text and "improved − baseline" in text
    for p in write_figures(records, tmp_path):
        assert p.stat().st_size > 1000
    d = paired(records, "improved", "rrtconnect", "dx_sum", 1)
    assert len(d) <= 4  # two scenarios of one ball in each family
    assert "# Family `head-on`" in text and "# Family `paper-like`" in text
    assert "| pair | balls | n | dropped |" in text and "min clearance [mm]" in text
    assert {r.tags["family"] for r in records} == {"head-on", "paper-like"}
    assert "| ompl-bitstar |" in text and "Success against a budget" in text
    assert all(r.checks > 0 for r in records)
    assert "Δθ gap to the optimum" in text and "## improved-complete against its goals" in text
    best = optima(records)
    assert len(best) == 8  # every scenario has its lattice optimum
    for r in records:
        if r.success and r.planner in ("improved", "baseline"):
            assert gap(r, best) >= -1e-9  # no lattice plan beats the lattice optimum


@pytest.mark.slow
def test_the_benchmark_tables_list_every_planner_that_ran(tmp_path):
    ts = suite_tasks(1, seed=3, counts=(1,), planners=("improved", "baseline"))
    records = execute(ts, ResultLines(tmp_path / "b.jsonl"), workers=1, progress=False)
    toy = [dataclasses.replace(r, planner="toy") for r in records if r.planner == "baseline"]
    md = write_markdown([*records, *toy], tmp_path / "B.md", "repro bench test", 1.0, 1, 0)
    text = md.read_text()
    per_count = text.split("### 1 ball")[1].split("## Paired")[0]
    assert "| toy | " in per_count and "| baseline | " in per_count
    assert "| improved − toy | 1 | 1 | 0 |" in text and "| toy | 1/1 = 100%" in text
    for p in write_figures([*records, *toy], tmp_path):
        assert p.stat().st_size > 1000


def test_solved_within_counts_successes_at_or_below_the_budget():
    from repro.studies.benchmark import solved_within

    class R:
        def __init__(self, ok, t):
            self.success, self.timing = ok, {"plan_s": t}

    rs = [R(True, 0.01), R(True, 0.1), R(False, 0.001), R(True, 1.0)]
    assert solved_within(rs, "plan_s", (0.001, 0.01, 0.5, 1.0)) == [0.0, 0.25, 0.5, 0.75]


@pytest.mark.slow
def test_sweep_cli_heatmap_and_errors(tmp_path, capsys):
    from repro.cli import main

    out = tmp_path / "s.jsonl"
    argv = [
        "sweep",
        "paper-5.1",
        "--param",
        "b=0.5,1.0",
        "--param",
        "selection=min_force,eq17",
        "--seeds",
        "0-1",
        "--out",
        str(out),
        "--figure",
        str(tmp_path / "h"),
        "--markdown",
        str(tmp_path / "h.md"),
        "--workers",
        "1",
        "--no-progress",
    ]
    assert main(argv) == 0
    assert len(out.read_text().splitlines()) == 8
    assert (tmp_path / "h.png").stat().st_size > 1000
    md = (tmp_path / "h.md").read_text()
    assert "| b | selection=min_force | selection=eq17 |" in md
    assert "| 0.5 | 100% [34, 100] | 100% [34, 100] |" in md
    assert main(["sweep", "paper-5.1", "--param", "bb=1", "--out", str(out)]) == 2
    assert main(["sweep", "paper-5.1", "--param", "b=x", "--out", str(out)]) == 2
    capsys.readouterr()
    twice = ["sweep", "paper-5.1", "--planner", "improved", "--planner", "baseline"]
    with pytest.raises(SystemExit) as stop:
        main([*twice, "--out", str(out)])
    err = capsys.readouterr().err
    assert stop.value.code == 2 and "--planner given twice" in err and "repro compare" in err
    plain = tmp_path / "plain.jsonl"  # no --param: one setting, the scenario's parameters
    argv = ["sweep", "paper-5.1", "--out", str(plain), "--markdown", str(tmp_path / "p.md")]
    assert main([*argv, "--workers", "1", "--no-progress"]) == 0
    assert len(plain.read_text().splitlines()) == 1
    assert "| defaults | 100% [21, 100] |" in (tmp_path / "p.md").read_text()
