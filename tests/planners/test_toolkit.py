"""The plug-in toolkit: a seeded sampler within the limits, interpolation, collision and
motion checks that include the limits, a shortcut smoother, all counted on the query's
checker; and ``repro plugin new``, whose template installs with pip and runs in
``repro compare``."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from repro import toolkit
from repro.planners.motion import Checker
from repro.planners.plugins import Query
from repro.robot.ik import goal_configurations
from repro.scenarios.load import load_scenario
from repro.world import open_world

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture
def query():
    sc = load_scenario("paper-5.2")
    with open_world("analytic", sc.balls, sc.params().link_radius) as world:
        goals = goal_configurations(np.asarray(sc.goal), Checker(world).colliding)
        yield Query(sc.goal, sc.start, sc.name, goals, tuple(sc.balls), Checker(world))


def test_the_sampler_is_seeded_and_stays_within_the_limits(query):
    lo, hi = toolkit.limits(query)
    a = [toolkit.sample_fn(query, np.random.default_rng(7))() for _ in range(500)]
    b = [toolkit.sample_fn(query, np.random.default_rng(7))() for _ in range(500)]
    assert np.array_equal(a, b)
    assert np.all((np.array(a) >= lo) & (np.array(a) <= hi))
    assert query.checker.checks == 0


def test_collision_and_motion_checks_include_the_limits_and_are_counted(query):
    """``checker.colliding`` once looked at the balls alone: a plug-in failed with "state
    1 leaves joint 3's range"."""
    collides, free = toolkit.collision_fn(query), toolkit.motion_fn(query)
    lo, hi = toolkit.limits(query)
    outside = hi + 0.1
    assert not query.checker.colliding(outside)  # the checker alone: no ball there
    assert collides(outside) and query.checker.checks == 1  # the limits cost no check
    start = np.asarray(query.start)[:3]
    assert not collides(start) and query.checker.checks == 2
    assert not free(start, outside) and query.checker.motion_checks == 0
    g = next(g for g in query.goal_configurations if query.checker.free(start, g))
    assert free(start, g)


def test_extend_interpolates_at_the_resolution(query):
    qa, qb = np.zeros(3), np.array([0.5, -0.2, 0.05])
    steps = toolkit.extend_fn(0.1)(qa, qb)
    assert len(steps) == 5 and np.allclose(steps[-1], qb)
    assert np.max(np.abs(np.diff(np.vstack([qa, steps]), axis=0))) <= 0.1 + 1e-12
    with pytest.raises(ValueError, match="positive"):
        toolkit.extend_fn(0.0)


def test_shortcut_keeps_the_ends_and_every_move_free(query):
    start = np.asarray(query.start)[:3]
    g = next(g for g in query.goal_configurations if query.checker.free(start, g))
    path = [start + t * (g - start) for t in np.linspace(0, 1, 12)]
    short = toolkit.shortcut(path, query, np.random.default_rng(0))
    assert len(short) < len(path)
    assert np.array_equal(short[0], path[0]) and np.array_equal(short[-1], path[-1])
    free = toolkit.motion_fn(query)
    assert all(free(a, b) for a, b in zip(short, short[1:], strict=False))


@pytest.mark.slow  # a pip install (a build in a fresh environment) and a compare
def test_a_new_plug_in_installs_with_pip_and_runs_in_repro_compare(tmp_path):
    env = dict(os.environ, PYTHONPATH=str(REPO))
    run = [sys.executable, "-m", "repro.cli"]
    made = subprocess.run(
        [*run, "plugin", "new", "my-rrt", "--folder", str(tmp_path / "my-rrt")],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert made.returncode == 0, made.stderr
    site = tmp_path / "site"
    pip = [sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target", str(site)]
    built = subprocess.run(
        [*pip, str(tmp_path / "my-rrt")], capture_output=True, text=True, timeout=600
    )
    assert built.returncode == 0, built.stderr
    env["PYTHONPATH"] = os.pathsep.join([str(REPO), str(site)])
    out = tmp_path / "c"
    compared = subprocess.run(
        [
            *run,
            "compare",
            "paper-5.1",
            "paper-5.2",
            "--planners",
            "improved,my-rrt",
            "--seeds",
            "0-2",
            "--backend",
            "analytic",
            "--no-progress",
            "--out",
            str(out),
        ],
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
    )
    assert compared.returncode == 0, compared.stderr
    md = (out / "compare.md").read_text()
    row = next(x for x in md.splitlines() if x.startswith("| my-rrt |"))
    assert row.split(" | ")[1].startswith(("3/3", "2/3")), row  # it solves, judged
    for arm, joints in (("ur5", 6), ("panda", 7)):  # the template plans any number of joints
        plan = tmp_path / f"{arm}.json"
        problem = REPO / "scenarios" / "mbm" / arm / "box" / "box-0001.toml"
        planned = subprocess.run(
            [*run, "plan", str(problem), "--planner", "my-rrt", "--out", str(plan)],
            capture_output=True,
            text=True,
            env=env,
            timeout=300,
        )
        assert planned.returncode == 0, planned.stderr  # seed 0 reaches the goal, re-checked
        rec = json.loads(plan.read_text())
        assert rec["robot"] == arm and rec["dense_valid"] is True
        assert {len(q) for q in rec["joints"]} == {joints}

    def new(name: str) -> subprocess.CompletedProcess:
        argv = [*run, "plugin", "new", name, "--folder", str(tmp_path / "my-rrt")]
        return subprocess.run(argv, capture_output=True, text=True, env=env, timeout=120)

    again = new("my-rrt")  # installed now: its name is taken
    assert again.returncode == 2 and "a planner of that name exists" in again.stderr
    again = new("other")
    assert again.returncode == 2 and "exists and is not an empty folder" in again.stderr


def test_a_plugin_name_too_long_for_a_file_leaves_nothing_behind(tmp_path, capsys):
    """``plugin new`` with a 246-character name once stopped at "File name too long" with
    a folder holding pyproject.toml left behind."""
    from repro.cli import main

    long = "a" * 246
    assert main(["plugin", "new", long, "--folder", str(tmp_path / "p")]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert "246 characters; give at most 64" in line
    assert list(tmp_path.iterdir()) == []


def disk_full_at_the_second_file(monkeypatch) -> None:
    """Make the template's second file write fail as a full disk does."""
    from repro.toolkit import template

    real, calls = template.write_text_atomic, []

    def second_fails(path, text):
        calls.append(path)
        if len(calls) == 2:
            raise OSError(28, "No space left on device")
        real(path, text)

    monkeypatch.setattr(template, "write_text_atomic", second_fails)


def test_a_plugin_that_cannot_be_written_leaves_no_half_written_folder(tmp_path, monkeypatch):
    """A write that fails after the first file (a full disk, say) leaves neither the folder
    nor its staging copy: the files are written aside and moved in whole."""
    from repro.toolkit import template

    disk_full_at_the_second_file(monkeypatch)
    with pytest.raises(template.ReproError, match="cannot write the plug-in there: No space"):
        template.write_template(tmp_path / "mine", "mine")
    assert list(tmp_path.iterdir()) == []


def test_a_plugin_is_written_into_the_empty_current_folder(tmp_path, monkeypatch):
    """``plugin new NAME --folder .`` in an empty folder writes there (a move of the whole
    folder onto ``.`` is impossible); a failure there leaves it empty again."""
    from repro.toolkit import template

    monkeypatch.chdir(tmp_path)
    written = template.write_template(Path("."), "here")
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(p.name for p in written)
    empty = tmp_path / "empty"
    empty.mkdir()
    disk_full_at_the_second_file(monkeypatch)
    with pytest.raises(template.ReproError, match="No space left"):
        template.write_template(empty, "there")
    assert list(empty.iterdir()) == []
