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
    "infinite limit": (urdf(joint=JOINT.replace('upper="1"', 'upper="inf"')), "must be finite"),
    "too many spheres": (  # 100,000 once allocated buffers of evaluations x spheres (16 GB)
        urdf(sphere=SPHERE * 10_001),
        "more than 10000 collision spheres",
    ),
    "a mesh only": (
        urdf(sphere='<collision><geometry><mesh filename="b.stl"/></geometry></collision>'),
        "link 'b': its collision geometry is a mesh only",
    ),
    "an unknown geometry": (
        urdf(sphere='<collision><geometry><cone radius="1"/></geometry></collision>'),
        "a collision <cone> is not modelled",
    ),
    "a flat cylinder": (
        urdf(sphere='<collision><geometry><cylinder radius="0.05" length="0"/></geometry>'
             "</collision>"),
        "a collision cylinder needs a positive finite length",
    ),
    "a box of two sides": (
        urdf(sphere='<collision><geometry><box size="0.1 0.1"/></geometry></collision>'),
        "three positive finite sides",
    ),
    "an empty geometry": (
        urdf(sphere="<collision><geometry/></collision>"), "needs one element in its <geometry>"
    ),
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


CYLINDER_ARM = """<robot name="cyl4">
<link name="base"/>
<link name="l1"><collision><origin xyz="0 0 0.25"/>
  <geometry><cylinder radius="0.05" length="0.5"/></geometry></collision></link>
<link name="l2"><collision><origin xyz="0.2 0 0"/><geometry><box size="0.4 0.06 0.06"/>
  </geometry></collision><collision><geometry><mesh filename="l2.stl"/></geometry></collision>
</link>
<link name="l3"><collision><origin xyz="0.15 0 0"/><geometry><sphere radius="0.04"/>
  </geometry></collision></link>
<link name="l4"><collision><geometry><sphere radius="0.03"/></geometry></collision></link>
<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
  <axis xyz="0 0 1"/><limit lower="-3" upper="3"/></joint>
<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
  <origin xyz="0 0 0.5"/><axis xyz="0 1 0"/><limit lower="-3" upper="3"/></joint>
<joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
  <origin xyz="0.4 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3"/></joint>
<joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
  <origin xyz="0.3 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3"/></joint>
</robot>
"""


def test_cylinders_and_boxes_are_covered_beside_spheres_and_a_start_in_them_collides(
    tmp_path, capsys
):
    """The audit's arm: a 5 cm cylinder as its first link beside spheres, a ball that
    overlaps the cylinder by 2 cm at the start.  The cylinder is modelled (covered by
    spheres, none of its points outside them), so every planner fails on the start."""
    import numpy as np

    f = tmp_path / "cyl4.urdf"
    f.write_text(CYLINDER_ARM)
    chain = robot_of(str(f))
    frames = [s.frame for s in chain.spheres]
    assert frames.count(1) >= 10 and frames.count(2) >= 10  # the cylinder, the box
    assert frames.count(3) == 1 and frames.count(4) == 1  # the spheres; the mesh left out
    # every point on the cylinder's surface at zero lies in a sphere of link 1's model
    a = np.linspace(0, 2 * np.pi, 50)
    z = np.linspace(0.0, 0.5, 40)
    pts = np.array([[0.05 * np.cos(t), 0.05 * np.sin(t), h] for t in a for h in z])
    centres = chain.sphere_centres(np.zeros(4))[np.array(frames) == 1]
    radii = chain.radii[np.array(frames) == 1]
    gap = np.linalg.norm(pts[:, None] - centres[None], axis=-1) - radii[None]
    assert (gap.min(axis=1) <= 1e-12).all()
    scen = tmp_path / "touch.toml"
    scen.write_text(
        f'name = "touch"\nrobot = "{f}"\nstart = [0, 0, 0, 0]\ngoal = [1, 0, 0, 0]\n\n'
        '[[obstacles]]\n'
        'kind = "sphere"\nname = "ball"\ncenter = [0.13, 0, 0.25]\n'
        "quaternion = [0, 0, 0, 1]\ndims = [0.1]\n"
    )
    for planner in ("baseline", "improved"):
        code = main(["plan", str(scen), "--robot", str(f), "--planner", planner])
        out = capsys.readouterr()
        assert code == 1 and "the start configuration collides" in out.out + out.err, planner


def test_more_obstacles_than_an_arm_plans_among_are_refused_before_planning(tmp_path, capsys):
    """20,000 boxes once took 43 s and 9 GB to plan: an arm scenario of more than 1,000
    obstacles, and a PUMA560 scenario posed to another arm with as many balls, are refused
    in one line."""
    from repro.scenarios.arm import MAX_OBSTACLES

    box = BOX[BOX.index("[[obstacles]]") : BOX.index("\n\n", BOX.index("[[obstacles]]"))]
    head = BOX[: BOX.index("[[obstacles]]")]
    many = head + "\n\n".join([box] * (MAX_OBSTACLES + 1)) + "\n"
    assert main(["plan", arm_scenario(tmp_path, many), "--planner", "rrtconnect"]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert "1,001 obstacles, more than another arm plans among (1,000" in line
    balls = "\n".join(
        f"[[obstacles]]\ncenter = [-0.6, {-0.5 + 0.001 * i:.3f}, -0.5]\nradius = 0.01\n"
        for i in range(MAX_OBSTACLES + 1)
    )
    puma = tmp_path / "many.toml"
    puma.write_text('name = "many"\ngoal = [0.35, -0.25, 0.40]\n\n' + balls)
    assert main(["plan", str(puma), "--robot", "ur5", "--planner", "rrtconnect"]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert "many.toml: 1,001 obstacles" in line, line
