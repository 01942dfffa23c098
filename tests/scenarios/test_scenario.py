import subprocess
import sys

import numpy as np
import pytest

from repro.errors import ReproError
from repro.scenarios.load import load_scenario, parse_scenario
from repro.scenarios.spec import builtin_names

GOOD = """
name = "t"
goal = [0.35, -0.25, 0.40]
[[obstacles]]
center = [0.40, -0.30, -0.15]
radius = 0.25
"""


def run(capsys, *argv):
    from repro.cli import main

    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def write(tmp_path, text, name="s.toml"):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_builtin_scenarios():
    assert {"paper-5.1", "paper-5.2"} <= set(builtin_names())
    s = load_scenario("paper-5.2")
    assert s.goal == (0.30, -0.15, 0.72) and len(s.balls) == 3
    assert s.balls[1].center == (0.70, -0.40, 0.30) and s.balls[1].radius == 0.25
    s = load_scenario("paper-5.1")
    assert s.goal == (0.35, -0.25, 0.40) and s.start == (0,) * 6


def test_check_prints_summary(capsys):
    code, out, err = run(capsys, "check", "paper-5.1")
    assert code == 0 and err == ""
    assert "(+0.4521, +0.1491, -0.4331)" in out  # start wrist centre
    assert "(+0.3500, -0.2500, +0.4000)" in out  # goal
    assert "start-goal     0.9294 m" in out
    assert "start clearance" in out and "radius 0.2500 m" in out
    assert "0.6436 m from the shoulder" in out  # the start's wrist centre
    assert "reach shell    0.1491 m to 0.8207 m from the shoulder" in out
    assert "obstacles[0]           centre 0.2827 m away, at 0.49 of the way; gap -0.0173 m: " \
        "blocks the straight path" in out


def test_the_reach_shell_holds_every_wrist_centre(rng):
    from conftest import random_joints

    from repro.robot.kinematics import reach_shell, wrist_centre
    from repro.robot.model import PUMA560

    lo, hi = reach_shell()
    r = np.linalg.norm(wrist_centre(random_joints(rng, 20000)), axis=1)
    assert lo - 1e-9 <= r.min() and r.max() <= hi + 1e-9
    assert r.max() > hi - 0.01 and r.min() < lo + 0.02  # and it is tight
    assert hi <= PUMA560.reach


def test_boxes_become_balls(tmp_path, capsys):
    text = GOOD + "[[boxes]]\ncenter = [0.6, 0.5, 0.5]\nsize = [0.1, 0.1, 0.5]\n"
    s = load_scenario(write(tmp_path, text))
    assert len(s.box_balls) == 2 and len(s.balls) == 3
    code, out, _ = run(capsys, "check", write(tmp_path, text))
    assert code == 0 and "-> 2 ball(s)" in out


BAD = {
    "not toml": ("goal = [1, 2", "not valid TOML"),
    "unknown key": ("goall = [0, 0, 0]\n" + GOOD, "unknown key 'goall'"),
    "unknown ball key": (GOOD.replace("radius", "radiuss"), "obstacles[0]: unknown key 'radiuss'"),
    "unknown planner key": (GOOD + "[planner]\nbb = 1.0\n", "unknown planner parameter 'bb'"),
    "missing goal": ('name = "t"\n', "missing key 'goal'"),
    "goal length": (GOOD.replace("[0.35, -0.25, 0.40]", "[0.35, -0.25]"), "'goal' must be a list"),
    "goal type": (GOOD.replace("[0.35, -0.25, 0.40]", '"up"'), "'goal' must be a list of 3"),
    "goal nan": (GOOD.replace("0.35, -0.25", "nan, -0.25"), "'goal' must be finite"),
    "radius inf": (GOOD.replace("0.25\n", "inf\n"), "'radius' must be a positive finite"),
    "radius zero": (GOOD.replace("radius = 0.25", "radius = 0"), "'radius' must be a positive"),
    "size negative": (
        GOOD + "[[boxes]]\ncenter = [0.6, 0.5, 0.5]\nsize = [0.1, -0.1, 0.5]\n",
        "'size' must be positive",
    ),
    "start limits": (
        "start = [3.0, 0, 0, 0, 0, 0]\n" + GOOD,
        "joint 1 = 3 rad is outside its range [-2.792526803, 2.792526803]",
    ),
    "start collision": (
        GOOD.replace("[0.40, -0.30, -0.15]", "[0.45, 0.15, -0.43]").replace(
            "0.35, -0.25", "0.1, -0.5"
        ),
        "'start' puts the arm in collision: its forearm (elbow to the wrist centre) enters "
        "obstacles[0] (centre (0.4500, 0.1500, -0.4300) m, radius 0.2500 m), clearance -0.2978 m",
    ),
    "goal in a box's ball": (
        GOOD.replace("0.35, -0.25, 0.40", "0.6, 0.5, 0.45")
        + "[[boxes]]\ncenter = [0.6, 0.5, 0.5]\nsize = [0.1, 0.1, 0.5]\n",
        "'goal' lies inside boxes[0] ball 1 of 2 (centre (0.6000, 0.5000, 0.3750) m",
    ),
    "goal out of reach": (
        GOOD.replace("0.35, -0.25, 0.40", "1.5, 0.0, 0.0"),
        "out of the arm's reach",
    ),
    "goal inside obstacle": (
        GOOD.replace("0.35, -0.25, 0.40", "0.40, -0.30, -0.05"),
        "'goal' lies inside",
    ),
    "planner type": (GOOD + '[planner]\nb = "big"\n', "'b' must be a number"),
    "needle box": (
        GOOD + "[[boxes]]\ncenter = [0.6, 0.5, 0.5]\nsize = [1e-9, 1e-9, 0.5]\n",
        "boxes[0]: 'size': box of size",
    ),
    "wrist joints": ("start = [0, 0, 0, 0.1, 0, 0]\n" + GOOD, "wrist joints 4-6 must be 0"),
    "huge radius": (GOOD.replace("radius = 0.25", "radius = 1e308"), "must be at most 1000"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_input_is_one_line_exit_2(case, tmp_path, capsys):
    text, message = BAD[case]
    path = write(tmp_path, text)
    code, out, err = run(capsys, "check", path)
    assert code == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert path in lines[0] and message in lines[0], lines[0]
    assert "Traceback" not in err


def test_missing_file(capsys):
    code, _, err = run(capsys, "check", "/nonexistent/s.toml")
    assert code == 2 and "/nonexistent/s.toml: no such scenario file" in err


def test_parse_scenario_raises_named_error():
    with pytest.raises(ReproError, match="mem: missing key 'name'"):
        parse_scenario("goal = [0.3, 0, 0.4]", "mem")


@pytest.mark.slow
def test_console_script_exit_code_without_traceback(tmp_path):
    path = write(tmp_path, "goal = [1, 2")
    proc = subprocess.run(
        [sys.executable, "-m", "repro.cli", "check", path], capture_output=True, text=True
    )
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1
