"""What a reproduction sets up before it plans: the scenario sets, the output root, and
the optional extras its planners need."""

import importlib.util
import shutil
from pathlib import Path

import pytest

from repro.cli import main
from repro.errors import ReproError
from repro.paper.config import PaperConfig
from repro.paper.draw import _read_key
from repro.paper.targets import TARGETS, build
from repro.planners import registry
from repro.scenarios.families import TABLE_FAMILY

ROOT = Path(__file__).resolve().parents[2]


def test_missing_scenario_sets_are_generated_as_committed(tmp_path):
    config = PaperConfig(scenarios=tmp_path / "scenarios")
    written = config.ensure_scenarios()
    assert len(written) == 36  # 2 families x 3 tables x 6 scenarios
    for path in written:
        rel = path.relative_to(tmp_path)
        assert path.read_bytes() == (ROOT / rel).read_bytes(), rel
    assert config.ensure_scenarios() == []


def test_existing_scenario_files_are_left_alone(tmp_path):
    """Only the set holding the user's file is asked for: the other sets' files are written
    by the same loop, as the test above shows."""
    config = PaperConfig(scenarios=tmp_path)
    mine = Path(config.table_scenarios(6)[2])
    mine.parent.mkdir(parents=True)
    mine.write_text("# my own scenario\n")
    written = config.ensure_scenarios([(TABLE_FAMILY, 6)])
    assert mine not in written and len(written) == 5
    assert all(p.parent == mine.parent for p in written)
    assert mine.read_text() == "# my own scenario\n"


@pytest.mark.slow
def test_each_target_declares_the_scenario_files_its_runs_read(tmp_path):
    """Each target's runs can be listed from its declared sets alone (copied from the
    committed ones, which the tests above show the build writes).  Left out, for time:
    the report, which declares every set, and the calibration, whose fit plans only the
    built-in scenarios (its held-out runs read the declared table sets when it draws)."""
    for name, target in TARGETS.items():
        if name in ("report", "calibration"):
            assert target.sets and (name == "calibration" or target.verdict_scenarios)
            continue
        config = PaperConfig(scenarios=tmp_path / name, backend="analytic")
        folders = [config.set_folder(table, family) for family, table in target.sets]
        if target.verdict_scenarios:
            folders.append(config.scenarios / "verdicts")
        for folder in folders:
            shutil.copytree(ROOT / "scenarios" / folder.relative_to(config.scenarios), folder)
        target.needs(config)  # raises if a run reads a file that is not there


def test_a_build_writes_only_the_scenario_files_it_needs(tmp_path, monkeypatch):
    monkeypatch.setattr("repro.paper.targets.execute", lambda *a, **kw: [])
    config = PaperConfig(scenarios=tmp_path / "s", results=tmp_path / "r", figures=tmp_path / "f")
    for name in ("animations", "fig02"):
        with pytest.raises(KeyError):  # no records: the draw fails after the sets are written
            list(build(config, [name]))
    assert not (tmp_path / "s").exists()
    with pytest.raises(KeyError):
        list(build(config, ["table6"]))
    made = sorted(p.relative_to(tmp_path / "s").as_posix() for p in (tmp_path / "s").rglob("*"))
    assert made == ["table6", *(f"table6/s{i}.toml" for i in range(1, 7))]


@pytest.mark.parametrize(
    ("argv", "wanted"),
    [
        (["tables", "fig02"], "build it with `repro figures fig02`"),
        (["figures", "table5"], "build it with `repro tables table5`"),
        (["figures", "animations"], "build it with `repro reproduce animations`"),
        (["calibrate", "report"], "build it with `repro report`"),
        (["report", "calibration"], "build it with `repro calibrate`"),
        (["figures", "fig99"], "unknown target 'fig99'"),
    ],
)
def test_a_target_given_to_another_command_is_refused(argv, wanted, tmp_path, capsys):
    assert main([*argv, "--out-dir", str(tmp_path / "x")]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert wanted in line and "Traceback" not in line
    assert not (tmp_path / "x").exists()


def test_a_planner_without_its_extra_is_refused_before_any_work(monkeypatch):
    registry.require(["improved", "baseline"])
    real = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda name: None if name == "ompl" else real(name)
    )
    with pytest.raises(ReproError, match=r"'rrtconnect' needs the optional extra \[ompl\]"):
        registry.require(["improved", "rrtconnect"])


def test_bench_refuses_a_missing_extra_before_generating_scenarios(monkeypatch, capsys, tmp_path):
    real = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda name: None if name == "ompl" else real(name)
    )
    code = main(["bench", "obstacles", "--quick", "--out-dir", str(tmp_path / "b")])
    assert code == 2
    assert "pip install 'zhaolv-apf[ompl]'" in capsys.readouterr().err
    assert not (tmp_path / "b").exists()


def test_out_dir_that_is_a_file_is_refused(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "f").write_text("")
    assert main(["tables", "table5", "--out-dir", "f"]) == 2
    assert "--out-dir f: is a file" in capsys.readouterr().err


def test_a_damaged_animation_key_means_redraw(tmp_path):
    key = tmp_path / ".anim_paper-5.1.key"
    assert _read_key(key) is None
    key.write_bytes(b"\xff\xfe garbage")
    assert _read_key(key) is None
    key.write_text("0123abcd\n")
    assert _read_key(key) == "0123abcd"


@pytest.mark.slow
def test_out_dir_is_left_when_the_command_ends(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    out = tmp_path / "made"
    assert main(["tables", "table5", "--out-dir", str(out), "--backend", "analytic",
                 "--workers", "1", "--no-progress"]) == 0
    assert Path.cwd() == tmp_path and (out / "figures" / "table5.md").is_file()


def test_a_sweep_with_a_missing_extra_is_refused_before_any_file(monkeypatch, capsys, tmp_path):
    real = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda name: None if name == "ompl" else real(name)
    )
    out = tmp_path / "s.jsonl"
    argv = ["sweep", "paper-5.1", "--planner", "rrtconnect", "--param", "b=1", "--out", str(out)]
    assert main(argv) == 2
    assert "needs the optional extra [ompl]" in capsys.readouterr().err
    assert not out.exists()
