import copy
import dataclasses
import json
import os
import signal
import subprocess
import sys
import time
from importlib import resources

import pytest

import repro.runs.execute as ex
from repro.errors import ReproError
from repro.runs.execute import execute
from repro.runs.record import ScenarioData
from repro.runs.store import ResultDir, ResultLines
from repro.runs.task import Task, code_hash
from repro.scenarios.load import load_scenario

TOML51 = (resources.files("repro.scenarios.builtin") / "paper-5.1.toml").read_text()
TOML52 = (resources.files("repro.scenarios.builtin") / "paper-5.2.toml").read_text()


def tasks(n_seeds=3):
    return [
        Task.make(name, planner, seed, "analytic", text=text)
        for text, name in ((TOML51, "paper-5.1"), (TOML52, "paper-5.2"))
        for planner in ("improved", "baseline")
        for seed in range(n_seeds)
    ]


def comparable(records):
    out = []
    for r in records:
        d = json.loads(json.dumps(r.to_json(with_path=False)))
        d.pop("timing")
        out.append(d)
    return sorted(out, key=lambda d: d["task_id"])


def test_cache_key_changes_with_parameters_scenario_and_code(tmp_path):
    t = Task.make("paper-5.1", "improved", 0, "analytic")
    assert t.code == code_hash()
    assert t.task_id == Task.make("paper-5.1", "improved", 0, "analytic").task_id
    assert t.task_id != Task.make("paper-5.1", "improved", 0, "analytic", {"b": 1.1}).task_id
    assert t.task_id != Task.make("paper-5.1", "improved", 1, "analytic").task_id
    assert t.task_id != dataclasses.replace(t, code="other code").task_id
    path = tmp_path / "s.toml"
    path.write_text(TOML51)
    k1 = Task.make(str(path)).task_id
    path.write_text(TOML51.replace("radius = 0.25", "radius = 0.24"))
    assert Task.make(str(path)).task_id != k1


def test_second_run_plans_nothing(tmp_path, monkeypatch):
    tasks_ = [Task.make("paper-5.1", "improved", 0, "analytic")]
    first = execute(tasks_, ResultDir(tmp_path), workers=1, progress=False)

    def boom(*_):
        raise AssertionError("re-planned a cached task")

    monkeypatch.setattr(ex, "run_task", boom)
    again = execute(tasks_, ResultDir(tmp_path), workers=1, progress=False)
    assert [r.to_json() for r in again] == [r.to_json() for r in first]


def test_results_are_the_same_with_two_workers(tmp_path):
    tasks_ = [Task.make("paper-5.1", "improved", s, "analytic") for s in range(3)]
    one = execute(tasks_, ResultDir(tmp_path / "a"), workers=1, progress=False)
    two = execute(tasks_, ResultDir(tmp_path / "b"), workers=2, progress=False)
    strip = [{k: v for k, v in r.to_json().items() if k != "timing"} for r in one + two]
    assert strip[:3] == strip[3:]


def test_scenario_data_lists_the_balls():
    d = ScenarioData.of(load_scenario("paper-5.2")).to_json()
    assert len(d["balls"]) == 3 and d["goal"] == [0.30, -0.15, 0.72]
    assert copy.deepcopy(d) == d


def test_resume_skips_finished_tasks(tmp_path):
    out = tmp_path / "s.jsonl"
    first = execute(tasks(2)[:4], ResultLines(out), workers=1, progress=False)
    lines = out.read_text().splitlines()
    assert len(lines) == 4
    again = execute(tasks(2), ResultLines(out), workers=1, progress=False)
    assert len(out.read_text().splitlines()) == 8  # only the four new tasks were added
    assert comparable(again[:4]) == comparable(first)


def test_torn_last_line_is_dropped(tmp_path):
    out = tmp_path / "s.jsonl"
    execute(tasks(1)[:2], ResultLines(out), workers=1, progress=False)
    with open(out, "ab") as fh:
        fh.write(b'{"task_id": "abc", "task": {')  # a write cut short by a kill
    done = ResultLines(out).load()
    assert len(done) == 2 and out.read_bytes().endswith(b"}\n")
    records = execute(tasks(1), ResultLines(out), workers=1, progress=False)
    assert len(records) == 4
    assert [json.loads(line)["task_id"] for line in out.read_text().splitlines()]


@pytest.mark.slow
def test_kill_minus_nine_loses_only_tasks_in_flight(tmp_path):
    out = tmp_path / "k.jsonl"
    code = (
        "import sys\n"
        "from repro.runs.execute import execute\n"
        "from repro.runs.store import ResultLines\n"
        f"sys.path.insert(0, {os.path.dirname(__file__)!r})\n"
        "from test_runs import tasks\n"
        f"execute(tasks(8), ResultLines({str(out)!r}), workers=1, progress=False)\n"
    )
    proc = subprocess.Popen([sys.executable, "-c", code])
    deadline = time.time() + 60
    while time.time() < deadline:
        if out.exists() and len(out.read_bytes().splitlines()) >= 3:
            break
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    n_before = len(ResultLines(out).load())
    assert 3 <= n_before < 32
    records = execute(tasks(8), ResultLines(out), workers=2, progress=False)
    lines = out.read_text().splitlines()
    assert len(records) == 32 and len(lines) == 32
    assert len({json.loads(line)["task_id"] for line in lines}) == 32


@pytest.mark.slow
def test_same_results_with_one_two_workers_and_dask(tmp_path):
    distributed = pytest.importorskip("distributed")
    ts = tasks(2)
    one = execute(ts, ResultLines(tmp_path / "1.jsonl"), workers=1, progress=False)
    two = execute(ts, ResultLines(tmp_path / "2.jsonl"), workers=2, progress=False)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:  # real worker processes: tasks are pickled and shipped
        dask = execute(
            ts,
            ResultLines(tmp_path / "d.jsonl"),
            scheduler=cluster.scheduler_address,
            progress=False,
        )
    assert comparable(one) == comparable(two) == comparable(dask)
    assert len(dask) == len(ts)


def test_rrtconnect_results_do_not_depend_on_workers_or_order(tmp_path):
    pytest.importorskip("ompl")
    ts = [
        Task.make("paper-5.2", p, s, "analytic", {"ompl_iterations": 3000}, text=TOML52)
        for p in ("rrtconnect", "rrtconnect-simplify")
        for s in range(3)
    ]
    one = execute(ts, ResultLines(tmp_path / "1.jsonl"), workers=1, progress=False)
    two = execute(ts[::-1], ResultLines(tmp_path / "2.jsonl"), workers=2, progress=False)
    assert not any(r.details.time_guard_hit for r in one + two)
    assert comparable(one) == comparable(two)


def test_a_corrupt_middle_line_costs_only_its_task(tmp_path):
    out = tmp_path / "s.jsonl"
    execute(tasks(1)[:3], ResultLines(out), workers=1, progress=False)
    lines = out.read_text().splitlines()
    lines[1] = lines[1][:20]  # damaged in the middle
    out.write_text("\n".join(lines) + "\n")
    assert len(ResultLines(out).load()) == 2
    assert len(execute(tasks(1)[:3], ResultLines(out), workers=1, progress=False)) == 3


def test_a_file_that_is_not_a_sweep_is_refused(tmp_path):
    other = tmp_path / "notes.md"
    other.write_text("# my notes\nkeep me\n")
    with pytest.raises(ReproError, match="not a results file"):
        execute(tasks(1)[:1], ResultLines(other), workers=1, progress=False)
    assert other.read_text() == "# my notes\nkeep me\n"


def test_records_of_another_version_are_run_again_not_reused(tmp_path, capsys):
    out = tmp_path / "s.jsonl"
    execute(tasks(1)[:2], ResultLines(out), workers=1, progress=False)
    old = [json.loads(line) for line in out.read_text().splitlines()]
    for d in old:
        del d["checks"]  # as written before the checker counted
    out.write_text("".join(json.dumps(d) + "\n" for d in old))
    assert ResultLines(out).load() == {}
    assert "2 record(s) written by another version" in capsys.readouterr().err
    assert len(execute(tasks(1)[:2], ResultLines(out), workers=1, progress=False)) == 2
    assert len(ResultLines(out).load()) == 2


def test_a_failing_task_keeps_finished_work(tmp_path):
    out = tmp_path / "s.jsonl"
    good = tasks(1)[:2]
    with pytest.raises(ReproError, match="unknown planner"):  # refused when made
        Task.make("paper-5.1", "no-such-planner", 0, "analytic", text=TOML51)
    bad = Task(TOML51, "paper-5.1", "no-such-planner", 0, "analytic")  # fails when run
    with pytest.raises(ReproError, match="unknown planner"):
        execute(good + [bad], ResultLines(out), workers=2, progress=False)
    assert len(ResultLines(out).load()) >= 1
    assert len(execute(good, ResultLines(out), workers=1, progress=False)) == 2


def test_a_chunk_stops_at_its_failing_task_and_names_it(monkeypatch):
    """A worker's chunk returns the records made before its failing task and an error
    that names that task, whatever the task raised (a SystemExit too)."""
    good = tasks(1)[:2]
    bad = Task(TOML51, "paper-5.1", "improved", 7, "analytic")
    real = ex.run_task

    def run(t):
        if t is bad:
            raise SystemExit("a plug-in called sys.exit")
        return real(t)

    monkeypatch.setattr(ex, "run_task", run)
    records, err = ex.run_tasks([good[0], bad, good[1]])
    assert [r.task_id for r in records] == [good[0].task_id]
    assert isinstance(err, ReproError) and bad.describe() in str(err)
    assert "SystemExit: a plug-in called sys.exit" in str(err)
