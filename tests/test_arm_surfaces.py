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


def test_the_plan_file_is_the_arms(planned):
    arm, _, rec = planned
    assert rec["robot"] == arm and rec["dense_valid"] is not None
    assert {len(q) for q in rec["joints"]} == {ARMS[arm]}
    assert rec["scenario_data"]["robot"] == arm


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
