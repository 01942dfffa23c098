"""Results that cannot mislead: a failed run's sums are never a solution's, s_sum is
compared only where it means the same, numbers are printed to the digits their interval
supports, and every planner of a figure is drawn in a style of its own."""

import subprocess
import sys

import numpy as np
import pytest

import repro
from repro.studies.tables import difference_cell
from repro.viz.style import STYLES, planner_styles


@pytest.fixture(scope="module")
def compared(tmp_path_factory):
    """improved, baseline and RRT-Connect on paper-5.1, seeds 0-2 (baseline fails one)."""
    pytest.importorskip("ompl")
    out = tmp_path_factory.mktemp("compare")
    c = repro.compare("paper-5.1", ["improved", "baseline", "rrtconnect"], range(3), out=out)
    assert any(not r.success for r in c.records)
    return c, out


@pytest.mark.slow
def test_the_csv_export_gives_failed_runs_no_solution_sums(compared, tmp_path):
    """A pandas user once averaged failed runs' sums with the solutions' (3.19 against a
    success median of 5.52)."""
    pandas = pytest.importorskip("pandas")
    c, out = compared
    csv = tmp_path / "c.csv"
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "repro.cli",
            "export",
            str(out / "compare.jsonl"),
            "--csv",
            str(csv),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    assert f"{len(c.records)} plans" in run.stderr
    df = pandas.read_csv(csv)
    assert len(df) == len(c.records)
    failed = df[~df.success]
    assert len(failed) and failed.dtheta_sum_rad.isna().all() and failed.s_sum.isna().all()
    assert failed.travelled_dtheta_sum_rad.notna().all()
    for p in c.planners:
        ok = [r.dtheta_sum for r in c.records if r.planner == p and r.success]
        assert df[df.planner == p].dtheta_sum_rad.mean() == pytest.approx(np.mean(ok), rel=1e-9)
    kinds = df.groupby("planner").steps.first()
    assert kinds["improved"] == "lattice steps" and kinds["rrtconnect"] == "path segments"


def test_s_sum_is_compared_only_between_planners_that_count_alike(compared):
    """compare.md once set RRT-Connect's path segments beside lattice steps."""
    c, out = compared
    md = (out / "compare.md").read_text()
    line = next(x for x in md.splitlines() if x.startswith("| rrtconnect − improved"))
    assert line.split(" | ")[3] == "not comparable"
    baseline = next(x for x in md.splitlines() if x.startswith("| baseline − improved"))
    assert baseline.split(" | ")[3] != "not comparable"
    assert "rrtconnect counts path segments" in md


def test_a_difference_is_printed_to_the_digits_its_interval_supports():
    """compare.md once printed -0.007649 [-0.02716, +0.01186]."""
    assert difference_cell([-0.02, 0.01, -0.005, 0.003, -0.03, 0.0]) == "-0.007 [-0.023, +0.009]"
    assert difference_cell([10, 20, 33, 40]) == "+26 [+4, +47]"
    assert difference_cell([5]) == "–"
    # one difference in every run up to rounding once printed 17 digits of its noise
    x = -1.7663282692413602
    assert difference_cell([x, x + 2e-16, x - 4e-16, x]) == "-1.77 [-1.77, -1.77]"
    assert difference_cell([0, 2.2e-16, -2.2e-16, 0]) == "+0 [-0, +0]"  # one path for both


def test_twenty_planners_get_twenty_styles_each_kept_across_figures():
    """``straight`` and ``rr-straight`` once hashed to one colour, and 13 built-ins on 14
    colours left plug-ins clashing with them."""
    names = [*repro.planner_names()[:13], *(f"plug-in-{k}" for k in range(7))]
    styles = planner_styles(names)
    looks = {(s.colour, s.marker, s.line, s.hatch) for s in styles.values()}
    assert len(looks) == 20 and STYLES >= 100
    bars = {(s.colour, s.hatch) for s in styles.values()}
    assert len(bars) == 20  # bars too: colour, or a hatch beyond the sixteenth
    alone = planner_styles(["rrtconnect"])["rrtconnect"]
    assert alone == styles["rrtconnect"]  # an installed planner keeps its style
    two = planner_styles(["straight", "rr-straight"])
    assert two["straight"] != two["rr-straight"]


def test_the_sweep_shows_each_rate_with_its_interval_and_a_path_metric(monkeypatch, tmp_path):
    """The sweep's heat map once showed success alone, with no interval and no path."""
    from repro.studies import sensitivity

    grid = {"b": [1.0, 1.5]}
    records = repro.sweep("paper-5.1", grid, seeds=range(4))
    md = "\n".join(sensitivity.sweep_markdown(records, grid, "repro sweep ..."))
    assert "| 1.0 | 100% [51, 100] |" in md, md
    drawn = {}
    monkeypatch.setattr(sensitivity, "save", lambda fig, stem: drawn.setdefault("fig", fig) and [])
    sensitivity.write_heatmap(records, grid, tmp_path / "s", "t")
    heat = [ax for ax in drawn["fig"].axes if ax.images]
    assert len(heat) == 2 and "Δθ_sum" in heat[1].get_title()
    texts = [t.get_text() for t in heat[0].texts]
    assert "100%\n[51, 100]" in texts
    medians = [float(t.get_text()) for t in heat[1].texts if t.get_text() != "–"]
    ok = [r.dtheta_sum for r in records if r.success and r.overrides == {"b": 1.0}]
    assert medians[0] == pytest.approx(np.median(ok), rel=1e-2)


@pytest.mark.slow
def test_an_ompl_log_loads_into_planner_arenas_database_with_omplss_reader(compared, tmp_path):
    """Results leave the suite as OMPL benchmark logs: the reader that builds Planner
    Arena's SQLite database (OMPL's own ompl_benchmark_statistics) reads them."""
    import contextlib
    import io
    import sqlite3

    stats = pytest.importorskip("ompl._benchmark_statistics")
    c, out = compared
    log = tmp_path / "c.log"
    argv = [sys.executable, "-m", "repro.cli", "export", str(out / "compare.jsonl")]
    run = subprocess.run([*argv, "--ompl-log", str(log)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    db = tmp_path / "arena.db"
    with contextlib.redirect_stdout(io.StringIO()):
        stats.readBenchmarkLog(str(db), [str(log)], False)
    con = sqlite3.connect(db)
    ((name, runcount, cpu, host),) = con.execute(
        "SELECT name, runcount, cpuinfo, hostname FROM experiments"
    )
    assert name == "paper-5.1" and runcount == 3 and "cores" in cpu
    assert host == c.records[0].machine.replace(", ", "_").replace(" ", "_")  # its CPU
    assert "dates are not recorded" in log.read_text()
    got = dict(
        (p, (n, solved, dtheta))
        for p, n, solved, dtheta in con.execute(
            "SELECT p.name, COUNT(*), SUM(r.solved), AVG(r.dtheta_sum) FROM runs r "
            "JOIN plannerConfigs p ON r.plannerid = p.id GROUP BY p.name"
        )
    )
    for p in c.planners:
        rs = [r for r in c.records if r.planner == p]
        ok = [r.dtheta_sum for r in rs if r.success]
        assert got[p][:2] == (len(rs), len(ok))
        assert got[p][2] == pytest.approx(np.mean(ok), rel=1e-9)  # failures are NULL
    statuses = {v for (v,) in con.execute("SELECT DISTINCT status FROM runs")}
    names = dict(con.execute("SELECT value, description FROM enums WHERE name = 'status'"))
    assert {names[v] for v in statuses} <= {"Exact solution", "Approximate solution", "Timeout"}


def test_every_run_records_its_machine_and_time_limit(compared):
    from repro.machine import machine_line
    from repro.runs.limit import PLUGIN_TIME_LIMIT, effective_limit

    c, _ = compared
    assert {r.machine for r in c.records} == {machine_line()}
    assert {r.time_limit for r in c.records} == {0.0}  # the built-ins: their own budgets
    assert effective_limit("some-plug-in", 0.0) == PLUGIN_TIME_LIMIT
    assert effective_limit("improved", 5.0) == 5.0


@pytest.mark.slow
def test_a_cached_compare_keeps_its_figure_and_a_change_redraws_it(tmp_path):
    """A fully cached compare rerun once spent about 3 s redrawing an unchanged figure."""
    out = tmp_path / "c"
    repro.compare("paper-5.1", ["improved", "baseline"], range(2), out=out)
    png = out / "compare.png"
    first = png.stat().st_mtime_ns
    repro.compare("paper-5.1", ["improved", "baseline"], range(2), out=out)
    assert png.stat().st_mtime_ns == first  # the same records: kept
    repro.compare("paper-5.1", ["baseline", "improved"], range(2), out=out)
    assert png.stat().st_mtime_ns != first  # another order: redrawn
    (out / ".compare.key").write_text("stale\n")
    second = png.stat().st_mtime_ns
    repro.compare("paper-5.1", ["baseline", "improved"], range(2), out=out)
    assert png.stat().st_mtime_ns != second  # a key that does not match: redrawn


def test_no_two_built_in_planners_have_colours_alike():
    """Two planners once got a colour and its light twin (two pinks, two greens): every
    pair of the built-ins' colours is at least 110 apart in the red-mean colour distance
    (0 to about 765), as far as Matplotlib's own ten are from each other."""
    import itertools
    import math

    from matplotlib.colors import to_rgb

    def distance(a: str, b: str) -> float:
        (r1, g1, b1), (r2, g2, b2) = ([255 * x for x in to_rgb(c)] for c in (a, b))
        rm = (r1 + r2) / 2
        red, green, blue = (r1 - r2) ** 2, (g1 - g2) ** 2, (b1 - b2) ** 2
        return math.sqrt((2 + rm / 256) * red + 4 * green + (2 + (255 - rm) / 256) * blue)

    styles = planner_styles(repro.planner_names())
    colours = [s.colour for s in styles.values()]
    assert len(colours) >= 15
    worst = min(distance(a, b) for a, b in itertools.combinations(colours, 2))
    assert worst >= 110, worst
