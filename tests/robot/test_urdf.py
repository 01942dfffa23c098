from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from repro.errors import ReproError
from repro.robot.model import PUMA560
from repro.robot.urdf import DEFAULT_OUT, MAX_LINK_RADIUS, URDF_PATH, urdf_text, write_urdf
from repro.world import bullet_world


def test_committed_urdf_is_not_stale():
    assert URDF_PATH.read_text() == urdf_text(), "run `repro urdf` and commit urdf/puma560.urdf"


def test_joints_and_limits_in_pybullet():
    with bullet_world([]) as world:
        p, cid = world.pybullet, world.client
        assert p.getNumJoints(world.arm, physicsClientId=cid) == 6
        for j in range(6):
            info = p.getJointInfo(world.arm, j, physicsClientId=cid)
            assert info[1].decode() == f"joint{j + 1}"
            assert info[12].decode() == f"link{j + 1}"
            assert info[2] == p.JOINT_REVOLUTE
            assert_allclose(info[8:10], (PUMA560.lower[j], PUMA560.upper[j]), atol=1e-10)
            assert_allclose(info[13], (0, 0, 1))


def test_only_the_three_arm_links_collide():
    with bullet_world([]) as world:
        p, cid = world.pybullet, world.client
        shapes = {
            j: p.getCollisionShapeData(world.arm, j, physicsClientId=cid) for j in range(-1, 6)
        }
    assert [j for j, s in shapes.items() if s] == [0, 1, 2]
    assert all(s[0][2] == p.GEOM_CAPSULE for j, s in shapes.items() if s)


def test_other_link_radius_generates_other_capsules():
    text = urdf_text(link_radius=0.08)
    assert 'radius="0.08"' in text and np.isclose(float(text.count("<capsule")), 6)


@pytest.mark.parametrize("radius", [float("nan"), float("inf"), -1.0, 0.0, 0.16, True, "0.05"])
def test_write_urdf_refuses_a_bad_link_radius(radius, tmp_path):
    with pytest.raises(ReproError, match="link radius: must be"):
        write_urdf(tmp_path / "a.urdf", link_radius=radius)
    assert list(tmp_path.iterdir()) == []


def test_default_output_is_relative_and_the_committed_file_stays_in_the_checkout():
    assert DEFAULT_OUT == Path("urdf/puma560.urdf") and not DEFAULT_OUT.is_absolute()
    assert URDF_PATH == Path(__file__).resolve().parents[2] / "urdf" / "puma560.urdf"
    assert write_urdf.__defaults__[0] == DEFAULT_OUT
    assert urdf_text(link_radius=MAX_LINK_RADIUS).count("<capsule") == 6
