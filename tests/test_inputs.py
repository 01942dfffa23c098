"""Bad command-line input is refused with one line on stderr and exit code 2, before any
work and without writing anything; nothing is silently accepted."""

import errno
import os
from pathlib import Path

import pytest

from repro import atomic
from repro.cli import animate_run, main, plan_run
from repro.cli import args as cli_args
from repro.robot.urdf import urdf_text
from repro.scenarios.generator import MAX_BALLS, MAX_COUNT

GOOD = 'name = "t"\ngoal = [0.35, -0.25, 0.40]\n'


def refused(capsys, argv, *wanted):
    """Run ``repro argv``: exit 2, one line on stderr holding every ``wanted`` piece."""
    try:
        code = main(list(argv))
    except SystemExit as exc:  # argparse's refusals
        code = exc.code
    out, err = capsys.readouterr()
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    assert "\x1b" not in err
    for piece in wanted:
        assert piece in lines[0], lines[0]
    return lines[0]


def files(folder: Path) -> list[Path]:
    return sorted(p for p in folder.rglob("*") if p.is_file())


@pytest.mark.parametrize("radius", ["nan", "-1", "0", "inf", "0.2", "1_0", "abc"])
def test_urdf_refuses_a_bad_link_radius(radius, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    refused(capsys, ["urdf", "--link-radius", radius], "--link-radius")
    assert files(tmp_path) == []


def test_urdf_writes_under_the_current_folder_by_default(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["urdf"]) == 0
    assert (tmp_path / "urdf" / "puma560.urdf").read_text() == urdf_text()
    assert main(["urdf", "--out", "a/b/arm.urdf", "--link-radius", "0.08"]) == 0
    assert 'radius="0.08"' in (tmp_path / "a" / "b" / "arm.urdf").read_text()


@pytest.mark.parametrize(
    "argv,flag",
    [
        (["table5", "--count", "-3"], "--count"),
        (["table5", "--count", "0"], "--count"),
        (["table5", "--count", str(MAX_COUNT + 1)], "--count"),
        (["table5", "--count", "10" * 60], "--count"),
        (["random", "--balls", "0"], "--balls"),
        (["random", "--balls", str(MAX_BALLS["paper-like"] + 1)], "--balls"),
        (["random", "--balls", "10", "--family", "head-on"], "--balls"),
        (["random", "--balls", "1_0"], "--balls"),
        (["random", "--balls", "２"], "--balls"),
        (["random"], "--balls"),
        (["table5", "--balls", "2"], "--balls"),
        (["table5", "--prefix", "x"], "--prefix"),
        (["random", "--balls", "2", "--prefix", "../up"], "--prefix"),
        (["random", "--balls", "2", "--prefix", 'a"b'], "--prefix"),
        (["table5", "--seed", "1_000"], "--seed"),
        (["table5", "--seed", "１２"], "--seed"),
        (["table5", "--seed", " 12"], "--seed"),
    ],
)
def test_scenarios_refuses_bad_numbers_and_flags(argv, flag, tmp_path, capsys):
    refused(capsys, ["scenarios", *argv, "--out", str(tmp_path / "out")], flag)
    assert files(tmp_path) == []


@pytest.mark.slow
def test_scenarios_maxima_are_met(tmp_path, capsys):
    for fam, most in MAX_BALLS.items():
        argv = ["scenarios", "random", "--balls", str(most), "--count", "1", "--family", fam]
        assert main([*argv, "--out", str(tmp_path / fam)]) == 0
        assert len(files(tmp_path / fam)) == 1
    assert set(MAX_BALLS) == {"paper-like", "head-on"}


def test_many_scenarios_get_a_progress_bar(tmp_path, capsys):
    assert main(["scenarios", "table5", "--count", "21", "--out", str(tmp_path)]) == 0
    err = capsys.readouterr().err
    assert "scenarios:" in err and err.strip().endswith(
        f"wrote 21 scenarios into {tmp_path / 'table5'}"
    )
    assert len(files(tmp_path)) == 21


def scenario(tmp_path: Path, text: str, name: str = "s.toml") -> str:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return str(path)


@pytest.mark.parametrize(
    "name,why",
    [
        ("a\\u001b[31mred", "control character '\\x1b'"),
        ("two\\nlines", "control character '\\n'"),
        ("bidi\\u202e", "control character '\\u202e'"),
        ("x" * 101, "use at most 100"),
        ("   ", "non-empty"),
    ],
)
def test_scenario_names_must_be_printable(name, why, tmp_path, capsys):
    path = scenario(tmp_path, GOOD.replace('"t"', f'"{name}"'))
    refused(capsys, ["check", path], path, "'name'", why)


def test_unprintable_paths_are_quoted(tmp_path, capsys):
    path = str(tmp_path / "no\x1b[31m.toml")
    refused(capsys, ["check", path], repr(path))
    good = scenario(tmp_path, GOOD, "ok\x1b[0m.toml")
    assert main(["check", good]) == 0
    assert repr(good) in capsys.readouterr().out


def test_a_folder_is_not_a_scenario_file(tmp_path, capsys):
    refused(capsys, ["check", str(tmp_path)], "is a folder", "repro sweep")


@pytest.mark.parametrize("command", [["check"], ["plan"], ["sweep", "--param", "b=1.0"]])
@pytest.mark.parametrize("path", [""])
def test_an_empty_scenario_path_is_named_as_such(command, path, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "here.toml").write_text(GOOD)  # "" is not the current folder
    refused(capsys, [command[0], path, *command[1:]], "the scenario path is empty")
    assert files(tmp_path) == [tmp_path / "here.toml"]


@pytest.mark.parametrize("command", [["check"], ["plan"], ["sweep", "--param", "b=1.0"]])
@pytest.mark.parametrize("depth", [9, 100_000])
def test_a_deeply_nested_value_is_refused(command, depth, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    path = scenario(tmp_path, GOOD + "x = " + "[" * depth + "]" * depth + "\n")
    refused(capsys, [command[0], path, *command[1:]], path, "nests too deeply")
    assert files(tmp_path) == [Path(path)]


def test_a_byte_order_mark_is_accepted(tmp_path, capsys):
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + GOOD.encode())
    assert main(["check", str(path)]) == 0
    assert "scenario t " in capsys.readouterr().out


def test_not_utf8_is_named(tmp_path, capsys):
    path = tmp_path / "latin.toml"
    path.write_bytes(b'name = "caf\xe9"\n')
    refused(capsys, ["check", str(path)], str(path), "not UTF-8")


def test_an_oversized_box_is_reported_as_given(tmp_path, capsys):
    box = "[[boxes]]\ncenter = [0.6, 0.5, 0.5]\nsize = [2e-9, 1e-9, 0.5]\n"
    path = scenario(tmp_path, GOOD + box)
    refused(capsys, ["check", path], "boxes[0]: 'size'", "[2e-09, 1e-09, 0.5]")


def test_write_errors_name_the_output_not_the_temporary_file(tmp_path, monkeypatch):
    def full(fd):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(atomic.os, "fsync", full)
    out = tmp_path / "out.json"
    with pytest.raises(OSError) as info:
        atomic.write_text_atomic(out, "{}")
    assert info.value.filename == str(out) and info.value.errno == errno.ENOSPC
    assert list(tmp_path.iterdir()) == []


def test_write_errors_are_one_line(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(atomic.os, "replace", lambda a, b: (_ for _ in ()).throw(OSError(5, "I/O")))
    out = tmp_path / "arm.urdf"
    line = refused(capsys, ["urdf", "--out", str(out)], str(out), "I/O")
    assert ".tmp" not in line and list(tmp_path.iterdir()) == []


def never_plan(*a, **k):
    raise AssertionError("planned before the output was checked")


@pytest.mark.parametrize("command", ["plan", "animate"])
def test_an_unwritable_folder_is_refused_before_planning(command, tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(plan_run, "run_plan", never_plan)
    monkeypatch.setattr(animate_run, "run_plan", never_plan)
    monkeypatch.setattr(cli_args.os, "access", lambda p, mode: Path(p) != tmp_path)
    name = "x.json" if command == "plan" else "x.gif"  # plan writes JSON, animate a GIF
    out = tmp_path / "new" / name
    refused(capsys, [command, "paper-5.1", "--out", str(out)], str(out), "not writable")
    (tmp_path / "f").write_text("")
    out = tmp_path / "f" / name
    refused(capsys, [command, "paper-5.1", "--out", str(out)], "is a file, not a folder")


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write anywhere")
def test_a_read_only_folder_is_refused(tmp_path, capsys):
    (tmp_path / "ro").mkdir(mode=0o555)
    refused(capsys, ["urdf", "--out", str(tmp_path / "ro" / "a" / "x.urdf")], "not writable")


def test_output_folders_are_created_for_every_command(tmp_path):
    out = tmp_path / "a" / "b" / "plan.json"
    assert main(["plan", "paper-5.1", "--backend", "analytic", "--out", str(out)]) == 0
    assert out.is_file()
    cli_args.output_folder(str(tmp_path / "c" / "d"))  # missing: accepted, made on writing
    cli_args.output_path(str(tmp_path / "e" / "f.md"))


@pytest.mark.parametrize("planners", [",", "", " , ,"])
@pytest.mark.parametrize("robot", [[], ["--robot", "ur5"]])
def test_bench_refuses_an_empty_planner_list_before_writing(planners, robot, tmp_path, capsys):
    argv = ["bench", "obstacles", "--quick", "--planners", planners, "--out-dir", str(tmp_path)]
    refused(capsys, argv + robot, "--planners", "names no planner")
    assert files(tmp_path) == []


BIG = str(2**64 - 1)


@pytest.mark.parametrize(
    "argv",
    [
        ["plan", "paper-5.1", "--planner", "rrtconnect", "--seed", BIG],
        ["plan", "paper-5.1", "--seed", str(2**31 - 1)],
        ["scenarios", "--seed", BIG],
        ["sweep", "paper-5.1", "--param", "b=1.0", "--seeds", BIG],
    ],
)
def test_a_seed_outside_the_one_range_is_refused(argv, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(plan_run, "run_plan", never_plan)
    refused(capsys, argv, "seed", str(2**31 - 2))
    assert files(tmp_path) == []


def test_a_task_refuses_a_seed_outside_the_range():
    from repro.errors import ReproError
    from repro.runs.task import Task

    assert Task.make("paper-5.1", "improved", 2**31 - 2, "analytic").seed == 2**31 - 2
    for bad in (-1, 2**31 - 1, 2**64 - 1, 1.5, True):
        with pytest.raises(ReproError, match="seed"):
            Task.make("paper-5.1", "improved", bad, "analytic")


@pytest.mark.parametrize(
    "argv",
    [
        ["reproduce"],
        ["tables", "table5"],
        ["calibrate"],
        ["identify", "--draws", "10"],
        ["bench", "obstacles", "--quick"],
    ],
)
def test_a_results_folder_that_is_a_file_is_refused_before_planning(
    argv, tmp_path, monkeypatch, capsys
):
    import repro.cli.bench as bench
    import repro.paper.calibrate as calibrate
    import repro.paper.identify.forward as forward
    import repro.paper.targets as targets

    for module in (bench, calibrate, forward, targets):
        monkeypatch.setattr(module, "execute", never_plan)
    (tmp_path / "results").write_text("")
    refused(
        capsys,
        [*argv, "--out-dir", str(tmp_path), "--results", "results"],
        "results",
        "is a file, not a folder",
    )


@pytest.mark.parametrize(
    ("argv", "wanted"),
    [
        (["compare", "paper-5.1", "--seeds", "0,0,0", "--out", "c"], "0 is given twice"),
        (["sweep", "paper-5.1", "--param", "b=1.0", "--seeds", "1,1,1,0"], "1 is given twice"),
        (
            [
                "compare",
                "paper-5.1",
                "--planners",
                "improved",
                "--planners",
                "baseline",
                "--out",
                "c",
            ],
            "twice",
        ),
        (
            ["bench", "obstacles", "--quick", "--planners", "improved", "--planners", "rrtconnect"],
            "twice",
        ),
        (["compare", "paper-5.1", "--planners", "improved,improved", "--out", "c"], "given twice"),
    ],
)
def test_duplicates_are_refused_before_any_plan(argv, wanted, tmp_path, monkeypatch, capsys):
    """A seed or planner given twice would count one plan as several runs."""
    monkeypatch.chdir(tmp_path)
    refused(capsys, [*argv, "--out-dir", str(tmp_path)] if argv[0] == "bench" else argv, wanted)
    assert files(tmp_path) == []


def test_the_api_refuses_duplicates_and_a_string_for_a_list():
    import repro

    with pytest.raises(repro.ReproError, match="'improved' is given twice"):
        repro.compare("paper-5.1", planners=["improved", "improved"])
    with pytest.raises(repro.ReproError, match="0 is given twice"):
        repro.compare("paper-5.1", seeds=[0, 0])
    with pytest.raises(repro.ReproError, match="1.0 is given twice"):
        repro.sweep("paper-5.1", grid={"b": [1.0, 1.0]})
    with pytest.raises(repro.ReproError, match="give a list of values"):
        repro.sweep("paper-5.1", grid={"b": "12"})


def test_workers_are_capped_with_a_note_and_draws_bounded(tmp_path, monkeypatch, capsys):
    """``--workers 10000`` once forked thousands of processes on two cores."""
    from repro.cli.args import workers
    from repro.runs.bounds import WORKERS_PER_CORE, pool_size

    cap = WORKERS_PER_CORE * (os.cpu_count() or 1)
    assert workers("10000") == cap and "capped at" in capsys.readouterr().err
    assert workers("1") == 1 and capsys.readouterr().err == ""
    assert pool_size(10000, 3) == 3 and pool_size(None, 10**6) == (os.cpu_count() or 1)
    assert pool_size(10**6, 10**6) == cap
    monkeypatch.chdir(tmp_path)
    refused(capsys, ["identify", "--draws", "1000000000"], "--draws", "10000")
    assert files(tmp_path) == []


def test_a_sweep_refuses_a_fifo_for_its_results_file(tmp_path, monkeypatch, capsys):
    """``repro sweep --out FIFO`` once blocked for ever in ``open()``."""
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    refused(capsys, ["sweep", "paper-5.1", "--param", "b=1.0", "--out", str(fifo)], "FIFO")


def box_scenario(folder: Path, centre: tuple[float, float, float], size: str) -> Path:
    """A scenario file with one box of ``size`` (TOML numbers) at ``centre``."""
    path = folder / "box.toml"
    path.write_text(
        f'name = "box"\ngoal = [0.2, -0.15, 0.72]\n[[boxes]]\ncenter = {list(centre)}\n'
        f"size = [{size}]\n"
    )
    return path


def test_a_box_too_small_for_its_balls_is_refused_like_a_zero_radius(tmp_path, capsys):
    """A box of side 1e-200 once became a ball of radius 0.0 (a pybullet traceback)."""
    path = box_scenario(tmp_path, (0.6, 0.0, 0.3), "1e-200, 1e-200, 1e-200")
    refused(capsys, ["check", str(path)], "boxes[0]", "radius 0")


@pytest.mark.parametrize(
    ("field", "value", "wanted"),
    [
        ("s_sum", -5, "s_sum -5"),
        ("dtheta_sum", -1e9, "dtheta_sum"),
        ("min_clearance", -3.0, "passes through a ball"),
        ("success", "false", "is not true or false"),
        ("final_distance", 5.0, "past its tolerance"),
        ("min_clearance", 1e400, "is not a distance"),
        ("seed", 77, "planned again"),
        ("planner", "baseline", "planned again"),
    ],
)
def test_a_hand_edited_cache_line_is_planned_again(field, value, wanted, tmp_path, capsys):
    """Impossible values in a results file once went straight into compare.md."""
    import json

    import repro

    out = tmp_path / "sweep.jsonl"
    (first,) = repro.sweep("paper-5.1", out=out)
    line = json.loads(out.read_text())
    line[field] = value
    out.write_text(json.dumps(line) + "\n")
    (again,) = repro.sweep("paper-5.1", out=out)
    assert wanted in capsys.readouterr().err
    assert again.s_sum == first.s_sum and again.min_clearance == first.min_clearance
    assert again.dtheta_sum == first.dtheta_sum


def test_a_start_that_grazes_a_ball_is_named_as_in_contact(tmp_path, capsys):
    """A start within the checker's tolerance of a ball was once reported as "no path"."""
    import numpy as np

    wrist, elbow = np.array([0.45212, 0.14909, -0.43307]), np.array([0.4318, 0.14909, 0.0])
    away = (wrist - elbow) / np.linalg.norm(wrist - elbow)
    radius = 0.1
    centre = wrist + away * (radius + 0.05 + 5e-7)  # 0.5 micrometre past the link radius
    path = tmp_path / "graze.toml"
    path.write_text(
        'name = "graze"\ngoal = [0.2, -0.15, 0.72]\n[[obstacles]]\n'
        f"center = [{float(centre[0])!r}, {float(centre[1])!r}, {float(centre[2])!r}]\n"
        f"radius = {radius}\n"
    )
    refused(capsys, ["check", str(path)], "'start' puts the arm in contact", "forearm")


def test_a_fifo_given_as_a_scenario_is_named_as_one(tmp_path, capsys):
    fifo = tmp_path / "scenario.toml"
    os.mkfifo(fifo)
    refused(capsys, ["check", str(fifo)], "not a regular file (a FIFO or device)")


@pytest.mark.parametrize("sub", ["", "sub"])
def test_identify_names_an_output_folder_that_is_a_file(sub, tmp_path, capsys):
    afile = tmp_path / "afile"
    afile.write_text("mine\n")
    out = afile / sub if sub else afile
    refused(capsys, ["identify", "--out", str(out), "--no-forward"], "is a file, not a folder")
    assert afile.read_text() == "mine\n"


def test_a_run_refused_before_any_plan_leaves_no_empty_results_file(tmp_path):
    """A refused --scheduler once left an empty results file behind."""
    from repro.errors import ReproError
    from repro.runs.store import ResultLines

    out = tmp_path / "sweep.jsonl"
    with pytest.raises(ReproError, match="cannot connect"):
        with ResultLines(out).hold():
            raise ReproError("--scheduler tcp://nowhere: cannot connect")
    assert not out.exists()
    out.write_text("")  # the user's own empty file is theirs: kept
    with ResultLines(out).hold():
        pass
    assert out.exists()


@pytest.mark.parametrize(
    ("kw", "wanted"),
    [
        ({"seeds": range(10**8)}, "more than 100,000"),
        ({"seeds": "012"}, "give a list of integers"),
        ({"workers": "2"}, "workers '2'"),
        ({"workers": 0}, "workers 0"),
        ({"progress": 1}, "progress 1"),
    ],
)
def test_the_api_refuses_wrong_types_with_the_commands_messages(kw, wanted):
    """Wrong types once raised raw TypeError, ValueError, or MemoryError after 12 s."""
    import repro

    with pytest.raises(repro.ReproError, match=wanted):
        repro.compare("paper-5.1", **kw)


def test_the_api_refuses_an_out_of_the_wrong_kind(tmp_path):
    import repro

    afile = tmp_path / "afile"
    afile.write_text("")
    with pytest.raises(repro.ReproError, match="is a file, not a folder"):
        repro.compare("paper-5.1", out=afile)
    with pytest.raises(repro.ReproError, match="is a folder; give a results file"):
        repro.sweep("paper-5.1", out=tmp_path)
    with pytest.raises(repro.ReproError, match="give a path"):
        repro.sweep("paper-5.1", out=3)


@pytest.mark.slow
def test_names_in_any_encoding_are_printed_and_written(tmp_path):
    """A non-UTF-8 byte in --out once crashed compare after planning everything; an ASCII
    terminal once made `repro check` of a non-ASCII name a traceback."""
    import subprocess
    import sys

    scenario = tmp_path / "ü.toml"
    scenario.write_text('name = "tëst ü"\ngoal = [0.2, -0.15, 0.72]\n')
    env = dict(os.environ, PYTHONIOENCODING="ascii")
    run = subprocess.run(
        [sys.executable, "-m", "repro.cli", "check", str(scenario)],
        env=env,
        capture_output=True,
        timeout=120,
    )
    assert run.returncode == 0 and b"t\\xebst" in run.stdout, run.stderr
    out = os.fsencode(tmp_path) + b"/bad\xffname"
    run = subprocess.run(
        [sys.executable, "-m", "repro.cli", "compare", "paper-5.1", "--out", out, "--no-progress"],
        capture_output=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    assert b"bad\\xffname" in open(out + b"/compare.md", "rb").read()


@pytest.mark.slow
def test_a_box_that_covers_too_many_balls_is_refused_at_once(tmp_path, capsys):
    """One long thin box once became 32,768 balls and a check that did not end."""
    path = box_scenario(tmp_path, (0.6, 3.0, 0.3), "0.01, 600, 0.01")
    refused(capsys, ["check", str(path)], "32,768 obstacle balls", "more than 10,000")


def test_numpy_seeds_are_plain_seeds():
    import numpy as np

    import repro

    c = repro.compare("paper-5.1", planners=["improved"], seeds=np.array([0, 1]))
    assert sorted(r.seed for r in c.records) == [0, 1]


WRONG = [None, 3.5, "x", [], {}, object(), b"x", -1, True, float("nan"), 10**30, ("improved",)]
"""Values of every wrong type an API argument may be given."""


@pytest.mark.slow
@pytest.mark.parametrize(
    "name,base",
    [
        ("plan", {"scenario": "paper-5.1", "backend": "analytic"}),  # a plan a tenth as dear
        ("sweep", {"scenarios": "paper-5.1"}),
        ("compare", {"scenarios": "paper-5.1", "planners": ("improved",)}),
        ("load_scenario", {"spec": "paper-5.1"}),
    ],
)
def test_every_api_argument_of_a_wrong_type_is_refused_as_repro_error(
    name, base, tmp_path, monkeypatch
):
    """Wrong types (a list for a planner, a number for scenarios, a float for a grid)
    once raised raw TypeError or AttributeError from deep inside."""
    import inspect

    import repro

    monkeypatch.chdir(tmp_path)
    f = getattr(repro, name)
    escaped = []
    for arg, p in inspect.signature(f).parameters.items():
        for value in WRONG:
            kw = {**base, ("b" if p.kind is p.VAR_KEYWORD else arg): value}
            try:
                f(**kw)
            except repro.ReproError:
                pass
            except Exception as exc:  # noqa: BLE001 - what the test looks for
                escaped.append(f"{name}({arg}={value!r}): {type(exc).__name__}: {exc}")
    assert escaped == []


@pytest.mark.parametrize(
    "argv,wanted",
    [
        (["plan", "paper-5.1", "--set", "lamda=0.03"], "did you mean step (the paper's λ)?"),
        (["plan", "paper-5.1", "--set", "lambda=0.03"], "did you mean step (the paper's λ)?"),
        (["plan", "paper-5.1", "--set", "rho0_from=center"], "did you mean centre"),
    ],
)
def test_british_and_greek_spellings_get_a_did_you_mean(argv, wanted, capsys):
    """``centre`` once got no "did you mean center?" though the tool writes "centre", and
    ``lamda`` no hint that the paper's λ is ``step``."""
    refused(capsys, argv, wanted)


def test_a_ball_given_a_centre_is_told_the_keys_spelling(tmp_path, capsys):
    bad = tmp_path / "c.toml"
    bad.write_text('name="x"\ngoal=[0.3,-0.15,0.72]\n[[obstacles]]\ncentre=[0.5,0,0]\nradius=0.1\n')
    refused(capsys, ["check", str(bad)], "unknown key 'centre'; did you mean center")


def test_a_sweep_refuses_a_scenario_given_twice(tmp_path, monkeypatch, capsys):
    """``sweep paper-5.1 paper-5.1`` once counted each plan twice ("each cell pools 6
    plans" with 6 in the file), as did a folder and one of its files."""
    import repro

    monkeypatch.chdir(tmp_path)
    argv = ["sweep", "paper-5.1", "paper-5.1", "--param", "b=0.5,1", "--out", "d.jsonl"]
    refused(capsys, argv, "given twice; give each scenario once")
    assert files(tmp_path) == []
    with pytest.raises(repro.ReproError, match="given twice"):
        repro.sweep(["paper-5.1", "paper-5.1"])


@pytest.mark.parametrize(
    "argv,wanted",
    [
        (["plan", "paper-5.1", "--out", ""], "an empty output path; give a file name"),
        (["sweep", "paper-5.1", "--figure", "adir/"], "a folder; give a file stem"),
        (["scenarios", "random", "--balls", "1", "--prefix", ""], "an empty prefix"),
    ],
)
def test_small_wording_cases_are_named(argv, wanted, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    refused(capsys, argv, wanted)
    assert files(tmp_path) == []


def test_a_fifo_given_for_an_output_folder_is_named_as_one(tmp_path, capsys):
    fifo = tmp_path / "ff"
    os.mkfifo(fifo)
    refused(capsys, ["compare", "paper-5.1", "--out", str(fifo)], "is a FIFO or device, not a")


def test_a_plan_written_to_a_pictures_name_is_refused_with_the_two_commands(tmp_path, capsys):
    """``repro plan ... --out p.png`` once wrote JSON into p.png."""
    out = tmp_path / "p.png"
    refused(capsys, ["plan", "paper-5.1", "--out", str(out)], "writes its plan as JSON",
            "p.json, then draw it with repro show", "--out")
    assert not out.exists()


def test_a_sweep_figure_named_with_its_suffix_is_taken_as_its_stem(tmp_path, capsys):
    """``--figure sw.png`` once wrote sw.png.png."""
    args = [
        "sweep", "paper-5.1", "--param", "b=1.0", "--backend", "analytic", "--no-progress",
        "--out", str(tmp_path / "s.jsonl"), "--figure", str(tmp_path / "sw.png"),
    ]
    assert main(args) == 0
    capsys.readouterr()
    assert (tmp_path / "sw.png").is_file() and (tmp_path / "sw.pdf").is_file()
    assert not (tmp_path / "sw.png.png").exists()


@pytest.mark.parametrize(
    "argv,wanted",
    [
        (["sweep", "paper-5.1", "--keep"], "unrecognized arguments: --keep"),
        (["bench", "obstacles", "--robot", "ur5", "--scheduler=tcp://h:1"], "--scheduler is for"),
        (["bench", "obstacles", "--robot", "ur5", "--ompl-iterations=9"], "--ompl-iterations is"),
        (["plan", "paper-5.1", "--robot", "ur5", "--backend=analytic"], "--backend analytic"),
    ],
)
def test_an_option_typed_with_equals_or_abbreviated_is_judged_as_typed_whole(argv, wanted, capsys):
    """``--keep`` once meant ``--keep-paths`` and ``--scheduler=...`` slipped past a check
    that looked for the bare word in sys.argv."""
    refused(capsys, argv, wanted)


def test_benchmark_mbm_refuses_a_study_too_large_before_building_it(capsys):
    """``--seeds 0-99999`` once spent a minute in a quadratic duplicate check and then
    had no cap on its task count."""
    refused(capsys, ["benchmark-mbm", "--seeds", "0-99999"], "up to 308000000 plans", "more than")


def test_a_long_list_of_seeds_is_checked_for_repeats_in_linear_time():
    from repro.errors import ReproError
    from repro.runs.bounds import check_distinct

    check_distinct(list(range(100_000)), "seeds")  # a quadratic check took minutes
    with pytest.raises(ReproError, match="given twice"):
        check_distinct([*range(1000), 7], "seeds")
    with pytest.raises(ReproError, match="given twice"):
        check_distinct([[1, 2], [1, 2]], "grid")  # unhashable values too


def test_export_of_a_folder_names_the_results_files_inside_it(tmp_path, capsys):
    """``repro export DIR`` once said only "is a folder", not DIR/compare.jsonl."""
    (tmp_path / "compare.jsonl").write_text("")
    refused(capsys, ["export", str(tmp_path), "--csv", str(tmp_path / "x.csv")],
            "is a folder", "compare.jsonl")
