"""The stores against kills and concurrent use: a torn first line, a second run on one
results file, a damaged cache file of the reproduction."""

import json
from pathlib import Path

import pytest

from repro.cli import main
from repro.errors import ReproError
from repro.runs.execute import execute
from repro.runs.store import RECORD_START, ResultDir, ResultLines
from repro.runs.task import Task

ROOT = Path(__file__).resolve().parents[2]


def tasks(n=2):
    return [Task.make("paper-5.1", "improved", s, "analytic") for s in range(n)]


@pytest.mark.parametrize("torn", [b"{", b'{"suc', RECORD_START + b'true, "reason": "goal rea'])
def test_a_torn_first_line_is_a_killed_first_write_and_resumes(tmp_path, torn):
    out = tmp_path / "s.jsonl"
    out.write_bytes(torn)
    assert ResultLines(out).load() == {}
    assert out.read_bytes() == b""
    assert len(execute(tasks(), ResultLines(out), workers=1, progress=False)) == 2
    assert len(ResultLines(out).load()) == 2


@pytest.mark.parametrize(
    "text",
    [
        "just some words",  # one line, no newline: not the start of a record
        "# my notes\nkeep me\n",  # a first line that is no record
        '{"success": true}\n',  # a complete first line that is no record
        "a,b\n1,2",  # not JSON, with newlines
    ],
)
def test_files_that_are_something_else_are_refused_untouched(tmp_path, text):
    other = tmp_path / "other.txt"
    other.write_text(text)
    with pytest.raises(ReproError, match="not a results file"):
        execute(tasks(1), ResultLines(other), workers=1, progress=False)
    assert other.read_text() == text


def test_a_held_results_file_is_refused_to_a_second_run(tmp_path):
    out = tmp_path / "s.jsonl"
    with ResultLines(out).hold():
        with pytest.raises(ReproError, match="in use by another run") as exc:
            execute(tasks(), ResultLines(out), workers=1, progress=False)
        assert str(out) in str(exc.value)
        assert out.read_bytes() == b""
    assert len(execute(tasks(), ResultLines(out), workers=1, progress=False)) == 2
    with ResultLines(out).hold():  # released when the run ended
        pass


def test_a_second_sweep_on_one_file_exits_2_naming_it(tmp_path, capsys):
    out = tmp_path / "s.jsonl"
    args = ["sweep", "paper-5.1", "--param", "b=1", "--backend", "analytic", "--no-progress"]
    with ResultLines(out).hold():
        assert main([*args, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(out) in err[0] and "in use by another run" in err[0]
    assert main([*args, "--out", str(out)]) == 0
    assert len(out.read_text().splitlines()) == 1


def test_a_damaged_cache_file_is_named_and_planned_again(tmp_path, capsys):
    ts = tasks()
    store = ResultDir(tmp_path)
    first = execute(ts, store, workers=1, progress=False)
    cut, other = store.path(ts[0]), store.path(ts[1])
    cut.write_bytes(cut.read_bytes()[:500])  # a write cut short
    other.write_text(json.dumps({**first[0].to_json()}))  # another task's record
    capsys.readouterr()
    again = execute(ts, ResultDir(tmp_path), workers=1, progress=False)
    err = capsys.readouterr().err.splitlines()
    assert [line for line in err if "damaged" in line] == [
        f"repro: warning: {cut}: damaged, planned again",
        f"repro: warning: {other}: damaged, planned again",
    ]
    assert [r.task_id for r in again] == [t.task_id for t in ts]
    assert all(r.s_sum == f.s_sum for r, f in zip(again, first, strict=True))
    assert ResultDir(tmp_path).load(ts).keys() == {t.task_id for t in ts}


def test_figures_replan_a_truncated_cache_file(tmp_path, capsys):
    args = ["figures", "fig03", "--backend", "analytic", "--no-progress"]
    args += ["--results", str(tmp_path / "r"), "--out", str(tmp_path / "f")]
    args += ["--scenarios", str(ROOT / "scenarios")]
    (tmp_path / "f").mkdir()
    assert main(args) == 0
    (cached,) = [p for p in (tmp_path / "r").rglob("*.json") if ".drawn" not in p.parts]
    cached.write_bytes(cached.read_bytes()[:-40])
    capsys.readouterr()
    assert main(args) == 0
    assert f"repro: warning: {cached}: damaged, planned again" in capsys.readouterr().err
    assert json.loads(cached.read_text())["success"] is True


@pytest.mark.parametrize(
    "name",
    ["../../../x", "/tmp/abs", "あ" * 100, "..", ".drawn", "a/b"],
    ids=["up", "absolute", "long", "dotdot", "dot-drawn", "slash"],
)
def test_a_result_folder_stays_inside_the_root_whatever_the_scenario_name(name, tmp_path):
    text = (ROOT / "repro" / "scenarios" / "builtin" / "paper-5.1.toml").read_text()
    text = text.replace('name = "paper-5.1"', f"name = {json.dumps(name, ensure_ascii=False)}")
    assert f"name = {json.dumps(name, ensure_ascii=False)}" in text
    task = Task.make("hostile.toml", "improved", 0, "analytic", text=text)
    root = tmp_path / "deep" / "results"
    store = ResultDir(root)
    path = store.path(task)
    assert path.parent.parent == root and len(path.parent.name.encode()) < 60
    (record,) = execute([task], store, workers=1, progress=False)
    assert path.is_file() and record.scenario == name
    assert [p for p in tmp_path.rglob("*") if p.is_file()] == [path]
    assert ResultDir(root).load([task])[task.task_id].to_json() == record.to_json()


def test_result_lines_sync_at_most_every_interval_and_at_the_end(tmp_path, monkeypatch):
    """Flushed lines are fsync'ed at once only when the last fsync is SYNC_EVERY old, and
    every line is fsync'ed when the run ends."""
    from repro.runs import store

    synced: list[int] = []
    real = store.os.fsync
    monkeypatch.setattr(store.os, "fsync", lambda fd: (synced.append(fd), real(fd)))
    monkeypatch.setattr(store, "SYNC_EVERY", 3600.0)
    lines = store.ResultLines(tmp_path / "r.jsonl")
    seen = []
    put = lines.put
    monkeypatch.setattr(lines, "put", lambda r: (seen.append(len(synced)), put(r))[1])
    recs = execute(tasks(3), lines, workers=1, progress=False)
    assert seen == [0, 1, 1]  # the first line synced at once, the others waited
    assert len(synced) == 2  # and were synced when the run ended
    assert set(lines.load()) == {r.task_id for r in recs}


def test_result_lines_outside_a_run_sync_every_line(tmp_path, monkeypatch):
    from repro.runs import store

    synced: list[int] = []
    real = store.os.fsync
    monkeypatch.setattr(store.os, "fsync", lambda fd: (synced.append(fd), real(fd)))
    monkeypatch.setattr(store, "SYNC_EVERY", 3600.0)
    held = store.ResultLines(tmp_path / "a.jsonl")
    recs = execute(tasks(2), held, workers=1, progress=False)
    synced.clear()
    loose = store.ResultLines(tmp_path / "b.jsonl")
    for r in recs:
        loose.put(r)
    assert len(synced) == len(recs)  # no run holds the file: nothing waits for a later sync


def test_a_damaged_first_line_costs_only_its_plan_with_a_warning(tmp_path, capsys):
    """A damaged first line once refused a whole results file as "not a results file"."""
    out = tmp_path / "s.jsonl"
    execute(tasks(), ResultLines(out), workers=1, progress=False)
    lines = out.read_text().splitlines()
    out.write_text("\n".join([lines[0][:30], lines[1]]) + "\n")
    assert list(ResultLines(out).load()) == [tasks()[1].task_id]
    err = capsys.readouterr().err
    assert f"{out}: 1 damaged line(s) (1) skipped" in err, err
    assert len(execute(tasks(), ResultLines(out), workers=1, progress=False)) == 2


def test_one_plan_twice_is_read_once_and_two_outcomes_of_it_are_refused(tmp_path):
    """A duplicated line once won silently, the last one read."""
    out = tmp_path / "s.jsonl"
    execute(tasks(1), ResultLines(out), workers=1, progress=False)
    line = json.loads(out.read_text())
    again = dict(line, timing={k: v * 2 for k, v in line["timing"].items()})  # joined files
    out.write_text(json.dumps(line) + "\n" + json.dumps(again) + "\n")
    loaded = ResultLines(out).load()
    assert len(loaded) == 1 and next(iter(loaded.values())).timing == line["timing"]
    other = dict(line, s_sum=line["s_sum"] + 1)
    out.write_text(json.dumps(line) + "\n" + json.dumps(again) + "\n" + json.dumps(other) + "\n")
    with pytest.raises(ReproError, match="lines 1 and 3 hold different records of one plan"):
        ResultLines(out).load()


@pytest.mark.parametrize(
    "edit,why",
    [
        ({"dense_dx_sum": -100}, "dense_dx_sum -100 m is not a path length"),
        ({"dense_dx_sum": "x"}, "dense_dx_sum 'x' m is not a path length"),
        ({"extreme_points": "abc"}, "extreme points"),
        ({"reason": 5}, "reason 5 is not text"),
        ({"link_radius": "x"}, "link_radius 'x' is not a positive length"),
        ({"tags": 5}, "tags 5 is not a table"),
        ({"seed": "0"}, "seed '0' is not a seed"),
        ({"params": {"b": -50}}, "'b'"),
        ({"timing": {"plan_s": "fast"}}, "planning time 'fast' s is not a time"),
        ({"details": [1]}, "details [1] is not a table"),
        ({"details": {"expanded": "many"}}, "details: expanded 'many' is not a count"),
        ({"details": {"novel": 1}}, "details: no planner reports 'novel'"),
    ],
)
def test_a_hand_edited_line_is_named_and_planned_again(tmp_path, capsys, edit, why):
    """Such lines were once trusted (a negative ΔX_sum median in compare.md), crashed
    compare with a TypeError, or were blamed on "another version of repro"."""
    out = tmp_path / "s.jsonl"
    execute(tasks(1), ResultLines(out), workers=1, progress=False)
    line = json.loads(out.read_text())
    if "params" in edit:
        edit = {"params": {**line["params"], **edit["params"]}}
    out.write_text(json.dumps({**line, **edit}) + "\n")
    assert ResultLines(out).load() == {}
    err = capsys.readouterr().err
    assert f"{out}: line 1:" in err and why in err and "another version" not in err, err
    assert len(execute(tasks(1), ResultLines(out), workers=1, progress=False)) == 1


def test_a_line_nested_too_deep_for_json_is_damaged_not_a_crash(tmp_path, capsys):
    out = tmp_path / "s.jsonl"
    execute(tasks(1), ResultLines(out), workers=1, progress=False)
    with out.open("a") as f:
        f.write("[" * 100000 + "]" * 100000 + "\n")
    assert len(ResultLines(out).load()) == 1
    assert "1 damaged line(s) (2) skipped" in capsys.readouterr().err
