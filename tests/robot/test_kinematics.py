import numpy as np
import pytest
from conftest import random_joints
from numpy.testing import assert_allclose

from repro.robot.kinematics import arm_points, link_frames, wrist_centre
from repro.robot.model import PUMA560, within_limits
from repro.world import bullet_world

LAM = 0.01 * np.pi


def test_wrist_centre_at_zero():
    assert_allclose(wrist_centre(np.zeros(6)), [0.45212, 0.14909, -0.43307], atol=1e-12)


@pytest.mark.parametrize(
    "k, expected",
    [
        (1, (0.4519, 0.1491, -0.4195)),
        (2, (0.4513, 0.1491, -0.4060)),
        (3, (0.4502, 0.1491, -0.3924)),
    ],
)
def test_table4_first_rows(k, expected):
    q = [0, -k * LAM, k * LAM, 0, 0, 0]
    assert_allclose(np.round(wrist_centre(q), 4), expected, atol=1e-12)


def test_batch_equals_single(rng):
    q = random_joints(rng, 20)
    frames = link_frames(q)
    for i in range(len(q)):
        assert_allclose(frames[i], link_frames(q[i]), atol=0)
    assert_allclose(arm_points(q[:, :3]), arm_points(np.c_[q[:, :3], np.zeros((20, 3))]))


def test_three_joint_input_pads_wrist_with_zero(rng):
    q = random_joints(rng, 5, 3)
    assert_allclose(wrist_centre(q), wrist_centre(np.c_[q, np.zeros((5, 3))]))


def test_wrist_joints_do_not_move_wrist_centre(rng):
    q = random_joints(rng, 30)
    q0 = q.copy()
    q0[:, 3:] = 0
    assert_allclose(wrist_centre(q), wrist_centre(q0), atol=1e-14)
    assert_allclose(link_frames(q)[:, 3, :3, 3], wrist_centre(q), atol=1e-14)


def test_dh_equals_pybullet_link_frames(rng):
    q = random_joints(rng, 250)
    with bullet_world([]) as world:
        got = world.link_frames(q)
    want = link_frames(q)
    assert_allclose(got[..., :3, 3], want[..., :3, 3], atol=1e-6)
    assert_allclose(got[..., :3, :3], want[..., :3, :3], atol=1e-6)


def test_within_limits():
    assert within_limits(np.zeros(6))
    assert not within_limits([np.deg2rad(161), 0, 0, 0, 0, 0])
    assert list(within_limits(np.array([PUMA560.lower, PUMA560.upper]))) == [True, True]


def test_closed_form_arm_points_equal_the_dh_product(rng):
    from repro.robot.kinematics import _arm_points_generic

    q = random_joints(rng, 100)
    assert_allclose(arm_points(q), _arm_points_generic(q, PUMA560, False), atol=1e-14)
    assert_allclose(arm_points(q)[:, 1:3], link_frames(q)[:, 1:3, :3, 3], atol=1e-14)
