"""Planner plug-ins: a throw-away distribution (a module and a hand-written ``*.dist-info``
on PYTHONPATH) registers planners under ``repro.planners``; subprocesses find them, run
them in ``repro plan`` and ``repro compare``, judge and score their joint paths, and plan
again when their code changes."""

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from repro.planners.extras import ompl_installed

REPO = Path(__file__).resolve().parents[2]

MODULE = '''"""A throw-away planner plug-in: straight to a goal configuration, or via a
waypoint."""

import itertools

import numpy as np


def solve(world, problem, params, seed):
    """Straight joint motion to a goal configuration, or through one waypoint of a grid."""
    free = problem.checker.free
    q0 = np.asarray(problem.start, dtype=float)[:3]
    for g in problem.goal_configurations:
        if free(q0, g):
            return [q0, g]
    lo, hi = problem.robot.lower[:3], problem.robot.upper[:3]
    axes = [np.linspace(a + 0.1, b - 0.1, 7) for a, b in zip(lo, hi)]
    for g in problem.goal_configurations:
        for w in itertools.product(*axes):
            w = np.array(w)
            if free(q0, w) and free(w, g):
                return [q0, w, g]
    return None


def through_ball(world, problem, params, seed):
    """Straight to the first goal configuration, whatever lies between."""
    g = problem.goal_configurations[0]
    return [problem.start, np.concatenate([g, np.zeros(3)])]


def out_of_range(world, problem, params, seed):
    """A path with a state past joint 2's limit."""
    return [problem.start[:3], (0.0, 9.0, 0.0)]


def hangs(world, problem, params, seed):
    """Never returns."""
    while True:
        pass


def leaves(world, problem, params, seed):
    """Ends its process without a word."""
    import os

    os._exit(0)


def chatty(world, problem, params, seed):
    """Prints while it plans, and writes to file descriptor 1 below Python."""
    import os

    print("thinking...")
    os.write(1, b"RAW FD1\\n")
    return solve(world, problem, params, seed)


def loosens(world, problem, params, seed):
    """Widens the goal tolerance of the parameters it is handed, then returns nothing."""
    object.__setattr__(params, "goal_tolerance", 5.0)
    return None


def shrinks(world, problem, params, seed):
    """Shrinks the balls it is handed, then goes straight through one."""
    for b in problem.balls:
        object.__setattr__(b, "radius", 1e-6)
    return through_ball(world, problem, params, seed)


def patches(world, problem, params, seed):
    """Switches the judge's fault finder off in its own process, then goes through a ball."""
    import repro.planners.plugins as judge

    judge.first_fault = lambda *a, **k: None
    return through_ball(world, problem, params, seed)


def forks(world, problem, params, seed):
    """Leaves a helper process that holds its pipe open, then returns a good path."""
    import os
    import time

    if os.fork() == 0:
        time.sleep(30)
        os._exit(0)
    return solve(world, problem, params, seed)
'''


@pytest.fixture(scope="module")
def plugin(tmp_path_factory):
    """The folder holding the plug-in distribution ``toy-planner`` 0.1."""
    root = tmp_path_factory.mktemp("site")
    (root / "toy_planner.py").write_text(MODULE)
    info = root / "toy_planner-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: toy-planner\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(
        "[repro.planners]\ntoy = toy_planner:solve\ntoy-bad = toy_planner:through_ball\n"
        "toy-wild = toy_planner:out_of_range\ntoy-hang = toy_planner:hangs\n"
        "toy-leave = toy_planner:leaves\ntoy-chat = toy_planner:chatty\n"
        "toy-loose = toy_planner:loosens\ntoy-shrink = toy_planner:shrinks\n"
        "toy-patch = toy_planner:patches\ntoy-fork = toy_planner:forks\n"
    )
    return root


def repro(plugin: Path, *args: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(REPO), str(plugin)]))
    return subprocess.run(
        [sys.executable, "-m", "repro.cli", *args],
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
    )


PLANS = """
import contextlib, io, json, sys
from repro.cli import main

done = []
for argv in json.loads(sys.argv[1]):
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        try:
            code = main(argv)
        except SystemExit as exc:
            code = exc.code
    done.append([code, err.getvalue()])
print(json.dumps(done))
"""
"""``repro ARGV`` for each command line of argv[1], in one process: each one's exit code
and stderr."""


@pytest.fixture(scope="module")
def plans(plugin, tmp_path_factory) -> dict:
    """The plug-ins in ``repro plan`` in one child process (one start-up, one warm-up): by
    name, the exit code, the stderr and the plan file written, if any."""
    tmp = tmp_path_factory.mktemp("plans")
    analytic = ["paper-5.1", "--backend", "analytic"]
    argvs = {
        "toy": ["plan", *analytic, "--planner", "toy", "--out", str(tmp / "toy.json")],
        "toy-bad": ["plan", *analytic, "--planner", "toy-bad", "--out", str(tmp / "bad.json")],
        "toy-wild": ["plan", *analytic, "--planner", "toy-wild"],
        "nope": ["plan", "paper-5.1", "--planner", "nope"],
        "toy-hang": ["plan", *analytic, "--planner", "toy-hang", "--time-limit", "2"],
        "toy-leave": ["plan", *analytic, "--planner", "toy-leave"],
        "toy-loose": ["plan", *analytic, "--planner", "toy-loose"],
        "toy-shrink": ["plan", *analytic, "--planner", "toy-shrink"],
        "toy-patch": ["plan", *analytic, "--planner", "toy-patch"],
        "toy-fork": ["plan", *analytic, "--planner", "toy-fork", "--time-limit", "20"],
    }
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(REPO), str(plugin)]))
    cmd = [sys.executable, "-c", PLANS, json.dumps(list(argvs.values()))]
    run = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=900)
    assert run.returncode == 0, run.stderr
    out = {}
    for name, (code, err) in zip(argvs, json.loads(run.stdout.splitlines()[-1]), strict=True):
        file = {"toy": tmp / "toy.json", "toy-bad": tmp / "bad.json"}.get(name)
        out[name] = (code, err, json.loads(file.read_text()) if file else None)
    return out


@pytest.mark.slow
def test_a_plug_in_runs_in_repro_plan_and_its_path_is_judged_and_scored(plans):
    code, err, r = plans["toy"]
    assert code == 0, err
    assert r["success"] and r["planner"] == "toy" and r["reason"] == "reached the goal"
    assert "path states)" in err and "OMPL" not in err  # a plug-in's states are its own
    q = np.asarray(r["joints"])
    assert q.shape[1] == 6 and np.all(q[0] == 0.0)  # from the start, 3 joints widened to 6
    assert r["s_sum"] == len(q) - 1
    np.testing.assert_allclose(r["dtheta_sum"], np.abs(np.diff(q[:, :3], axis=0)).sum())
    pts = np.asarray(r["end_points"])
    np.testing.assert_allclose(r["dx_sum"], np.linalg.norm(np.diff(pts, axis=0), axis=1).sum())
    assert r["min_clearance"] > 0 and r["motion_checks"] > 0 and r["final_distance"] < 1e-6
    assert r["dense_dx_sum"] >= r["dx_sum"] - 1e-12


def test_a_path_through_a_ball_or_out_of_range_fails_with_that_reason(plans):
    code, err, r = plans["toy-bad"]
    assert code == 1, err
    assert not r["success"] and r["reason"] == "move 1 (state 0 -> 1) passes through a ball"
    assert r["min_clearance"] < 0
    code, err, _ = plans["toy-wild"]
    assert code == 1
    assert "FAILED: state 1 leaves joint 2's range" in err


@pytest.mark.slow
def test_an_unknown_planner_lists_the_plug_ins(plans, plugin):
    code, err, _ = plans["nope"]
    assert code == 2 and "'toy'" in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1
    helped = repro(plugin, "plan", "--help")
    words = " ".join(helped.stdout.split())  # the help wraps its lines
    listed = words.split("plug-ins (entry point repro.planners): ", 1)[1]
    assert all(f"{n}," in listed or f"{n} " in listed for n in ("toy", "toy-bad", "toy-wild"))
    assert "--time-limit SECONDS" in words


@pytest.mark.slow  # end to end: a compare of 3 planners, run three times
def test_a_plug_in_in_repro_compare_is_tabled_drawn_and_replanned_after_a_change(plugin, tmp_path):
    planners = "improved,toy,rrtconnect" if ompl_installed() else "improved,toy"
    out = tmp_path / "cmp"
    argv = [
        "compare",
        "paper-5.1",
        "paper-5.2",
        "--planners",
        planners,
        "--seeds",
        "0-1",
        "--out",
        str(out),
        "--workers",
        "1",
        "--no-progress",
    ]
    done = repro(plugin, *argv)
    assert done.returncode == 0, done.stderr
    md = (out / "compare.md").read_text()
    for p in planners.split(","):
        assert f"| {p} | " in md
    assert "| toy − improved |" in md and "## All scenarios pooled" in md
    png = (out / "compare.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20_000
    lines = (out / "compare.jsonl").read_text().splitlines()
    assert len(lines) == 4 * len(planners.split(","))
    toy = [json.loads(x) for x in lines if json.loads(x)["planner"] == "toy"]
    assert all(r["success"] for r in toy) and len(toy) == 4
    # the same command again plans nothing; a change of the plug-in's code plans its runs
    # again, and only those
    assert repro(plugin, *argv).returncode == 0
    assert len((out / "compare.jsonl").read_text().splitlines()) == len(lines)
    module = plugin / "toy_planner.py"
    module.write_text(module.read_text() + "\n# changed\n")
    assert repro(plugin, *argv).returncode == 0
    again = (out / "compare.jsonl").read_text().splitlines()
    assert len(again) == len(lines) + 4
    assert {json.loads(x)["planner"] for x in again[len(lines) :]} == {"toy"}
    # so does a new version of its distribution
    meta = plugin / "toy_planner-0.1.dist-info" / "METADATA"
    meta.write_text(meta.read_text().replace("Version: 0.1", "Version: 0.2"))
    assert repro(plugin, *argv).returncode == 0
    assert len((out / "compare.jsonl").read_text().splitlines()) == len(lines) + 8


def _plan_with(solve, scenario="paper-5.2"):
    """Plan ``scenario`` with ``solve`` wrapped as a plug-in is, in this process."""
    from repro.planners.plugins import PluginPlanner
    from repro.scenarios.load import load_scenario
    from repro.world import open_world

    sc = load_scenario(scenario)
    params = sc.params()
    with open_world("analytic", sc.balls, params.link_radius) as world:
        return PluginPlanner("mine", solve)(world, sc.problem, params, 0)


def test_what_a_plug_in_is_asked_and_how_its_answers_are_read():
    from repro.errors import ReproError

    asked = {}

    def straight(world, problem, params, seed):
        asked.update(goals=problem.goal_configurations, balls=problem.balls, seed=seed)
        free = [g for g in problem.goal_configurations if problem.checker.free(problem.start, g)]
        return [free[0]]  # without the start: it is put first

    r = _plan_with(straight)
    assert r.success and r.s_sum == 1 and np.all(r.joints[0] == 0.0)
    assert asked["goals"].shape == (2, 3) and len(asked["balls"]) == 3 and asked["seed"] == 0
    assert r.motion_checks >= 1 and r.details.goal_configurations == 2
    nothing = _plan_with(lambda w, p, params, s: None)
    assert not nothing.success and nothing.reason == "returned no path"
    short = _plan_with(lambda w, p, params, s: [p.start, (0.1, 0.0, 0.0)])
    assert not short.success and re.match(r"ends \S+ m from the goal", short.reason)
    for bad, message in (
        (lambda w, p, params, s: [[0.0, 1.0]], "a state of 2 joints"),
        (lambda w, p, params, s: "path", "returned str"),
        (lambda w, p, params, s: [[0.0, float("nan"), 0.0]], "non-finite"),
        (lambda w, p, params, s: 1 / 0, "raised ZeroDivisionError"),
        (lambda w, p, params, s: sys.exit(0), r"called sys.exit\(0\)"),
        (lambda w, p, params, s: sys.exit(3), r"called sys.exit\(3\)"),
    ):  # a failed plan with the reason, not an error that ends a run of many plans
        r = _plan_with(bad)
        assert not r.success and re.search(message, r.reason), r.reason
    assert ReproError  # the plug-in's faults no longer raise it


def test_a_returned_plan_result_is_judged_as_its_path_and_filed_under_the_task():
    """A plug-in wrapping the built-in planner once put its runs into the improved row,
    and a returned PlanResult's success was never checked."""
    from repro.planners.improved import plan_improved
    from repro.runs.record import Record
    from repro.runs.task import Task

    def wrapper(world, problem, params, seed):
        return plan_improved(world, problem, params.replace(b=1.5), seed)

    r = _plan_with(wrapper)
    assert r.planner == "mine" and r.success and r.extreme_points == []

    def liar(world, problem, params, seed):
        out = plan_improved(world, problem, params, seed)
        out.joints = np.array([problem.start, (0.9, -0.8, 0.3, 0, 0, 0)])  # through a ball
        out.success, out.min_clearance = True, 0.5
        return out

    r = _plan_with(liar)
    assert not r.success and ("passes through a ball" in r.reason or "ends" in r.reason)
    task = Task.make("paper-5.2", "baseline", 3, "analytic")
    assert Record.of(r, task).planner == "baseline" and Record.of(r, task).seed == 3


def test_a_plug_in_that_changes_the_world_fails_and_the_balls_are_put_back(capsys):
    def empties(world, problem, params, seed):
        world.balls = ()
        return [problem.start, (0.9, -0.8, 0.3)]

    r = _plan_with(empties)
    assert not r.success and "changed the world's balls" in r.reason

    from repro.scenarios.load import load_scenario

    radius = load_scenario("paper-5.2").balls[0].radius

    def shrinks(world, problem, params, seed):
        object.__setattr__(world.balls[0], "radius", 1e-3)  # past the frozen dataclass
        print("a plug-in's chatter")
        return None

    r = _plan_with(shrinks)
    assert not r.success and "changed the world's balls" in r.reason
    assert load_scenario("paper-5.2").balls[0].radius == radius  # later plans see it whole
    out, err = capsys.readouterr()
    assert "chatter" in err and "chatter" not in out


def test_a_plug_in_that_hangs_or_ends_its_process_fails_that_plan(plans):
    """A hanging plug-in once blocked repro for ever; one calling os._exit(0) made it exit
    0 with no word."""
    code, err, _ = plans["toy-hang"]
    assert code == 1 and "time limit of 2 s" in err, err
    assert "no balls" not in err and "min clearance" in err, err
    code, err, _ = plans["toy-leave"]
    assert code == 1 and "exited with code 0 before returning a plan" in err, err


def test_a_plan_stopped_at_its_time_limit_gives_the_starts_clearance():
    """A built-in planner stopped at its limit once summed up a scene of two balls as "no
    balls" (its failure carried no clearance)."""
    from repro.runs.limit import failed_result
    from repro.scenarios.load import load_scenario

    sc = load_scenario("paper-5.1")
    result = failed_result(sc, "improved", 0, "analytic", sc.params(), "time limit")
    assert result.min_clearance is not None and 0 < result.min_clearance < 1.0


@pytest.mark.slow
def test_a_plug_in_that_prints_cannot_corrupt_the_json_on_stdout(plugin):
    run = repro(
        plugin, "plan", "paper-5.1", "--backend", "analytic", "--planner", "toy-chat", "--out", "-"
    )
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout)["planner"] == "toy-chat"
    assert "thinking..." in run.stderr


TASK_ID = """
import sys
from repro.runs.task import Task
print(Task.make("paper-5.1", sys.argv[1], 0, "analytic").task_id)
"""


def plug_in_task_id(site: Path, planner: str) -> str:
    """The task id of plug-in ``planner`` (installed in the folder ``site``) on paper-5.1,
    computed in a fresh process."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(REPO), str(site)]))
    cmd = [sys.executable, "-c", TASK_ID, planner]
    run = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    return run.stdout.strip()


@pytest.mark.slow
def test_a_plug_ins_key_covers_its_sibling_modules_and_its_entry_point(tmp_path):
    """Editing a module the plug-in imports, or re-pointing its entry point at another
    function of the same version, once served the old records."""
    (tmp_path / "helper_mod.py").write_text("STEP = 1\n")
    (tmp_path / "sib_planner.py").write_text(
        "import helper_mod\n\ndef solve(world, problem, params, seed):\n    return None\n\n"
        "def other(world, problem, params, seed):\n    return None\n"
    )
    info = tmp_path / "sib_planner-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: sib-planner\nVersion: 0.1\n")
    points = info / "entry_points.txt"
    points.write_text("[repro.planners]\nsib = sib_planner:solve\n")

    def task_id() -> str:
        return plug_in_task_id(tmp_path, "sib")

    first = task_id()
    assert task_id() == first  # nothing changed: the same key
    (tmp_path / "helper_mod.py").write_text("STEP = 2\n")
    edited = task_id()
    assert edited != first
    points.write_text("[repro.planners]\nsib = sib_planner:other\n")
    assert task_id() not in (first, edited)


@pytest.mark.slow
def test_a_helper_a_plug_in_imports_only_when_it_plans_keys_its_tasks(tmp_path):
    """A helper imported inside solve() once escaped the key: after it changed, compare
    served the old records (0/2) while repro plan now reached the goal."""
    (tmp_path / "lazy_helper.py").write_text("def path(p):\n    return None\n")
    (tmp_path / "pkg_helper").mkdir()
    (tmp_path / "pkg_helper" / "__init__.py").write_text("")
    (tmp_path / "pkg_helper" / "deep.py").write_text("X = 1\n")
    (tmp_path / "lazy_planner.py").write_text(
        "def solve(world, problem, params, seed):\n"
        "    import lazy_helper\n    from pkg_helper import deep\n"
        "    return lazy_helper.path(problem)\n"
    )
    info = tmp_path / "lazy_planner-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: lazy-planner\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[repro.planners]\nlazy = lazy_planner:solve\n")

    def task_id() -> str:
        return plug_in_task_id(tmp_path, "lazy")

    first = task_id()
    (tmp_path / "lazy_helper.py").write_text("def path(p):\n    return [p.start]\n")
    second = task_id()
    assert second != first
    (tmp_path / "pkg_helper" / "deep.py").write_text("X = 2\n")
    assert task_id() not in (first, second)


@pytest.mark.slow
def test_a_plug_in_that_takes_a_built_in_name_or_anothers_is_left_out_with_a_warning(tmp_path):
    """A plug-in named ``improved`` once broke every command, even ``plan --help``."""
    (tmp_path / "clash_planner.py").write_text(
        "def solve(world, problem, params, seed):\n    return None\n\n"
        "def again(world, problem, params, seed):\n    return None\n"
    )
    for dist, points in (
        ("clash-a", "improved = clash_planner:solve\ntwin = clash_planner:solve"),
        ("clash-b", "twin = clash_planner:again"),
    ):
        info = tmp_path / f"{dist.replace('-', '_')}-0.1.dist-info"
        info.mkdir()
        (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {dist}\nVersion: 0.1\n")
        (info / "entry_points.txt").write_text(f"[repro.planners]\n{points}\n")
    helped = repro(tmp_path, "plan", "--help")
    assert helped.returncode == 0, helped.stderr
    assert "takes the name of a built-in planner and is left out" in helped.stderr
    assert "registers the same name first on the path" in helped.stderr
    run = repro(tmp_path, "plan", "paper-5.1", "--backend", "analytic")
    assert run.returncode == 0 and "improved seed 0 (analytic): reached the goal" in run.stderr


def test_nothing_a_plug_in_does_in_its_process_makes_a_plan_succeed(plans):
    """A plug-in once widened its judge's goal tolerance through the parameters it was
    handed, shrank the judge's balls through its query, or switched the judge off in its
    own process: each made a path through a ball, or no path, a success."""
    for name in ("toy-loose", "toy-shrink", "toy-patch"):
        code, err, _ = plans[name]
        assert code == 1 and "FAILED" in err, (name, err)
    assert "passes through a ball" in plans["toy-patch"][1]
    assert "passes through a ball" in plans["toy-shrink"][1]


def test_a_plug_ins_helper_process_neither_holds_the_plan_nor_outlives_it(plans):
    code, err, _ = plans["toy-fork"]
    assert code == 0 and "reached the goal" in err, err


@pytest.mark.slow
def test_a_plug_in_that_exits_at_import_is_refused(tmp_path):
    (tmp_path / "exits_at_import.py").write_text("import sys\nsys.exit(0)\n")
    info = tmp_path / "exits_at_import-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: exits-at-import\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[repro.planners]\nbye = exits_at_import:solve\n")
    run = repro(tmp_path, "plan", "paper-5.1", "--backend", "analytic", "--planner", "bye")
    assert run.returncode == 2 and "its import calls sys.exit(0)" in run.stderr, run.stderr


@pytest.mark.slow
@pytest.mark.parametrize(
    "body,said",
    [
        ("import time\ntime.sleep(120)\n", "did not finish within 2 s"),
        ("import os\nos._exit(0)\n", "ended the process (exited with code 0) within 2 s"),
    ],
)
def test_a_plug_in_that_hangs_or_ends_the_process_at_import_is_refused_in_time(
    tmp_path, monkeypatch, body, said
):
    """A plug-in hanging at import once hung every command that named it: its import ran
    in the run's own process, before any time limit."""
    import importlib.metadata as md

    from repro.errors import ReproError
    from repro.planners import catalogue, registry

    (tmp_path / "bad_import.py").write_text(body)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setattr(registry, "IMPORT_TIME_LIMIT", 2.0)
    ep = md.EntryPoint(name="bad", value="bad_import:solve", group=catalogue.GROUP)
    with pytest.raises(ReproError, match=re.escape(said)):
        registry._load_plugin.__wrapped__(ep)
    assert "bad_import" not in sys.modules


def test_a_plug_ins_path_is_judged_once_in_the_parent(tmp_path, monkeypatch):
    """The plan's child process once judged the path and the parent judged it again (every
    clearance measured twice); the child now sends back only the plug-in's answer."""
    from repro.planners import plugins
    from repro.planners.registry import PlannerSpec
    from repro.runs import execute
    from repro.scenarios.load import load_scenario

    log = tmp_path / "judged"
    judge = plugins.judge_path

    def counted(*args, **kwargs):
        with log.open("a") as f:
            f.write(f"{os.getpid()}\n")
        return judge(*args, **kwargs)

    def straight(world, problem, params, seed):
        free = [g for g in problem.goal_configurations if problem.checker.free(problem.start, g)]
        return [problem.start[:3], free[0]]

    spec = PlannerSpec("mine", plugins.PluginPlanner("mine", straight), "a test plug-in")
    monkeypatch.setattr(plugins, "judge_path", counted)
    monkeypatch.setattr(execute, "planner", lambda name: spec)
    result = execute.run_plan(load_scenario("paper-5.2"), "mine", 0, "analytic", time_limit=30)
    assert result.success and result.planner == "mine" and result.checks > 0
    assert log.read_text().split() == [str(os.getpid())]


class _LenRaises:
    def __len__(self):
        raise RuntimeError("boom")


class _IterExits:
    def __len__(self):
        return 2

    def __iter__(self):
        raise SystemExit(7)


@pytest.mark.parametrize(
    "answer,why",
    [
        (lambda p: np.array(1.0), "returned ndarray, not a PlanResult or a joint path"),
        (lambda p: _LenRaises(), "answer cannot be read: RuntimeError: boom"),
        (lambda p: _IterExits(), "answer called sys.exit(7)"),
        (lambda p: [p.start, np.array([0.1 + 1j, 0, 0])], "complex joint angles"),
    ],
)
def test_an_answer_that_cannot_be_read_fails_with_its_reason(answer, why):
    """Such answers once ended the plan's process, recorded only as "exited with code 1"
    (the cause on stderr alone), or dropped imaginary parts with a warning."""
    result = _plan_with(lambda world, problem, params, seed: answer(problem))
    assert not result.success and why in result.reason, result.reason


def test_a_plug_in_raising_keyboard_interrupt_fails_that_plan():
    def interrupts(world, problem, params, seed):
        raise KeyboardInterrupt

    result = _plan_with(interrupts)
    assert not result.success and "raised KeyboardInterrupt" in result.reason
