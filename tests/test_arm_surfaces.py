"""Every surface on every arm: on a MotionBenchMaker problem of the UR5 and of the Panda,
``repro.plan`` gives the plan ``repro plan`` writes, and ``repro show``, ``repro export``
(CSV and OMPL log) and ``repro check`` read it or its scenario as they do the PUMA560's."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

import repro
from repro.cli import main
from repro.planners.extras import ompl_installed
from repro.studies.mbm import MBM_ROOT

ARMS = {"ur5": 6, "panda": 7}
"""The arms and their joints."""


def problem(arm: str) -> str:
    return str(MBM_ROOT / arm / "box" / "box-0001.toml")


@pytest.fixture(scope="module", params=sorted(ARMS))
def planned(request, tmp_path_factory):
    """``repro plan`` of the baseline on the arm's box-0001, written to a plan file: the
    arm, the file and the file's record."""
    arm = request.param
    out = tmp_path_factory.mktemp(arm) / "plan.json"
    # seed 0: the box traps the baseline on the UR5, and on the Panda its wrist's first
    # move is not free; a failed plan is written as a success is
    assert main(["plan", problem(arm), "--planner", "baseline", "--out", str(out)]) == 1
    return arm, out, json.loads(out.read_text())


@pytest.mark.slow
def test_the_plan_file_is_the_arms(planned):
    arm, _, rec = planned
    assert rec["robot"] == arm and rec["dense_valid"] is not None
    assert {len(q) for q in rec["joints"]} == {ARMS[arm]}
    assert rec["scenario_data"]["robot"] == arm


@pytest.mark.slow
def test_the_api_plans_what_repro_plan_writes(planned):
    arm, _, rec = planned
    r = repro.plan(problem(arm), planner="baseline")
    assert r.robot == arm and r.success == rec["success"] and r.reason == rec["reason"]
    assert np.array_equal(r.joints, np.asarray(rec["joints"]))
    assert (r.checks, r.joint_length, r.tip_travel) == (
        rec["checks"],
        rec["joint_length"],
        rec["tip_travel"],
    )


@pytest.mark.slow
def test_show_draws_the_plan_file(planned, tmp_path, capsys):
    _, file, _ = planned
    png = tmp_path / "x.png"
    assert main(["show", str(file), "--out", str(png)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"wrote {png} (box-0001, baseline, seed 0" in capsys.readouterr().err


def test_export_writes_the_plan_files_csv_and_ompl_log(planned, tmp_path):
    arm, file, rec = planned
    table, log = tmp_path / "x.csv", tmp_path / "x.log"
    assert main(["export", str(file), "--csv", str(table), "--ompl-log", str(log)]) == 0
    (row,) = csv.DictReader(table.open())
    assert (row["robot"], row["scenario"], row["planner"]) == (arm, "box-0001", "baseline")
    assert row["success"] == str(rec["success"]).lower() and int(row["checks"]) == rec["checks"]
    text = log.read_text()
    assert f"Experiment {arm}/box-0001" in text and "baseline" in text


@pytest.mark.parametrize("arm", sorted(ARMS))
def test_check_summarises_an_arm_scenario_and_places_a_paper_scene(arm, capsys):
    assert main(["check", problem(arm)]) == 0
    out = capsys.readouterr().out
    assert f"scenario box-0001 on the {arm}" in out and f"{ARMS[arm]} joints" in out
    assert "goal clearance" in out
    assert main(["check", "paper-5.1", "--robot", arm]) == 0
    assert f"scenario paper-5.1 on the {arm}" in capsys.readouterr().out


@pytest.mark.parametrize("arm", sorted(ARMS))
def test_an_unused_parameter_on_an_arm_is_refused_in_one_line(arm, tmp_path, capsys):
    out = tmp_path / "x.json"
    argv = ["plan", problem(arm), "--planner", "baseline", "--set", "force_at=links"]
    assert main([*argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "force_at" in err and arm in err and err.count("\n") == 1
    assert not out.exists()


PLATE = """name = "plate"
robot = "ur5"
start = [1.57, -1.5707, 0, -1.5707, -1.57, 3.14]
goal = [-0.5967475061, -0.7665678721, 1.373208816, -2.184912337, -1.563569778, 0.1145459364]

[[obstacles]]
kind = "box"
name = "plate"
center = [0.5, 0.5, 0.3]
quaternion = [0, 0, 0, 1]
dims = [1.0, 1.0, 0.001]
"""


@pytest.mark.parametrize("command", ["plan", "compare"])
def test_a_box_too_flat_for_the_ball_cover_is_refused_for_the_paper_planners(
    command, tmp_path, capsys
):
    """A 1 mm plate a metre wide needs more than 16 halvings of Sec. 3.1: the paper's
    planners are refused in one line naming the obstacle, before anything is written (it
    was a traceback); OMPL's planners, whose world is the exact box, plan it."""
    f = tmp_path / "plate.toml"
    f.write_text(PLATE, encoding="utf-8")
    out = tmp_path / "out"
    argv = [command, str(f), "--planner" if command == "plan" else "--planners", "improved"]
    argv += ["--out", str(out)] if command == "compare" else []
    assert main([*argv, "--no-progress"] if command == "compare" else argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "obstacle 'plate'" in err[0] and "16 halvings" in err[0]
    assert not out.exists()
    if ompl_installed():
        assert main(["plan", str(f), "--planner", "rrtconnect"]) == 0


@pytest.mark.slow
def test_a_pathless_arm_record_names_the_plan_that_replans_it(planned, tmp_path, capsys):
    """The hint once printed another arm's record as ``--planner improved (wrist at
    start)`` (unquoted parentheses, the reading lost) with the scenario's name for its
    file and no --moved-joints: the command names the planner, --wrist, --moved-joints
    and the time limit, and SCENARIO.toml stands for the file; run with the file, it
    plans the same plan."""
    import dataclasses
    import shlex

    from repro.runs.record import Record
    from repro.runs.saved import replan_command

    arm, _, rec = planned
    r = dataclasses.replace(
        Record.from_json(rec), planner="baseline (wrist at start)", time_limit=30.0
    )
    command = replan_command(r)
    assert command == (
        f"repro plan SCENARIO.toml --planner baseline --seed 0 --robot {arm} --wrist start "
        f"--moved-joints {r.moved_joints} --time-limit 30 --out FILE.json"
    )
    out = tmp_path / "again.json"
    filled = command.replace("SCENARIO.toml", problem(arm)).replace("FILE.json", str(out))
    argv = shlex.split(filled)
    code = main(argv[1:])
    again = json.loads(out.read_text())
    assert code == (0 if again["success"] else 1)
    assert again["planner"] == "baseline (wrist at start)"
    assert again["moved_joints"] == r.moved_joints
