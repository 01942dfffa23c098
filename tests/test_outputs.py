"""What the commands write: strict JSON (a missing number is ``null``), read back as
NaN."""

import dataclasses
import json
import math

import pytest

from repro.cli import main
from repro.runs.record import Record
from repro.runs.store import ResultDir, ResultLines
from repro.runs.task import Task


def strict(text: str):
    """``text`` as JSON, refusing NaN and infinities as a strict reader does."""

    def refuse(name):
        raise ValueError(f"not JSON: {name}")

    return json.loads(text, parse_constant=refuse)


def test_a_failed_search_writes_strict_json_and_keeps_its_status(tmp_path, capsys):
    out = tmp_path / "x.json"
    argv = ["plan", "paper-5.2", "--planner", "lattice-astar", "--backend", "analytic",
            "--set", "astar_max_expansions=1", "--out", str(out)]
    assert main(argv) == 1
    assert "Traceback" not in capsys.readouterr().err
    data = strict(out.read_text())
    assert data["success"] is False and data["extra"]["optimal_cost"] is None
    rec = Record.from_json(data)
    assert math.isnan(rec.extra["optimal_cost"])


@pytest.fixture(scope="module")
def record() -> Record:
    from repro.runs.execute import run_task

    task = Task.make("paper-5.1", "improved", 0, "analytic")
    return run_task(task)


def with_nans(rec: Record) -> Record:
    return dataclasses.replace(
        rec, dx_sum=math.nan, final_distance=math.inf, timing={"plan_s": math.nan},
        extra={"optimal_cost": -math.inf},
    )


def same_with_nans(back: Record, rec: Record) -> None:
    assert math.isnan(back.dx_sum) and math.isnan(back.final_distance)
    assert math.isnan(back.timing["plan_s"]) and math.isnan(back.extra["optimal_cost"])
    assert back.dtheta_sum == rec.dtheta_sum and back.task_id == rec.task_id
    assert back.min_clearance == rec.min_clearance


def test_a_record_with_nan_round_trips_through_a_results_file(tmp_path, record):
    rec = with_nans(record)
    out = tmp_path / "s.jsonl"
    same_with_nans(ResultLines(out).put(rec), rec)
    for line in out.read_text().splitlines():
        strict(line)
    same_with_nans(ResultLines(out).load()[rec.task_id], rec)


def test_a_record_with_nan_round_trips_through_a_result_folder(tmp_path, record):
    rec = with_nans(record)
    store = ResultDir(tmp_path)
    task = Task.make("paper-5.1", "improved", 0, "analytic")
    assert store.load([task]) == {}
    store.put(rec)
    strict(store.path(task).read_text())
    same_with_nans(store.load([task])[rec.task_id], rec)
