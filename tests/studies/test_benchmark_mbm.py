"""``repro benchmark-mbm``: its subset, its report section and its errors."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from repro.cli import main
from repro.planners.params import PlannerParams
from repro.runs.record import Record
from repro.studies.benchmark_report import write_markdown
from repro.studies.mbm import SCENES, problem_files
from repro.studies.mbm_report import markdown
from repro.studies.sections import BEGIN, END, kept_block, replace_block

REPRO = [sys.executable, "-m", "repro.cli"]


def test_the_subset_is_the_first_problems_of_each_scene_in_file_order():
    files = problem_files("ur5", 3)
    assert len(files) == 3 * len(SCENES)
    assert [f.name for f in files[:3]] == [f"table_pick-000{i}.toml" for i in (1, 2, 3)]
    assert len(problem_files("panda", 100)) == 700


def test_the_section_replaces_only_itself(tmp_path):
    f = tmp_path / "B.md"
    f.write_text("# Benchmark\n\nkept text\n")
    replace_block(f, f"{BEGIN}\none\n{END}")
    replace_block(f, f"{BEGIN}\ntwo\n{END}")
    text = f.read_text()
    assert text.count(BEGIN) == 1 and "two" in text and "one" not in text
    assert text.startswith("# Benchmark\n\nkept text\n") and kept_block(f).endswith(END)


def _result(planner, scenario, success, checks=100, robot="ur5"):
    """A record of a plan on ``robot``: only what the report reads is set."""
    return Record(
        success=success,
        reason="reached the goal configuration" if success else "failed",
        planner=planner,
        scenario=scenario,
        seed=0,
        backend="exact",
        s_sum=10,
        dtheta_sum=2.0,
        dx_sum=1.0,
        extreme_points=(),
        link_radius=0.0,
        goal_tolerance=0.03,
        final_distance=0.0 if success else 0.5,
        warnings=(),
        params=PlannerParams(),
        checks=checks,
        motion_checks=10,
        joints=None,
        end_points=None,
        min_clearance=0.01,
        timing={"plan_s": 0.1},
        tags={"scene": "box"},
        robot=robot,
        joint_length=5.0,
        tip_travel=1.0,
        dense_valid=True,
        reached_point=success if planner in ("improved", "baseline") else None,
    )


def test_the_report_counts_failures_and_pairs_by_problem():
    rs = []
    for i in range(12):
        rs.append(_result("improved", f"p{i}", i < 3, checks=400))
        rs.append(_result("baseline", f"p{i}", i < 2))
        rs.append(_result("rrtconnect", f"p{i}", True))
    meta = dict(
        command="repro benchmark-mbm",
        machine="m",
        plans=len(rs),
        wall_s=1.0,
        workers=1,
        per_scene=12,
        seeds="0",
        moved=3,
        wrist="goal",
        time_limit=60.0,
    )
    text = markdown(rs, [], meta)
    assert text.startswith(BEGIN) and text.endswith(END)
    assert "| improved | 3/12 = 25%" in text and "| rrtconnect | 12/12 = 100%" in text
    assert "| improved − rrtconnect | success rate | -0.75" in text
    assert "| improved / rrtconnect | checks, 3 both solved | ×4" in text
    assert "p (Holm)" in text and "608 / 608 valid / 700" in text


@pytest.mark.slow
def test_bad_input_is_one_line_and_exit_2(tmp_path):
    for args in (["--robots", "puma560"], ["--per-scene", "0"], ["--planners", "rtt"]):
        p = subprocess.run(REPRO + ["benchmark-mbm", *args], capture_output=True, text=True)
        assert p.returncode == 2 and p.stderr.count("\n") == 1, (args, p.stderr)
        assert "Traceback" not in p.stderr


@pytest.mark.slow
def test_a_small_run_writes_its_section_and_results(tmp_path):
    out, results = tmp_path / "B.md", tmp_path / "r.jsonl"
    out.write_text("# Benchmark\n")
    args = [
        "--robots",
        "ur5",
        "--per-scene",
        "1",
        "--planners",
        "improved,baseline",
        "--out",
        str(out),
        "--results",
        str(results),
        "--summary",
        str(tmp_path / "summary.json"),
        "--no-progress",
        "--workers",
        "1",
    ]
    p = subprocess.run(REPRO + ["benchmark-mbm", *args], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    rows = [json.loads(line) for line in results.read_text().splitlines()]
    assert len(rows) == 7 * 2 * 2  # scenes x planners x the two wrist readings: records only
    assert {r["planner"] for r in rows} == {
        "improved",
        "baseline",
        "improved (wrist at start)",
        "baseline (wrist at start)",
    }
    assert all(r["dense_valid"] for r in rows)
    text = out.read_text()
    assert text.startswith("# Benchmark\n") and "## ur5" in text and "Solved per scene" in text
    assert "Numeric IK (damped least squares)" in text
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["robots"]["ur5"]["improved"]["plans"] == 7


def test_repro_bench_keeps_the_section_when_it_rewrites_the_file(tmp_path):
    f = tmp_path / "B.md"
    f.write_text(f"# old benchmark\n\n{BEGIN}\nthe arms' tables\n{END}\n")
    write_markdown([], f, "repro bench obstacles", 1.0, 1, 0)
    text = f.read_text()
    assert "# old benchmark" not in text and kept_block(f) == f"{BEGIN}\nthe arms' tables\n{END}"


@pytest.mark.parametrize(
    "argv, says",
    [
        (["benchmark-mbm", "--planners", "rrtconnect,RRTConnect"], "'rrtconnect' is given twice"),
        (["benchmark-mbm", "--robots", "ur5,ur5"], "'ur5' is given twice"),
        (["bench", "obstacles", "--robot", "ur5", "--planners", "improved,improved"], "twice"),
    ],
    ids=["alias-twice", "robot-twice", "bench-twice"],
)
def test_a_planner_or_robot_given_twice_is_refused_before_any_plan(capsys, argv, says):
    """benchmark-mbm once planned ``--planners rrtconnect,rrtconnect`` once and counted it
    twice ("14 plans, 2/14" from 7 lines), and bench --robot the same ("20 plans ...
    planned 10")."""
    assert main(argv) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert says in line, line


def test_the_arm_studies_take_ompls_names_for_ours():
    """benchmark-mbm and bench --robot once refused ``RRTConnect`` and ``rrt-connect``,
    which plan, compare and sweep take."""
    from repro.errors import ReproError
    from repro.planners.catalogue import arm_planners

    assert arm_planners(["RRTConnect", "improved"]) == ["rrtconnect", "improved"]
    assert arm_planners(["rrt-connect", "ompl-bkpiece1"]) == ["rrtconnect", "ompl-bkpiece"]
    with pytest.raises(ReproError, match="'rrtconnect' is given twice"):
        arm_planners(["RRTConnect", "rrt-connect"])
