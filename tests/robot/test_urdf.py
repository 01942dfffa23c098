import numpy as np
from numpy.testing import assert_allclose

from repro.robot.model import PUMA560
from repro.robot.urdf import URDF_PATH, urdf_text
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
