"""The Python API: ``import repro`` stays light, ``repro.plan`` checks what the command
line checks and gives the numbers ``repro plan`` gives, and the README's example runs."""

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

import repro
from repro.cli import main
from repro.robot.kinematics import wrist_centre

REPO = Path(__file__).resolve().parents[1]


def test_import_repro_loads_nothing_heavy():
    code = (
        "import sys, repro; heavy = {'numba', 'pybullet', 'scipy', 'matplotlib', 'numpy'}; "
        "print(sorted(heavy & set(sys.modules)))"
    )
    env = dict(os.environ, PYTHONPATH=str(REPO))
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert out.stdout.strip() == "[]", out.stderr


def test_every_api_name_resolves():
    for name in repro.API:
        assert getattr(repro, name) is not None
    assert "plan" in dir(repro)
    with pytest.raises(AttributeError):
        repro.no_such_name  # noqa: B018


def test_plan_gives_the_numbers_of_repro_plan(tmp_path):
    out = tmp_path / "x.json"
    argv = ["plan", "paper-5.1", "--backend", "analytic", "--seed", "0", "--out", str(out)]
    assert main(argv) == 0
    cli = json.loads(out.read_text())
    r = repro.plan(repro.load_scenario("paper-5.1"), planner="improved", backend="analytic", seed=0)
    assert (r.success, r.s_sum, r.dtheta_sum, r.dx_sum) == (
        cli["success"], cli["s_sum"], cli["dtheta_sum"], cli["dx_sum"]
    )
    assert r.joints.tolist() == cli["joints"]


def test_plan_overrides_as_set_does(tmp_path):
    out = tmp_path / "x.json"
    argv = ["plan", "paper-5.2", "--backend", "analytic", "--set", "b=1.2", "--out", str(out)]
    main(argv)
    cli = json.loads(out.read_text())
    r = repro.plan("paper-5.2", b=1.2)
    assert (r.s_sum, r.dtheta_sum, r.params.b) == (cli["s_sum"], cli["dtheta_sum"], 1.2)


GOAL = (0.35, -0.25, 0.40)
ELBOW = tuple(float(v) for v in wrist_centre([0.0, 0.0, 0.0]))


def _one(ball):
    return repro.Scenario("s", GOAL, obstacles=(ball,))


@pytest.mark.parametrize(
    "scenario,message",
    [
        (_one(repro.Ball(ELBOW, 0.1)), "'start' puts the arm in collision"),
        (repro.Scenario("s", (3.0, 0.0, 0.0)), "cannot be reached"),
        (repro.Scenario("s", GOAL, start=(0, 9, 0, 0, 0, 0)), "'start' joint 2 = 9 rad"),
        (_one(repro.Ball(GOAL, 0.1)), "'goal' lies inside obstacles[0]"),
        (repro.Scenario("s", (0.35, -0.25)), "'goal' must be a list of 3 numbers"),
        (_one(repro.Ball((0, 0, 1), -1.0)), "'radius' must be a positive"),
        (repro.Scenario("", GOAL), "'name' must be a non-empty string"),
        (repro.Scenario("s", GOAL, planner={"bb": 1}), "unknown planner parameter 'bb'"),
    ],
)
def test_a_scenario_built_in_python_is_checked_as_a_file_is(scenario, message):
    with pytest.raises(repro.ReproError, match=re.escape(message)):
        repro.plan(scenario)


def test_bad_arguments_are_refused_with_the_commands_messages():
    with pytest.raises(repro.ReproError, match="valid names: step, k_att"):
        repro.plan("paper-5.1", bb=1.0)
    with pytest.raises(repro.ReproError, match="unknown planner 'nope'; use one of improved"):
        repro.plan("paper-5.1", planner="nope")
    with pytest.raises(repro.ReproError, match="unknown backend"):
        repro.plan("paper-5.1", backend="gazebo")
    with pytest.raises(repro.ReproError, match="seed -1"):
        repro.plan("paper-5.1", seed=-1)


@pytest.mark.slow
def test_sweep_and_compare_run_through_the_runner(tmp_path):
    """Slow tier: a sweep and a two-planner compare, end to end with its table and figure;
    the fast tier runs ``repro.compare`` in the README's example."""
    rs = repro.sweep("paper-5.1", {"b": [1.0, 1.2]}, seeds=[0], out=tmp_path / "s.jsonl")
    assert [r.overrides for r in rs] == [{"b": 1.0}, {"b": 1.2}] and all(r.success for r in rs)
    assert len(repro.sweep("paper-5.1")) == 1  # no grid: the scenario's own parameters
    c = repro.compare("paper-5.1", planners=["improved", "baseline"], seeds=[0, 1], out=tmp_path)
    rows = c.rows("paper-5.1")
    assert [(r.planner, r.runs) for r in rows] == [("improved", 2), ("baseline", 2)]
    assert (tmp_path / "compare.md").is_file() and (tmp_path / "compare.png").is_file()
    assert {d.planner for d in c.differences("paper-5.1")} == {"baseline"}


README_EXAMPLE = re.compile(
    r"<!-- api-example -->\s*```python\n(.*?)```\s*<!-- /api-example -->", re.S
)


def test_the_readme_example_runs(tmp_path, monkeypatch, capsys):
    """In this process, as a script run from an empty folder (the example is about what it
    prints, not about a fresh interpreter: ``import repro`` staying light is tested above)."""
    code = README_EXAMPLE.search((REPO / "README.md").read_text()).group(1)
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "README.md", "exec"), {"__name__": "__main__"})
    assert capsys.readouterr().out.splitlines()[0].startswith("True 56 ")
