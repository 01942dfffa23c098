"""MotionBenchMaker's problems as arm scenarios: the converter reads a MoveIt scene and
request as VAMP does (object pose times primitive pose, the chain's joint order), the
committed sets are complete and valid, and they are what a fresh conversion writes."""

import io
import tarfile
from pathlib import Path

import numpy as np
import pytest

from repro.cli import main
from repro.scenarios.arm import load_arm_scenario, parse_arm_scenario, to_toml
from repro.scenarios.mbm import SETS, read_problems

ROOT = Path(__file__).resolve().parents[2]
SHARED = ROOT.parent / "shared" / "data" / "vamp-mbm"

SCENE = """\
world:
  collision_objects:
    - id: shelf
      pose: {position: [1.0, 0.0, 0.0], orientation: [0, 0, 0.7071067811865476, 0.7071067811865476]}
      primitives:
        - {type: box, dimensions: [0.2, 0.4, 0.6]}
      primitive_poses:
        - {position: [0.5, 0.0, 0.1], orientation: [0, 0, 0, 1]}
    - id: can
      primitives:
        - {type: cylinder, dimensions: [0.14, 0.03]}
      primitive_poses:
        - {position: [0.3, 0.6, 0.45], orientation: [0, 0, 0, 1]}
"""
REQUEST = """\
start_state:
  joint_state:
    name: [elbow_joint, shoulder_pan_joint, shoulder_lift_joint,
           wrist_1_joint, wrist_2_joint, wrist_3_joint]
    position: [0.3, 0.1, 0.2, 0.4, 0.5, 0.6]
goal_constraints:
  - joint_constraints:
      - {joint_name: wrist_3_joint, position: -0.6}
      - {joint_name: shoulder_pan_joint, position: -0.1}
      - {joint_name: shoulder_lift_joint, position: -0.2}
      - {joint_name: elbow_joint, position: -0.3}
      - {joint_name: wrist_1_joint, position: -0.4}
      - {joint_name: wrist_2_joint, position: -0.5}
"""


def _tarball(tmp_path: Path) -> Path:
    path = tmp_path / "problems.tar.bz2"
    with tarfile.open(path, "w:bz2") as tar:
        for name, text in (("scene0001.yaml", SCENE), ("request0001.yaml", REQUEST)):
            data = text.encode()
            info = tarfile.TarInfo(f"problems/box_ur5/{name}")
            info.size = len(data)
            tar.addfile(info, io.BytesIO(data))
    return path


def test_a_scene_and_request_are_read_as_vamp_reads_them(tmp_path):
    pytest.importorskip("yaml")
    (converted,) = read_problems(_tarball(tmp_path), "ur5")
    (sc,) = converted.scenarios
    assert converted.name == "box" and sc.name == "box-0001"
    assert sc.start == (0.1, 0.2, 0.3, 0.4, 0.5, 0.6)  # the chain's order
    assert sc.goal == (-0.1, -0.2, -0.3, -0.4, -0.5, -0.6)
    shelf, can = sc.obstacles
    # the object's pose (1, 0, 0), turned 90 deg about z, times the primitive's (0.5, 0, 0.1)
    assert np.allclose(shelf.center, (1.0, 0.5, 0.1)) and shelf.dims == (0.2, 0.4, 0.6)
    assert np.allclose(shelf.quat_xyzw, (0, 0, 2**-0.5, 2**-0.5))
    assert can.kind == "cylinder" and can.dims == (0.14, 0.03)
    again = parse_arm_scenario(to_toml(sc), "x.toml")
    assert again.start == sc.start and np.allclose(again.obstacles[0].center, shelf.center)


def test_import_mbm_writes_the_sets_and_refuses_what_it_cannot_read(tmp_path, capsys):
    pytest.importorskip("yaml")
    out = tmp_path / "out"
    argv = ["scenarios", "import-mbm", str(_tarball(tmp_path)), "--robot", "ur5", "--out", str(out)]
    assert main(argv) == 0
    assert load_arm_scenario(out / "box" / "box-0001.toml").robot == "ur5"
    assert main(["scenarios", "import-mbm", str(_tarball(tmp_path)), "--robot", "iiwa"]) == 2
    assert main(["scenarios", "import-mbm", str(tmp_path / "none.tar"), "--robot", "ur5"]) == 2
    assert (
        main(["scenarios", "import-mbm", str(_tarball(tmp_path)), "--robot", "ur5", "--count", "3"])
        == 2
    )
    err = capsys.readouterr().err
    assert "are for ur5 and panda" in err and "cannot read it as a tar archive" in err
    assert "--count does not apply to import-mbm" in err


@pytest.mark.slow
@pytest.mark.parametrize("robot", ["ur5", "panda"])
def test_the_committed_sets_are_complete_and_their_starts_and_goals_free(robot):
    """699 of each robot's 700 starts and goals are free of the exact primitives under
    the arm's collision spheres (scenarios/mbm/SOURCE.md names the one that is not)."""
    files = sorted((ROOT / "scenarios" / "mbm" / robot).glob("*/*.toml"))
    assert sorted({f.parent.name for f in files}) == sorted(SETS) and len(files) == 700
    touching = []
    for f in files:
        sc = load_arm_scenario(f)
        if min(sc.clearances()) < 0:
            touching.append(sc.name)
    assert touching == {"ur5": ["table_under_pick-0062"], "panda": ["table_pick-0041"]}[robot]


@pytest.mark.slow  # reads and converts 1400 problems
@pytest.mark.skipif(not SHARED.is_dir(), reason=f"VAMP's tarballs are not at {SHARED}")
@pytest.mark.parametrize("robot", ["ur5", "panda"])
def test_the_committed_sets_are_a_fresh_conversion(robot, tmp_path):
    pytest.importorskip("yaml")
    tar = SHARED / robot / "problems.tar.bz2"
    assert (
        main(["scenarios", "import-mbm", str(tar), "--robot", robot, "--out", str(tmp_path)]) == 0
    )
    committed = ROOT / "scenarios" / "mbm" / robot
    for f in sorted(tmp_path.glob("*/*.toml")):
        assert f.read_bytes() == (committed / f.relative_to(tmp_path)).read_bytes(), f


def _members(tmp_path: Path, members: dict[str, bytes], mode: str = "w:bz2") -> Path:
    path = tmp_path / f"hostile.tar.{mode[2:] or 'x'}"
    with tarfile.open(path, mode) as tar:
        for name, data in members.items():
            info = tarfile.TarInfo(name)
            info.size = len(data)
            tar.addfile(info, io.BytesIO(data))
    return path


BOMB = (  # YAML's billion laughs: nine levels of ten aliases, about 10^9 strings as text
    "a: &a [x, x, x, x, x, x, x, x, x, x]\n"
    + "".join(
        f"{b}: &{b} [{', '.join([f'*{a}'] * 10)}]\n"
        for a, b in zip("abcdefgh", "bcdefghi", strict=True)
    )
)


@pytest.mark.parametrize(
    "members, says",
    [
        (  # an anchor bomb as the object's id once wrote a 63 MB scenario
            {"p/box_ur5/scene0001.yaml": (BOMB + SCENE.replace("id: shelf", "id: *i")).encode()},
            "box_ur5/scene0001.yaml: not a PlanningScene: a collision object's id is a line",
        ),
        (  # a newline in an id once wrote an invalid scenario
            {"p/box_ur5/scene0001.yaml": SCENE.replace("id: shelf", 'id: "a\\nb"').encode()},
            "a collision object's id is a line of 1 to 64 printable characters, not 'a\\nb'",
        ),
        (  # 0001 and 1 are one problem: once "wrote 2 scenarios" for 3
            {
                "p/box_ur5/scene0001.yaml": SCENE.encode(),
                "p/box_ur5/scene1.yaml": SCENE.encode(),
            },
            "box problem 1 has two scenes (p/box_ur5/scene0001.yaml and p/box_ur5/scene1.yaml)",
        ),
        (  # an alias bomb as a position: numpy would walk its 10^9 leaves
            {
                "p/box_ur5/scene0001.yaml": (
                    BOMB + SCENE.replace("position: [0.3, 0.6, 0.45]", "position: *i")
                ).encode()
            },
            "not a PlanningScene: a position is a list of 3 numbers",
        ),
        (  # a malformed scene: no key 'world'
            {"p/box_ur5/scene0001.yaml": b"{}\n"},
            "box_ur5/scene0001.yaml: not a PlanningScene: no key 'world' where one is needed",
        ),
        (  # a request that names none of the arm's joints
            {"p/box_ur5/request0001.yaml": REQUEST.replace("elbow_joint", "knee").encode()},
            "box_ur5/request0001.yaml: not a MotionPlanRequest for the ur5's joints",
        ),
        (  # a 700 MB member of a small gzip was read whole
            {"p/box_ur5/scene0001.yaml": b"#" * (1 << 21)},
            "box_ur5/scene0001.yaml: larger than a problem's file may be (1 MiB)",
        ),
    ],
    ids=["anchor-bomb-id", "newline-id", "one-problem-twice", "bomb-position", "no-world",
         "joints", "big"],
)
def test_a_hostile_tarball_is_refused_in_one_line(tmp_path, capsys, members, says):
    pytest.importorskip("yaml")
    given = {
        "p/box_ur5/scene0001.yaml": SCENE.encode(),
        "p/box_ur5/request0001.yaml": REQUEST.encode(),
    }
    tarball = _members(tmp_path, {**given, **members}, "w:gz")
    out = tmp_path / "out"
    assert main(["scenarios", "import-mbm", str(tarball), "--robot", "ur5", "--out", str(out)]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert says in line, line
    assert not out.exists()  # nothing half-written


def test_a_problem_numbered_in_other_digits_is_not_a_problem(tmp_path):
    """``scene١.yaml`` (an Arabic-Indic one) once counted as problem 1."""
    pytest.importorskip("yaml")
    members = {
        "p/box_ur5/scene0001.yaml": SCENE.encode(),
        "p/box_ur5/request0001.yaml": REQUEST.encode(),
        "p/box_ur5/scene\u0661.yaml": SCENE.replace("shelf", "other").encode(),
    }
    (converted,) = read_problems(_members(tmp_path, members), "ur5")
    assert [sc.obstacles[0].name for sc in converted.scenarios] == ["shelf"]


def test_members_past_the_archives_bound_are_refused_even_when_skipped(tmp_path, monkeypatch):
    """Skipping a member still inflates it: every regular member counts towards the
    archive's bound (64 MiB), matched or not; a corrupt stream is one line too."""
    pytest.importorskip("yaml")
    import repro.scenarios.mbm as mbm
    from repro.errors import ReproError

    monkeypatch.setattr(mbm, "MAX_ARCHIVE_BYTES", 3 << 20)
    members = {f"p/other/blob{i}.bin": b"\0" * (1 << 20) for i in range(4)}
    with pytest.raises(ReproError, match="its members hold more than 3 MiB"):
        read_problems(_members(tmp_path, members, "w:gz"), "ur5")
    broken = tmp_path / "broken.tar.gz"
    data = _members(tmp_path, {"p/box_ur5/scene0001.yaml": SCENE.encode() * 50}, "w:gz")
    broken.write_bytes(data.read_bytes()[:200] + b"\xff" * 200)
    with pytest.raises(ReproError, match="cannot read it as a tar archive"):
        read_problems(broken, "ur5")
