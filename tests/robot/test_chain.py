"""Any serial arm as data (:mod:`repro.robot.chain`): for every shipped arm, the forward
kinematics equal PyBullet's on the same URDF within 1e-6 m over 300 random configurations,
and the collision spheres agree with PyBullet's collision check near obstacles (exactly
for the spherized UR5 and Panda; stated for the iiwa, whose PyBullet model is meshes)."""

import numpy as np
import pytest

from repro.errors import ReproError
from repro.robot.arms import ARMS, arm, arm_path
from repro.robot.chain import read_chain, transform


@pytest.fixture(params=list(ARMS))
def loaded(request):
    pybullet = pytest.importorskip("pybullet")
    name = request.param
    cid = pybullet.connect(pybullet.DIRECT)
    try:
        body = pybullet.loadURDF(str(arm_path(name)), useFixedBase=True, physicsClientId=cid)
        info = [
            pybullet.getJointInfo(body, j, physicsClientId=cid)
            for j in range(pybullet.getNumJoints(body, physicsClientId=cid))
        ]
        joints = {i[1].decode(): i[0] for i in info}
        links = {i[12].decode(): i[0] for i in info}
        yield name, arm(name), pybullet, cid, body, joints, links
    finally:
        pybullet.disconnect(cid)


def _pose(pybullet, cid, body, joints, chain, q):
    for k, j in enumerate(chain.joints):
        pybullet.resetJointState(body, joints[j.name], q[k], physicsClientId=cid)


def test_forward_kinematics_equal_pybullets(loaded):
    name, chain, pybullet, cid, body, joints, links = loaded
    rng = np.random.default_rng(300)
    worst = 0.0
    for q in rng.uniform(chain.lower, chain.upper, (300, chain.dof)):
        _pose(pybullet, cid, body, joints, chain, q)
        frames = chain.frames(q)
        for k, j in enumerate(chain.joints):
            state = pybullet.getLinkState(
                body, links[j.link], computeForwardKinematics=True, physicsClientId=cid
            )
            rot = np.array(pybullet.getMatrixFromQuaternion(state[5])).reshape(3, 3)
            worst = max(worst, np.abs(np.array(state[4]) - frames[k + 1, :3, 3]).max())
            worst = max(worst, np.abs(rot - frames[k + 1, :3, :3]).max())
    assert worst < 1e-6, (name, worst)


@pytest.mark.slow
def test_the_collision_spheres_agree_with_pybullets_check_near_obstacles(loaded):
    name, chain, pybullet, cid, body, joints, _ = loaded
    rng = np.random.default_rng(400)
    agree, gaps = 0, []
    for q in rng.uniform(chain.lower, chain.upper, (400, chain.dof)):
        _pose(pybullet, cid, body, joints, chain, q)
        pts = chain.sphere_centres(q)
        centre = pts[rng.integers(len(pts))] + rng.normal(0.0, 0.08, 3)
        r = rng.uniform(0.03, 0.12)
        shape = pybullet.createCollisionShape(pybullet.GEOM_SPHERE, radius=r, physicsClientId=cid)
        ball = pybullet.createMultiBody(0, shape, basePosition=centre.tolist(), physicsClientId=cid)
        points = pybullet.getClosestPoints(body, ball, 0.5, physicsClientId=cid)
        theirs = min((p[8] for p in points), default=0.5)
        ours = min(float(chain.clearance(q, [centre], [r])[0]), 0.5)
        agree += (theirs < 0) == (ours < 0)
        gaps.append(abs(theirs - ours))
        pybullet.removeBody(ball, physicsClientId=cid)
    if name in ("ur5", "panda"):  # the same spheres: the same distances
        assert agree == 400 and max(gaps) < 1e-9, (name, agree, max(gaps))
    else:  # spheres along the links against PyBullet's meshes
        assert agree >= 0.9 * 400, (name, agree)


def test_the_chains_have_their_known_structure():
    assert [a.dof for a in map(arm, ARMS)] == [6, 7, 7]
    ur5 = arm("ur5")
    assert ur5.links[-1] == "wrist_3_link" and len(ur5.spheres) == 40  # the gripper's too
    assert len(arm("panda").spheres) == 59
    assert np.allclose(transform((1, 2, 3), (0, 0, np.pi / 2))[:3, :3] @ [1, 0, 0], [0, 1, 0])


def test_a_urdf_that_is_no_revolute_tree_is_refused(tmp_path):
    bad = tmp_path / "slider.urdf"
    bad.write_text(
        '<robot name="s"><link name="a"/><link name="b"/><joint name="j" type="prismatic">'
        '<parent link="a"/><child link="b"/><axis xyz="1 0 0"/></joint></robot>'
    )
    with pytest.raises(ReproError, match="is prismatic; only revolute arms"):
        read_chain(bad)
    (tmp_path / "broken.urdf").write_text("<robot")
    with pytest.raises(ReproError, match="cannot read it as a URDF"):
        read_chain(tmp_path / "broken.urdf")
    with pytest.raises(ReproError, match="unknown arm 'puma'"):
        arm("puma")
