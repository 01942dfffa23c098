"""``repro show``: a saved plan drawn without planning; ``repro plan --out`` and
``repro sweep --keep-paths`` keep what it needs."""

import json

import pytest
from PIL import Image

from repro.cli import main
from repro.runs import execute
from repro.runs.record import Record
from repro.runs.store import ResultLines


def no_planning(monkeypatch):
    """Make every way of planning fail the test."""

    def refuse(*args, **kw):
        raise AssertionError("repro show planned")

    for name in ("run_plan", "run_task"):
        monkeypatch.setattr(execute, name, refuse)
    monkeypatch.setattr("repro.cli.plan_run.run_plan", refuse)


def refused(capsys, argv, *wanted):
    assert main(argv) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in lines[0], lines
    for piece in wanted:
        assert piece in lines[0], lines[0]


@pytest.fixture(scope="module")
def plan_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("plan") / "p.json"
    assert main(["plan", "paper-5.2", "--backend", "analytic", "--out", str(path)]) == 0
    return path


@pytest.fixture(scope="module")
def results_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("sweep") / "s.jsonl"
    argv = ["sweep", "paper-5.1", "--param", "b=1,1.5", "--keep-paths", "--workers", "1",
            "--no-progress", "--out", str(path)]
    assert main(argv) == 0
    return path


def is_png(path) -> bool:
    with Image.open(path) as im:
        return im.format == "PNG" and im.size[0] > 300


def test_the_plan_file_carries_its_scenario(plan_file):
    data = json.loads(plan_file.read_text())
    rec = Record.from_json(data)
    assert rec.scenario_data.name == "paper-5.2" and len(rec.scenario_data.balls) == 3
    assert rec.joints.shape == (rec.s_sum + 1, 6)


@pytest.mark.slow
def test_show_draws_a_plan_file_without_planning(plan_file, tmp_path, monkeypatch, capsys):
    no_planning(monkeypatch)
    out = tmp_path / "p.png"
    assert main(["show", str(plan_file), "--out", str(out)]) == 0
    assert is_png(out)
    assert "wrote" in capsys.readouterr().err


@pytest.mark.slow
def test_show_draws_a_gif_without_planning(plan_file, tmp_path, monkeypatch):
    no_planning(monkeypatch)
    out = tmp_path / "p.gif"
    assert main(["show", str(plan_file), "--frames", "5", "--out", str(out)]) == 0
    with Image.open(out) as im:
        assert im.n_frames == 5


def test_a_sweep_keeps_paths_when_asked(results_file, tmp_path):
    records = list(ResultLines(results_file).load().values())
    assert len(records) == 2
    assert all(r.joints is not None and r.scenario_data is not None for r in records)
    plain = tmp_path / "n.jsonl"
    argv = ["sweep", "paper-5.1", "--param", "b=1", "--workers", "1", "--no-progress",
            "--out", str(plain)]
    assert main(argv) == 0
    (rec,) = ResultLines(plain).load().values()
    assert rec.joints is None  # the default stays small
    same = next(r for r in records if r.overrides == {"b": 1.0})
    assert rec.s_sum == same.s_sum and rec.dx_sum == same.dx_sum


def test_show_draws_one_record_of_a_results_file(results_file, tmp_path, monkeypatch):
    no_planning(monkeypatch)
    out = tmp_path / "s.png"
    assert main(["show", str(results_file), "--index", "1", "--out", str(out)]) == 0
    assert is_png(out)


def test_show_refuses_what_it_cannot_draw(results_file, plan_file, tmp_path, capsys):
    png = str(tmp_path / "x.png")
    refused(capsys, ["show", str(results_file), "--out", png], "holds 2 records", "--index N")
    refused(capsys, ["show", str(results_file), "--index", "2", "--out", png], "no record 2")
    refused(capsys, ["show", str(plan_file), "--index", "1", "--out", png], "no record 1")
    old = tmp_path / "old.json"
    old.write_text(json.dumps({**json.loads(plan_file.read_text()), "scenario_data": None}))
    refused(capsys, ["show", str(old), "--out", png], "old.json", "no scenario_data", "repro plan")
    lines = results_file.read_text().splitlines()
    bare = tmp_path / "bare.jsonl"
    bare.write_text("".join(
        json.dumps({**json.loads(line), "joints": None, "end_points": None}) + "\n"
        for line in lines
    ))
    refused(capsys, ["show", str(bare), "--index", "0", "--out", png], "record 0", "--keep-paths")
    refused(capsys, ["show", str(tmp_path / "none.json"), "--out", png], "no such file")
    refused(capsys, ["show", str(plan_file), "--out", str(tmp_path / "x.jpg")], ".png, .gif")
    assert not (tmp_path / "x.png").exists()


@pytest.mark.parametrize("joint", [None, 1e300])
def test_a_damaged_path_in_a_plan_file_is_refused_in_one_line(plan_file, tmp_path, capsys, joint):
    """A null or 1e300 joint in a plan file once ended `repro show` in a traceback."""
    d = json.loads(plan_file.read_text())
    d["joints"][3][0] = joint
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(d))
    refused(capsys, ["show", str(bad), "--out", str(tmp_path / "x.png")], "not a plan record")


def test_a_plan_file_nested_too_deep_is_refused_in_one_line(tmp_path, capsys):
    bad = tmp_path / "deep.json"
    bad.write_text("[" * 100000 + "]" * 100000)
    refused(capsys, ["show", str(bad), "--out", str(tmp_path / "x.png")], "nested too deep")


@pytest.mark.slow
def test_a_compare_keeps_paths_when_asked_and_its_hint_replans_the_same_plan(
    tmp_path, capsys, monkeypatch
):
    """``repro show compare.jsonl --index N`` once told to rerun compare with a
    --keep-paths it did not have, and replanning by hand needed --backend analytic
    (compare's default, not plan's): compare keeps paths when asked, and the hint's own
    command plans the same plan with its path."""
    kept, bare = tmp_path / "kept", tmp_path / "bare"
    common = ["paper-5.1", "--planners", "improved,baseline", "--set", "b=1.5", "--workers", "1"]
    assert main(["compare", *common, "--no-progress", "--keep-paths", "--out", str(kept)]) == 0
    assert main(["compare", *common, "--no-progress", "--out", str(bare)]) == 0
    capsys.readouterr()
    png = tmp_path / "x.png"
    assert main(["show", str(kept / "compare.jsonl"), "--index", "1", "--out", str(png)]) == 0
    assert is_png(png)
    capsys.readouterr()
    assert main(["show", str(bare / "compare.jsonl"), "--index", "1", "--out", str(png)]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    command = line.split("plan this one: `")[1].rstrip("`")
    assert command == (
        "repro plan paper-5.1 --planner baseline --seed 0 --backend analytic --set b=1.5 "
        "--out FILE.json"
    )
    (want,) = [
        Record.from_json(json.loads(x))
        for x in (kept / "compare.jsonl").read_text().splitlines()
        if json.loads(x)["planner"] == "baseline"
    ]
    replanned = tmp_path / "p.json"
    assert main(command.split()[1:-1] + [str(replanned)]) == (0 if want.success else 1)
    again = Record.from_json(json.loads(replanned.read_text()))
    assert (again.success, again.reason, again.s_sum) == (want.success, want.reason, want.s_sum)
    assert (again.joints == want.joints).all()


def test_a_plan_files_ompl_log_names_the_machine_that_planned_it(plan_file, tmp_path):
    """A PUMA560 plan file's OMPL log once said "Running on not recorded": the file keeps
    the machine as a run's record does."""
    from repro.machine import machine_line

    assert json.loads(plan_file.read_text())["machine"] == machine_line()
    log = tmp_path / "p.log"
    assert main(["export", str(plan_file), "--ompl-log", str(log)]) == 0
    host = machine_line().replace(", ", "_").replace(" ", "_")
    assert f"\nRunning on {host}\n" in log.read_text()


def test_the_export_help_names_ompls_command_as_installed(capsys):
    """The help once named ``ompl_benchmark_statistics.py``; the installed command has no
    ``.py``."""
    with pytest.raises(SystemExit):
        main(["export", "--help"])
    text = capsys.readouterr().out
    assert "ompl_benchmark_statistics DIR/*.log" in text and "statistics.py" not in text
