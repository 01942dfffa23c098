"""Another arm's files are read as strictly as the PUMA560's scenarios: a misspelt key, an
impossible number or a structure that is not a tree is refused in one line naming the
file and the fix (exit 2), never planned as something else; a colliding start fails
every planner with its reason."""

from __future__ import annotations

import pytest

from repro.cli import main
from repro.robot.arms import robot_of
from repro.studies.mbm import MBM_ROOT

JOINT = (
    '<joint name="j1" type="revolute"><parent link="a"/><child link="b"/>'
    '<origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1"/></joint>'
)
SPHERE = '<collision><geometry><sphere radius="0.1"/></geometry></collision>'


def urdf(body: str = "", joint: str = JOINT, sphere: str = SPHERE) -> str:
    return f'<robot name="t"><link name="a"/><link name="b">{sphere}</link>{joint}{body}</robot>'


URDFS = {
    "cycle": (
        urdf(
            '<link name="c"/><link name="d"/>'
            '<joint name="j2" type="revolute"><parent link="d"/><child link="c"/></joint>'
            '<joint name="j3" type="revolute"><parent link="c"/><child link="d"/></joint>'
        ),
        "the joints close a cycle through link",
    ),
    "negative radius": (urdf(sphere=SPHERE.replace("0.1", "-0.1")), "positive finite radius"),
    "undeclared parent": (urdf(joint=JOINT.replace('link="a"', 'link="zz"')), "does not declare"),
    "no type": (urdf(joint=JOINT.replace(' type="revolute"', "")), "needs a type"),
    "no child": (urdf(joint=JOINT.replace('<child link="b"/>', "")), "<child link=...>"),
    "bad limit": (urdf(joint=JOINT.replace('lower="-1"', 'lower="abc"')), "could not convert"),
    "lower above upper": (
        urdf(joint=JOINT.replace('lower="-1" upper="1"', 'lower="1" upper="-1"')),
        "lower below upper",
    ),
    "non-finite origin": (urdf(joint=JOINT.replace("0 0 0.1", "0 0 nan")), "non-finite origin"),
}

DH = '[[joints]]\na = 0\nalpha = 0\nd = 0.3\nlower = -1\nupper = 1\n'
DHS = {
    "misspelt key": ('convetion = "standard"\n' + DH, "unknown key 'convetion'; did you mean"),
    "misspelt joint key": (DH.replace("alpha", "alfa"), "joints[0]: unknown key 'alfa'"),
    "infinite sphere": (
        DH + "[[spheres]]\nlink = 1\ncenter = [0, 0, inf]\nradius = 0.1\n",
        "3 finite numbers",
    ),
}


@pytest.mark.parametrize("case", sorted(URDFS))
def test_an_impossible_urdf_is_refused_in_one_line(case, tmp_path, capsys):
    text, words = URDFS[case]
    f = tmp_path / "arm.urdf"
    f.write_text(text)
    assert main(["plan", "paper-5.1", "--robot", str(f)]) == 2
    err = capsys.readouterr().err
    assert words in err and err.count("\n") == 1, err


@pytest.mark.parametrize("case", sorted(DHS))
def test_an_impossible_dh_table_is_refused_in_one_line(case, tmp_path, capsys):
    text, words = DHS[case]
    f = tmp_path / "arm.toml"
    f.write_text(text)
    assert main(["plan", "paper-5.1", "--robot", str(f)]) == 2
    err = capsys.readouterr().err
    assert words in err and err.count("\n") == 1, err


def test_a_users_arm_named_as_a_shipped_one_is_named_by_its_file(tmp_path):
    f = tmp_path / "mine.urdf"
    f.write_text(urdf().replace('name="t"', 'name="panda"'))
    assert robot_of(str(f)).name == "panda (mine.urdf)"


BOX = (MBM_ROOT / "ur5" / "box" / "box-0001.toml").read_text()


def arm_scenario(tmp_path, text: str):
    f = tmp_path / "s.toml"
    f.write_text(text)
    return str(f)


@pytest.mark.parametrize(
    "edit, words",
    [
        (("[[obstacles]]", "[[obstacle]]"), "unknown key 'obstacle'; did you mean obstacles?"),
        (("dims = [0.7, 0.7, 0.04]", "dims = [inf, 0.7, 0.04]"), "must be finite"),
        (("dims = [0.7, 0.7, 0.04]", "dims = [700, 0.7, 0.04]"), "within 100 m"),
        (("kind = \"box\"", "kind = \"box\"\nsize = 1"), "obstacles[1]: unknown key 'size'"),
    ],
)
def test_an_arm_scenario_is_read_strictly(edit, words, tmp_path, capsys):
    spec = arm_scenario(tmp_path, BOX.replace(*edit, 1))
    assert main(["plan", spec, "--planner", "baseline"]) == 2
    err = capsys.readouterr().err
    assert words in err and err.count("\n") == 1, err


INSIDE = """name = "inside"
robot = "ur5"
start = [0, -1.5707, 0, -1.5707, 0, 0]
goal = [0, -1.5707, 0, -1.5707, 0, 0]

[[obstacles]]
kind = "box"
name = "block"
center = [0.0, 0.0, 0.5]
quaternion = [0, 0, 0, 1]
dims = [1.0, 1.0, 1.0]
"""


@pytest.mark.parametrize("planner", ["improved", "baseline", "improved-complete", "rrtconnect"])
def test_a_start_inside_an_obstacle_fails_every_planner(planner, tmp_path, capsys):
    """start = goal inside a box: once counted as reaching the goal configuration."""
    if planner in ("improved-complete", "rrtconnect"):
        pytest.importorskip("ompl")
    spec = arm_scenario(tmp_path, INSIDE)
    assert main(["plan", spec, "--planner", planner]) == 1
    assert "FAILED: the start configuration collides" in capsys.readouterr().err
