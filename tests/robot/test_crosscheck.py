"""Table 1's PUMA560 against the Robotics Toolbox's URDF (:mod:`repro.robot.crosscheck`):
the shipped file is the wheel's, the chain reader reads it as PyBullet does, the points
compared are the right ones, and the fit finds what docs/puma-crosscheck.md reports: the
same arm up to a base shift of 671.8 mm and joint offsets, with a residual of about a
millimetre that three constants (a2, d2 and the forearm's length) explain entirely."""

import base64
import hashlib
import re

import numpy as np
import pytest
from numpy.testing import assert_allclose

from repro.robot.crosscheck import (
    ELBOW,
    RTB_PUMA,
    WRIST,
    crosscheck_markdown,
    fit_rtb_puma,
    measured_constants,
    rtb_chain,
)
from repro.robot.model import A2, A3, D2, D4

SOURCE = RTB_PUMA.parent / "SOURCE.md"
DEG = np.pi / 180
MM = 1e-3


@pytest.fixture(scope="module")
def result():
    return fit_rtb_puma(n=100, seed=0)


def test_the_urdf_is_the_one_the_wheel_ships():
    digest = hashlib.sha256(RTB_PUMA.read_bytes()).digest()
    source = SOURCE.read_text(encoding="utf-8")
    (recorded,) = re.findall(r"SHA-256 of `puma560_robot.urdf`: `([0-9a-f]{64})`", source)
    (record,) = re.findall(r"sha256=([A-Za-z0-9_-]{43})", source)  # the wheel's RECORD
    assert digest.hex() == recorded
    assert base64.urlsafe_b64encode(digest).decode().rstrip("=") == record
    licence = (RTB_PUMA.parent / "LICENSE").read_text(encoding="utf-8")
    assert licence.startswith("MIT License\n\nCopyright (c) ")


def test_the_chain_reader_reads_the_urdf_as_pybullet_does(tmp_path):
    pybullet = pytest.importorskip("pybullet")
    text = re.sub(r"<visual>.*?</visual>", "", RTB_PUMA.read_text(), flags=re.S)
    path = tmp_path / "puma560_no_visuals.urdf"  # the meshes are not shipped
    path.write_text(text)
    chain = rtb_chain()
    cid = pybullet.connect(pybullet.DIRECT)
    try:
        body = pybullet.loadURDF(str(path), useFixedBase=True, physicsClientId=cid)
        worst = 0.0
        for q in np.random.default_rng(1).uniform(-np.pi, np.pi, (50, 6)):
            for j in range(6):
                pybullet.resetJointState(body, j, q[j], physicsClientId=cid)
            frames = chain.frames(q)
            for j in range(6):
                state = pybullet.getLinkState(body, j, True, True, physicsClientId=cid)
                rot = np.array(pybullet.getMatrixFromQuaternion(state[5])).reshape(3, 3)
                worst = max(worst, np.abs(np.array(state[4]) - frames[j + 1, :3, 3]).max())
                worst = max(worst, np.abs(rot - frames[j + 1, :3, :3]).max())
    finally:
        pybullet.disconnect(cid)
    assert worst < 1e-6


def _distance_to_axis(point, frames, chain, k):
    """Distances (n,) of points (n, 3) from their joint k's axis (k from 1)."""
    u = frames[:, k, :3, :3] @ chain.joints[k - 1].axis
    return np.linalg.norm(np.cross(point - frames[:, k, :3, 3], u), axis=1)


def test_their_elbow_and_wrist_frames_are_the_points_we_compare():
    chain = rtb_chain()
    q = np.random.default_rng(2).uniform(-np.pi, np.pi, (50, 6))
    f = chain.frames(q)
    q0 = q.copy()
    q0[:, 3:] = 0
    assert_allclose(
        chain.frames(q0)[:, (ELBOW, WRIST)][..., :3, 3], f[:, (ELBOW, WRIST)][..., :3, 3]
    )
    wrist, elbow = f[:, WRIST, :3, 3], f[:, ELBOW, :3, 3]
    # within 1e-9 m: the URDF writes pi/2 as 1.570796325 (2e-9 rad short)
    for k in (4, 5, 6):  # axes 4-6 meet at the wrist centre
        assert _distance_to_axis(wrist, f, chain, k).max() < 1e-9
    for k in (3, 4):  # the elbow lies on axes 3 and 4
        assert _distance_to_axis(elbow, f, chain, k).max() < 1e-9


def test_the_constants_read_off_the_axes():
    ours, theirs = measured_constants(rtb_chain())
    # d1, a2, a3, d2, d4, sqrt(a3^2 + d4^2), flange
    assert_allclose(ours, [0, A2, A3, D2, D4, np.hypot(A3, D4), 0], atol=1e-12)
    assert_allclose(
        theirs, [0.6718, np.hypot(0.4318, 0.0203), 0, 0.1501, 0.4331, 0.4331, 0.0558], atol=1e-9
    )


@pytest.mark.slow
def test_the_map_is_the_one_found(result):
    assert result.signs == (1, 1, 1, 1, 1, 1)
    o = np.array(result.offsets)
    # joint 2's zero turns by the angle of the URDF's 20.3 mm offset on the upper arm, and
    # the forearm's (joints 2 + 3) back by the angle of Table 1's a3 at the forearm
    assert abs(np.angle(np.exp(1j * (o[0] - np.pi)))) < 0.2 * DEG
    assert abs(np.mod(o[1], 2 * np.pi) - np.pi - np.arctan2(0.0203, 0.4318)) < 0.15 * DEG
    assert abs(o[1] + o[2] + np.arctan2(A3, D4)) < 0.15 * DEG
    assert_allclose(o[3:], 0, atol=1e-6)
    assert_allclose(result.wrist_in, np.eye(3), atol=1e-6)
    assert_allclose(result.wrist_out, np.eye(3), atol=1e-6)
    rotation = np.arccos((np.trace(result.base[:3, :3]) - 1) / 2)
    assert rotation < 0.01 * DEG  # both models' axis 1 points up
    assert np.linalg.norm(result.base[:3, 3] - [0, 0, 0.6718]) < 1 * MM


def test_the_residual_is_a_millimetre_and_three_constants_explain_it(result):
    """About 1 mm is left: Table 1's and the URDF's constants differ by 1.01 mm in d2, 0.48
    mm in a2 and 0.45 mm in the forearm (the bounds: a median well above 0 and below their
    sum, a maximum a little above it).  With a2, d2 and d4 fitted it is gone (to the URDF's
    pi/2 written as 1.570796325), and the fitted values are the URDF's."""
    for median, worst in (result.elbow, result.wrist):
        assert 0.3 * MM < median < 1.5 * MM and worst < 2.5 * MM
    assert max(result.fitted_elbow[1], result.fitted_wrist[1]) < 1e-4 * MM
    fitted = {c.name.split(",")[0]: c.fitted for c in result.constants}
    assert_allclose(fitted["a2"], np.hypot(0.4318, 0.0203), atol=1e-9)
    assert_allclose(fitted["d2"], 0.1501, atol=1e-9)
    assert_allclose(fitted["sqrt(a3^2 + d4^2)"], 0.4331, atol=1e-9)
    assert result.orientation[1] < 1e-6  # the wrists are the same once the arm is mapped
    # the URDF's axis 4 passes through the elbow, Table 1's a3 = 20.32 mm beside it
    assert abs(result.axis4[0] - np.arctan2(A3, D4)) < 0.15 * DEG


def test_the_joint_ranges(result):
    ranges = result.ranges
    assert_allclose([r.theirs[1] for r in ranges], [np.pi] + [np.pi / 2] * 5)
    assert_allclose(
        [r.share for r in ranges if r.joint in (1, 4, 5, 6)], [1, 9 / 14, 0.9, 90 / 266]
    )
    assert 0.45 < ranges[1].share < 0.55 and 0.45 < ranges[2].share < 0.55


def test_the_markdown_section(result):
    text = crosscheck_markdown(result)
    assert text.startswith("## ")
    for line in text.splitlines():
        if line.startswith("|"):
            assert len(re.split(r"(?<!\\)\|", line.strip().strip("|"))) in (3, 5, 7), line
    assert f"| 2 | +1 | {np.rad2deg(result.offsets[1]):.3f} |" in text
    assert "| a2, axis 2 to axis 3 | 431.800 | 432.277 | +0.477 | 432.277 |" in text
