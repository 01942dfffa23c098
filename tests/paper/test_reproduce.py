import dataclasses
from pathlib import Path

import numpy as np
import pytest

import repro.paper.draw as paper_draw
import repro.paper.targets as targets
from repro.errors import ReproError
from repro.paper import data as paper_data
from repro.paper.config import PaperConfig
from repro.paper.figures import fig_arm, fig_bars, fig_bullet, fig_joints
from repro.paper.headline import headline, run_from_result
from repro.paper.tables import comparison_csv, comparison_markdown, table4_markdown, table4_rows
from repro.planners.params import PlannerParams
from repro.planners.problem import T0
from repro.runs.execute import execute
from repro.runs.record import Record, ScenarioData
from repro.runs.store import ResultDir
from repro.runs.task import Task


@pytest.fixture(scope="module")
def fixture_results(tmp_path_factory):
    """A small result set: a real success, a real jump-out run and a real failure."""
    tmp = tmp_path_factory.mktemp("res")
    tasks = [
        Task.make("paper-5.1", "improved", 0, "analytic"),
        Task.make("paper-5.1", "improved", 0, "analytic", {"b": 2.0}),
        Task.make("paper-5.2", "baseline", 0, "analytic", {"max_steps": 5}),
    ]
    return execute(tasks, ResultDir(tmp), workers=1, progress=False)


def test_fixture_has_success_jumpouts_and_failure(fixture_results):
    ok, jumps, failed = fixture_results
    assert ok.success and jumps.extreme_points and not failed.success


@pytest.mark.slow
def test_figure_builders_write_files(fixture_results, tmp_path):
    ok, jumps, failed = fixture_results
    paths = fig_arm(ok, tmp_path / "a", "t") + fig_joints(jumps, tmp_path / "j", "t")
    paths.append(fig_bullet(ok, tmp_path / "b", "t"))
    pairs = [(ok, failed), (jumps, ok), (failed, failed)]
    paths += fig_bars(pairs, "dx_sum", tmp_path / "bars", "t")
    assert len(paths) == 7
    for p in paths:
        assert p.is_file() and p.stat().st_size > 1000


def _record(success, s=44, th=3.55, dx=1.4616, ext=(), **kw):
    """A record made by hand (no plan behind it)."""
    fields = {
        "success": success,
        "reason": "reached the goal" if success else "failed",
        "planner": "improved",
        "scenario": "x",
        "seed": 0,
        "backend": "analytic",
        "s_sum": s,
        "dtheta_sum": th,
        "dx_sum": dx,
        "extreme_points": tuple(ext),
        "link_radius": 0.05,
        "goal_tolerance": 0.03,
        "final_distance": 0.0,
        "warnings": (),
        "params": PlannerParams(),
        "checks": 0,
        "motion_checks": 0,
        "joints": None,
        "end_points": None,
    }
    return Record(**{**fields, **kw})


def _fake(success, s=44, th=3.55, dx=1.4616, ext=()):
    return _record(success, s, th, dx, ext)


def test_comparison_table_layout_is_exact():
    pairs = [
        (_fake(True), _fake(False)),
        (_fake(True, 58, 4.47261, 1.32544, [21]), _fake(True, 53)),
    ]
    md = comparison_markdown(pairs, "cap").splitlines()
    assert md[4] == "| 1 | 44 (∞) | 3.5500 (∞) | 1.4616 (∞) | No (∞) |"
    assert md[5] == "| 2 | 58 (53) | 4.4726 (3.5500) | 1.3254 (1.4616) | Yes (No) |"
    assert comparison_csv(pairs).splitlines()[0].startswith("sn,scenario,improved_success")


def test_table4_rows_and_layout(fixture_results):
    _, jumps, _ = fixture_results
    rows = table4_rows(jumps)
    assert rows[:3] == [1, 2, 3] and rows[-1] == jumps.s_sum
    for e in jumps.extreme_points:
        assert e in rows
    md = table4_markdown(jumps, "cap")
    assert "| Steps | TT (x y z) [m] | Steps | TT (x y z) [m] |" in md and "←jump-out" in md


def test_headline_formula_on_the_papers_tables():
    h = headline(paper_data.TABLES)
    assert round(h["extreme"], 2) == 27.78 and round(h["failure"], 2) == 22.22
    assert (round(h["steps"], 2), round(h["angle"], 2), round(h["distance"], 2)) == (
        27.63,
        31.09,
        28.88,
    )
    assert h["n_both"] == 7


def test_headline_counts_failure_as_extreme():
    ok = run_from_result(_fake(True))
    bad = run_from_result(_fake(False))
    h = headline({5: [(ok, bad)], 6: [(ok, ok)]})
    assert h["extreme"] == 50.0 and h["failure"] == 50.0


def test_reproduce_includes_animations_and_skips_unchanged(tmp_path, monkeypatch):
    from repro.cli import main

    calls = []

    def fake_animate(result, out, **kw):
        calls.append(out)
        Path(out).parent.mkdir(parents=True, exist_ok=True)
        Path(out).write_bytes(b"GIF89a")
        return Path(out)

    monkeypatch.setattr(paper_draw, "animate", fake_animate)
    config = PaperConfig(
        results=tmp_path / "r",
        figures=tmp_path / "f",
        backend="analytic",
        workers=1,
        progress=False,
    )
    assert len(list(targets.build(config, ["animations"]))) == 2 and len(calls) == 2
    assert list(targets.build(config, ["animations"])) == [] and len(calls) == 2  # skipped
    monkeypatch.setattr(targets, "TARGETS", {**targets.TARGETS})
    seen = []
    for name in list(targets.TARGETS):
        targets.TARGETS[name] = dataclasses.replace(
            targets.TARGETS[name],
            needs=lambda c: [],
            draw=lambda c, records, n=name: seen.append(n) or [],
        )
    assert main(["reproduce", "--results", str(tmp_path / "r"), "--out", str(tmp_path / "f")]) == 0
    assert "animations" in seen and seen[-1] == "report" and "fig14" in seen and "table7" in seen


@pytest.mark.slow
def test_animation_gif_and_bad_suffix(tmp_path, capsys):
    from PIL import Image

    from repro.cli import main

    out = tmp_path / "a.gif"
    assert (
        main(["animate", "paper-5.1", "--backend", "analytic", "--frames", "8", "--out", str(out)])
        == 0
    )
    with Image.open(out) as im:
        assert im.n_frames == 8
    assert main(["animate", "paper-5.1", "--out", str(tmp_path / "a.avi")]) == 2
    assert "must end in .gif or .mp4" in capsys.readouterr().err


def test_animation_mp4_needs_ffmpeg(tmp_path):
    from matplotlib import animation

    from repro.viz.animate import animate

    if animation.writers.is_available("ffmpeg"):
        pytest.skip("ffmpeg is installed here")
    record = _record(
        True,
        joints=np.zeros((1, 6)),
        end_points=np.zeros((1, 3)),
        scenario_data=ScenarioData("x", (0.3, -0.15, 0.72), T0, ()),
    )
    with pytest.raises(ReproError, match="needs ffmpeg"):
        animate(record, tmp_path / "a.mp4")


def test_a_target_drawn_from_the_same_runs_is_not_drawn_again(tmp_path, monkeypatch):
    """The second build of a target with the same runs and code draws nothing; a changed
    or deleted output, or other runs, draw it again."""
    config = PaperConfig(
        results=tmp_path / "r",
        figures=tmp_path / "f",
        backend="analytic",
        workers=1,
        progress=False,
    )
    calls = []

    def draw(c, records):
        calls.append(len(records))
        out = c.figures / "x.txt"
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(f"{len(records)}\n")
        return [out]

    monkeypatch.setattr(targets, "TARGETS", {**targets.TARGETS})
    target = dataclasses.replace(targets.TARGETS["fig02"], draw=draw)
    targets.TARGETS["fig02"] = target
    assert len(list(targets.build(config, ["fig02"]))) == 1 and calls == [1]
    assert list(targets.build(config, ["fig02"])) == [] and calls == [1]
    (config.figures / "x.txt").write_text("edited\n")
    assert len(list(targets.build(config, ["fig02"]))) == 1 and calls == [1, 1]
    (config.figures / "x.txt").unlink()
    assert len(list(targets.build(config, ["fig02"]))) == 1 and calls == [1, 1, 1]
    two = dataclasses.replace(target, needs=lambda c: [c.task("paper-5.1"), c.task("paper-5.2")])
    targets.TARGETS["fig02"] = two
    assert len(list(targets.build(config, ["fig02"]))) == 1 and calls == [1, 1, 1, 2]
