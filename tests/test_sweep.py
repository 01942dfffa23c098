import json
import os
import signal
import subprocess
import sys
import time
from importlib import resources

import numpy as np
import pytest
from numpy.testing import assert_allclose

from repro.benchmark import paired, suite_tasks, t_interval, wilson, write_figures, write_markdown
from repro.cli import main
from repro.errors import ReproError
from repro.sweep import SweepTask, read_done, run_sweep

TOML51 = (resources.files("repro.scenarios") / "paper-5.1.toml").read_text()
TOML52 = (resources.files("repro.scenarios") / "paper-5.2.toml").read_text()


def tasks(n_seeds=3):
    return [
        SweepTask(text, name, planner, seed)
        for text, name in ((TOML51, "paper-5.1"), (TOML52, "paper-5.2"))
        for planner in ("improved", "baseline")
        for seed in range(n_seeds)
    ]


def comparable(records):
    out = []
    for r in records:
        r = json.loads(json.dumps(r))
        r["result"].pop("plan_s")
        out.append(r)
    return sorted(out, key=lambda r: r["task_id"])


def test_resume_skips_finished_tasks(tmp_path):
    out = tmp_path / "s.jsonl"
    first = run_sweep(tasks(2)[:4], out, workers=1, progress=False)
    lines = out.read_text().splitlines()
    assert len(lines) == 4
    again = run_sweep(tasks(2), out, workers=1, progress=False)
    assert len(out.read_text().splitlines()) == 8  # only the four new tasks were added
    assert comparable(again[:4]) == comparable(first)


def test_torn_last_line_is_dropped(tmp_path):
    out = tmp_path / "s.jsonl"
    run_sweep(tasks(1)[:2], out, workers=1, progress=False)
    with open(out, "ab") as fh:
        fh.write(b'{"task_id": "abc", "task": {')  # a write cut short by a kill
    done = read_done(out)
    assert len(done) == 2 and out.read_bytes().endswith(b"}\n")
    records = run_sweep(tasks(1), out, workers=1, progress=False)
    assert len(records) == 4
    assert [json.loads(line)["task_id"] for line in out.read_text().splitlines()]


def test_kill_minus_nine_loses_only_tasks_in_flight(tmp_path):
    out = tmp_path / "k.jsonl"
    code = (
        "import sys; from repro.sweep import run_sweep\n"
        f"sys.path.insert(0, {os.path.dirname(__file__)!r})\n"
        "from test_sweep import tasks\n"
        f"run_sweep(tasks(8), {str(out)!r}, workers=1, progress=False)\n"
    )
    proc = subprocess.Popen([sys.executable, "-c", code])
    deadline = time.time() + 60
    while time.time() < deadline:
        if out.exists() and len(out.read_bytes().splitlines()) >= 3:
            break
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    n_before = len(read_done(out))
    assert 3 <= n_before < 32
    records = run_sweep(tasks(8), out, workers=2, progress=False)
    lines = out.read_text().splitlines()
    assert len(records) == 32 and len(lines) == 32
    assert len({json.loads(line)["task_id"] for line in lines}) == 32


def test_same_results_with_one_two_workers_and_dask(tmp_path):
    distributed = pytest.importorskip("distributed")
    ts = tasks(2)
    one = run_sweep(ts, tmp_path / "1.jsonl", workers=1, progress=False)
    two = run_sweep(ts, tmp_path / "2.jsonl", workers=2, progress=False)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:  # real worker processes: tasks are pickled and shipped
        dask = run_sweep(
            ts, tmp_path / "d.jsonl", scheduler=cluster.scheduler_address, progress=False
        )
    assert comparable(one) == comparable(two) == comparable(dask)
    assert len(dask) == len(ts)


def test_rrtconnect_results_do_not_depend_on_workers_or_order(tmp_path):
    pytest.importorskip("ompl")
    ts = [
        SweepTask(TOML52, "paper-5.2", p, s, rrt_iterations=3000)
        for p in ("rrtconnect", "rrtconnect-simplify")
        for s in range(3)
    ]
    one = run_sweep(ts, tmp_path / "1.jsonl", workers=1, progress=False)
    two = run_sweep(ts[::-1], tmp_path / "2.jsonl", workers=2, progress=False)
    assert not any(r["result"]["time_guard_hit"] for r in one + two)
    assert comparable(one) == comparable(two)


def test_a_corrupt_middle_line_costs_only_its_task(tmp_path):
    out = tmp_path / "s.jsonl"
    run_sweep(tasks(1)[:3], out, workers=1, progress=False)
    lines = out.read_text().splitlines()
    lines[1] = lines[1][:20]  # damaged in the middle
    out.write_text("\n".join(lines) + "\n")
    assert len(read_done(out)) == 2
    assert len(run_sweep(tasks(1)[:3], out, workers=1, progress=False)) == 3


def test_a_file_that_is_not_a_sweep_is_refused(tmp_path):
    other = tmp_path / "notes.md"
    other.write_text("# my notes\nkeep me\n")
    with pytest.raises(ReproError, match="not a sweep results file"):
        run_sweep(tasks(1)[:1], other, workers=1, progress=False)
    assert other.read_text() == "# my notes\nkeep me\n"


def test_a_failing_task_keeps_finished_work(tmp_path):
    out = tmp_path / "s.jsonl"
    good = tasks(1)[:2]
    bad = SweepTask(TOML51, "paper-5.1", "no-such-planner", 0)
    with pytest.raises(ReproError, match="unknown planner"):
        run_sweep(good + [bad], out, workers=2, progress=False)
    assert len(read_done(out)) >= 1
    assert len(run_sweep(good, out, workers=1, progress=False)) == 2


def test_wilson_and_t_interval():
    assert_allclose(wilson(5, 10), (0.5, 0.2366, 0.7634), atol=1e-4)
    p, lo, hi = wilson(0, 10)
    assert p == 0 and lo == 0 and abs(hi - 0.2775) < 1e-4
    p, lo, hi = wilson(10, 10)
    assert p == 1 and abs(hi - 1) < 1e-12 and abs(lo - 0.7225) < 1e-4
    m, lo, hi = t_interval([1.0, 2.0, 3.0])
    assert m == 2.0 and abs(hi - m - 2.4841) < 1e-3


def test_benchmark_outputs_on_a_small_suite(tmp_path):
    pytest.importorskip("ompl")
    ts = suite_tasks(2, seed=3, counts=(1, 2), rrt_iterations=2000)
    records = run_sweep(ts, tmp_path / "b.jsonl", workers=2, progress=False)
    md = write_markdown(records, tmp_path / "B.md", "repro bench test", 1.0, 2, len(ts))
    text = md.read_text()
    assert "Wilson" in text and "| rrtconnect-simplify |" in text and "improved − baseline" in text
    for p in write_figures(records, tmp_path):
        assert p.stat().st_size > 1000
    d = paired(records, "improved", "rrtconnect", "dx_sum", 1)
    assert len(d) <= 2


def test_rrtconnect_paths_are_valid():
    pytest.importorskip("ompl")
    from test_planners import dense_check

    from repro.planners.rrtconnect import plan_rrtconnect
    from repro.scenario import load_scenario
    from repro.world import AnalyticWorld

    s = load_scenario("paper-5.2")
    world = AnalyticWorld(s.balls)
    for simplify in (False, True):
        r = plan_rrtconnect(world, s.goal, s.start, seed=0, simplify=simplify, iterations=3000)
        assert r.success, r.reason
        assert r.final_distance < 1e-3
        dense_check(world, r.joints)
        assert (
            r.extra["dense_dx_sum"]
            >= np.sum(np.linalg.norm(np.diff(r.end_points, axis=0), axis=1)) - 1e-9
        )


def test_sweep_cli_heatmap_and_errors(tmp_path, capsys):
    out = tmp_path / "s.jsonl"
    argv = [
        "sweep",
        "paper-5.1",
        "--param",
        "b=0.5,1.0",
        "--param",
        "selection=min_force,eq17",
        "--seeds",
        "0-1",
        "--out",
        str(out),
        "--figure",
        str(tmp_path / "h"),
        "--markdown",
        str(tmp_path / "h.md"),
        "--workers",
        "1",
        "--no-progress",
    ]
    assert main(argv) == 0
    assert len(out.read_text().splitlines()) == 8
    assert (tmp_path / "h.png").stat().st_size > 1000
    md = (tmp_path / "h.md").read_text()
    assert "| b | selection=min_force | selection=eq17 |" in md and "| 0.5 | 100 % | 100 % |" in md
    assert main(["sweep", "paper-5.1", "--param", "bb=1", "--out", str(out)]) == 2
    assert main(["sweep", "paper-5.1", "--param", "b=x", "--out", str(out)]) == 2
    assert main(["sweep", "paper-5.1", "--out", str(out)]) == 2
    assert "at least one --param" in capsys.readouterr().err


def test_animation_gif_and_bad_suffix(tmp_path, capsys):
    from PIL import Image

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

    from repro.animate import animate

    if animation.writers.is_available("ffmpeg"):
        pytest.skip("ffmpeg is installed here")
    with pytest.raises(ReproError, match="needs ffmpeg"):
        animate(
            {"joints": [[0] * 6], "end_points": [[0, 0, 0]], "scenario_data": {}},
            tmp_path / "a.mp4",
        )
