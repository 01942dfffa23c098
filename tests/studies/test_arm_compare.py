"""``repro compare``, ``sweep``, ``bench`` and ``export`` on another arm: the one runner,
its cache, its files, its refusals."""

from __future__ import annotations

import contextlib
import csv
import io
import json
import sqlite3
import subprocess
import sys

import pytest

from repro.cli import main
from repro.studies.mbm import MBM_ROOT
from repro.studies.sections import BEGIN, END, kept_block

BOX = MBM_ROOT / "ur5" / "box"


def repro(*argv):
    return subprocess.run(
        [sys.executable, "-m", "repro.cli", *map(str, argv)], capture_output=True, text=True
    )


def test_a_mix_of_arm_and_puma_scenarios_without_robot_is_refused(tmp_path, capsys):
    box = str(BOX / "box-0001.toml")
    assert main(["compare", box, "paper-5.1", "--out", str(tmp_path / "x")]) == 2
    assert "mix arm scenarios and the PUMA560's" in capsys.readouterr().err
    assert main(["compare", box, box, "--out", str(tmp_path / "x")]) == 2
    assert "given twice" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


@pytest.mark.slow
def test_compare_on_an_arm_writes_its_report(tmp_path):
    specs = [BOX / "box-0001.toml", BOX / "box-0002.toml"]
    p = repro(
        "compare",
        *specs,
        "paper-5.1",
        "--robot",
        "ur5",
        "--planners",
        "baseline,improved",
        "--seeds",
        "0-1",
        "--wrist",
        "goal",
        "--out",
        tmp_path,
        "--no-progress",
    )
    assert p.returncode == 0, p.stderr
    results = tmp_path / "compare.jsonl"
    rows = [json.loads(x) for x in results.read_text().splitlines()]
    assert len(rows) == 3 * 2 * 2 and {r["robot"] for r in rows} == {"ur5"}
    assert all(r["dense_valid"] for r in rows if r["success"])
    text = (tmp_path / "compare.md").read_text()
    assert "| baseline | " in text and "| improved − baseline |" in text
    assert "## Scenario `paper-5.1`" in text and "arm ur5." in text
    before = results.read_bytes()
    again = repro(*p.args[3:])  # the same command: every plan is in the results file
    assert again.returncode == 0, again.stderr
    assert results.read_bytes() == before and "compare:" not in again.stderr


@pytest.mark.slow
def test_sweep_on_an_arm_tabulates_each_setting(tmp_path):
    out, md = tmp_path / "s.jsonl", tmp_path / "s.md"
    p = repro(
        "sweep",
        "paper-5.1",
        "paper-5.2",
        "--robot",
        "iiwa",
        "--planner",
        "baseline",
        "--param",
        "step=0.02,0.0314",
        "--out",
        out,
        "--markdown",
        md,
        "--no-progress",
    )
    assert p.returncode == 0, p.stderr
    rows = [json.loads(x) for x in out.read_text().splitlines()]
    assert sorted(r["overrides"]["step"] for r in rows) == [0.02] * 2 + [0.0314] * 2
    assert {r["robot"] for r in rows} == {"iiwa"} and {r["moved_joints"] for r in rows} == {4}
    assert "step" in md.read_text()


@pytest.mark.slow
@pytest.mark.parametrize(
    "argv, words",
    [
        (
            ["compare", "paper-5.1", "--robot", "ur5", "--backend", "bullet", "--out", "x"],
            "--backend bullet: chooses the PUMA560's collision world",
        ),
        (
            ["compare", "paper-5.1", "--robot", "ur5", "--backend=analytic", "--out", "x"],
            "--backend analytic: chooses the PUMA560's collision world",
        ),
        (
            ["compare", "paper-5.1", "--moved-joints", "2", "--out", "x"],
            "--wrist and --moved-joints are for another arm",
        ),
        (
            ["compare", "paper-5.1", "--robot", "ur5", "--planners", "lattice-astar", "--out", "x"],
            "unknown arm planner",
        ),
        (
            ["compare", str(BOX / "box-0001.toml"), "--robot", "panda", "--out", "x"],
            "must be 7 joint angles",
        ),
    ],
)
def test_bad_arm_requests_are_refused_in_one_line(argv, words, tmp_path):
    p = subprocess.run(
        [sys.executable, "-m", "repro.cli", *argv], capture_output=True, text=True, cwd=tmp_path
    )
    assert p.returncode == 2 and words in p.stderr, p.stderr
    assert p.stderr.count("\n") == 1 and not (tmp_path / "x").exists()


@pytest.mark.slow
def test_arm_runs_export_to_csv_and_to_planner_arenas_database(tmp_path):
    stats = pytest.importorskip("ompl._benchmark_statistics")
    specs = [BOX / "box-0001.toml", BOX / "box-0002.toml"]
    out = tmp_path / "c"
    p = repro(
        "compare",
        *specs,
        "--planners",
        "baseline,rrtconnect",
        "--seeds",
        "0-1",
        "--wrist",
        "goal",
        "--out",
        out,
        "--no-progress",
    )
    assert p.returncode == 0, p.stderr
    results = out / "compare.jsonl"
    rows = [json.loads(x) for x in results.read_text().splitlines()]
    p = repro("export", results, "--csv", tmp_path / "c.csv", "--ompl-log", tmp_path / "logs")
    assert p.returncode == 0, p.stderr
    table = list(csv.DictReader((tmp_path / "c.csv").open()))
    assert len(table) == len(rows) == 2 * 2 * 2
    assert {t["planner"] for t in table} == {"baseline", "rrtconnect"}
    logs = sorted((tmp_path / "logs").glob("*.log"))
    assert [x.name for x in logs] == ["ur5_box-0001.log", "ur5_box-0002.log"]
    db = tmp_path / "arena.db"
    with contextlib.redirect_stdout(io.StringIO()):
        stats.readBenchmarkLog(str(db), [str(x) for x in logs], False)
    con = sqlite3.connect(db)
    assert {n for (n,) in con.execute("SELECT name FROM experiments")} == {
        "ur5/box-0001",
        "ur5/box-0002",
    }
    solved = dict(
        con.execute(
            "SELECT p.name, SUM(r.solved) FROM runs r JOIN plannerConfigs p "
            "ON r.plannerid = p.id GROUP BY p.name"
        )
    )
    for name in ("baseline", "rrtconnect"):
        assert solved[name] == sum(r["success"] for r in rows if r["planner"] == name)


@pytest.mark.slow
def test_bench_on_an_arm_writes_its_own_section_and_keeps_the_others(tmp_path):
    report = tmp_path / "B.md"
    report.write_text(f"# PUMA benchmark\n\n{BEGIN}\nthe MotionBenchMaker tables\n{END}\n")
    p = repro(
        "bench",
        "obstacles",
        "--robot",
        "iiwa",
        "--n",
        "1",
        "--planners",
        "improved,baseline",
        "--report",
        report,
        "--results",
        tmp_path / "r",
        "--figures",
        tmp_path / "f",
        "--no-progress",
    )
    assert p.returncode == 0, p.stderr
    quoted = json.loads((tmp_path / "f" / "bench-arm-iiwa.json").read_text())
    assert set(quoted["families"]) == {"head-on", "paper-like"}
    for rows in quoted["families"].values():
        assert rows["improved"]["plans"] == 5 and -1 <= rows["difference"]["mean"] <= 1
    text = report.read_text()
    assert "the MotionBenchMaker tables" in text and "# PUMA benchmark" in text
    assert (
        "## Family `head-on` on the iiwa" in text and "## Family `paper-like` on the iiwa" in text
    )
    assert "| improved − baseline | success rate |" in text
    rows = [json.loads(x) for x in next((tmp_path / "r").glob("*.jsonl")).read_text().splitlines()]
    assert len(rows) == 2 * 5 * 2 and {r["tags"]["obstacles"] for r in rows} == {1, 2, 3, 4, 5}
    again = repro(
        "bench",
        "obstacles",
        "--robot",
        "iiwa",
        "--n",
        "1",
        "--planners",
        "baseline",
        "--report",
        report,
        "--results",
        tmp_path / "r",
        "--figures",
        tmp_path / "f",
        "--no-progress",
    )
    assert again.returncode == 0, again.stderr
    text = report.read_text()
    assert text.count("# The generated scenarios on the iiwa") == 1 and "| improved |" not in text
    assert kept_block(report).count("<!-- benchmark-") == 4  # two blocks, their markers
