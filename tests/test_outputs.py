"""What the commands write: strict JSON (a missing number is ``null``), read back as
NaN."""

import dataclasses
import errno
import json
import math
import os
import stat
import threading

import pytest

from repro import atomic
from repro.cli import main
from repro.planners.details import Details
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
    assert data["success"] is False and data["details"]["optimal_cost"] is None
    rec = Record.from_json(data)
    assert math.isnan(rec.details.optimal_cost)


@pytest.fixture(scope="module")
def record() -> Record:
    from repro.runs.execute import run_task

    task = Task.make("paper-5.1", "improved", 0, "analytic")
    return run_task(task)


def with_nans(rec: Record) -> Record:
    """A failed record with non-finite numbers (a success must have finite sums: a store
    reads one without them as damaged)."""
    return dataclasses.replace(
        rec, success=False, dx_sum=math.nan, final_distance=math.inf,
        timing={"plan_s": math.nan}, details=Details(optimal_cost=-math.inf),
    )


def same_with_nans(back: Record, rec: Record) -> None:
    assert math.isnan(back.dx_sum) and math.isnan(back.final_distance)
    assert math.isnan(back.timing["plan_s"]) and math.isnan(back.details.optimal_cost)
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


def plan_to(out: str) -> int:
    return main(["plan", "paper-5.1", "--backend", "analytic", "--out", out])


def test_a_symlink_stays_a_symlink_and_its_target_gets_the_plan(tmp_path, capsys):
    target = tmp_path / "real" / "plan.json"
    target.parent.mkdir()
    target.write_text("old")
    link = tmp_path / "link.json"
    link.symlink_to(target)
    assert plan_to(str(link)) == 0
    assert link.is_symlink() and link.resolve() == target
    assert strict(target.read_text())["scenario"] == "paper-5.1"
    dangling = tmp_path / "to-be.json"
    dangling.symlink_to(tmp_path / "real" / "new.json")
    assert plan_to(str(dangling)) == 0
    assert dangling.is_symlink() and strict(dangling.read_text())["success"] is True
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.json", "real", "to-be.json"]


def test_a_device_is_written_through(tmp_path, capsys):
    link = tmp_path / "null"  # first through a link: a writer that renames replaces the link
    link.symlink_to(os.devnull)
    assert plan_to(str(link)) == 0
    assert link.is_symlink() and stat.S_ISCHR(os.stat(link).st_mode)
    assert plan_to(os.devnull) == 0
    assert stat.S_ISCHR(os.stat(os.devnull).st_mode)
    assert "Traceback" not in capsys.readouterr().err


def test_a_fifo_is_written_through(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_text()), daemon=True)
    reader.start()
    assert plan_to(str(fifo)) == 0
    reader.join(timeout=30)
    assert stat.S_ISFIFO(os.stat(fifo).st_mode) and strict(got[0])["success"] is True


def test_a_fifo_nobody_reads_is_named_instead_of_blocking(tmp_path, monkeypatch, capsys):
    """``plan --out FIFO`` and ``sweep --markdown FIFO`` once blocked for ever in
    ``open()`` when no process read the FIFO."""
    monkeypatch.setattr(atomic, "FIFO_WAIT", 0.3)
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    assert plan_to(str(fifo)) == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert err == f"repro: error: {fifo}: a FIFO that no process opened for reading within 0.3 s"
    argv = ["sweep", "paper-5.1", "--param", "b=1.0", "--backend", "analytic", "--no-progress",
            "--out", str(tmp_path / "s.jsonl"), "--markdown", str(fifo)]
    assert main(argv) == 2
    assert "no process opened for reading" in capsys.readouterr().err


def test_a_dash_prints_the_json_on_stdout(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert plan_to("-") == 0
    out, err = capsys.readouterr()
    assert strict(out)["scenario"] == "paper-5.1" and "paper-5.1 improved" in err
    assert list(tmp_path.iterdir()) == []


FULL = "/dev/full"


@pytest.fixture
def full_disk(tmp_path, monkeypatch) -> str:
    """A results file on a full disk: a file whose writes fail with ENOSPC (``/dev/full``
    itself is refused as a results file: a device is not read back)."""
    from repro.runs import store

    def no_space(fd):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(store.os, "fsync", no_space)
    return str(tmp_path / "full.jsonl")


def test_a_full_disk_is_named(full_disk, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    argv = ["sweep", "paper-5.1", "--param", "b=1.0", "--backend", "analytic",
            "--no-progress", "--out", full_disk]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"repro: error: {full_disk}: {os.strerror(errno.ENOSPC)}", err


def test_a_plan_written_to_a_full_disk_is_named(tmp_path, capsys):
    if not os.access(FULL, os.W_OK):
        pytest.skip(f"no writable {FULL}")
    assert atomic.written_through(FULL)  # not replaced by a file
    assert plan_to(FULL) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1] == f"repro: error: {FULL}: {os.strerror(errno.ENOSPC)}", err


def test_the_summary_says_ompl_steps_are_path_segments(capsys):
    pytest.importorskip("ompl")
    assert main(["plan", "paper-5.1", "--planner", "rrtconnect", "--backend", "analytic"]) == 0
    err = capsys.readouterr().err
    assert "path segments (between" in err and "OMPL path states" in err
    assert "densely sampled" in err
    assert main(["plan", "paper-5.1", "--backend", "analytic"]) == 0
    err = capsys.readouterr().err
    assert "s_sum 56," in err and "segments" not in err and "densely" not in err
