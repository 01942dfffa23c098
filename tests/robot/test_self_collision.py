"""Self-collision: the pairs of an arm's own links that are checked (the SRDF's rule, or
adjacency without one), their verdicts against PyBullet's own query between the links of
the same spherized URDF, and the bound the exact motion test takes for a pair."""

from __future__ import annotations

import dataclasses

import numpy as np
import pybullet as pb
import pytest

from repro.cli import main
from repro.errors import ReproError
from repro.planners.motion import ArmChecker
from repro.robot.arms import arm, arm_path, robot_of
from repro.robot.chain import Sphere
from repro.robot.dh import chain_from_dh
from repro.robot.srdf import MAX_SELF_PAIRS, with_self_collision
from repro.world.arm_world import ArmWorld

CONFIGURATIONS = 2000


def _pybullet_verdicts(name: str, Q: np.ndarray) -> np.ndarray:
    """Whether PyBullet finds any two of the checked links touching (getClosestPoints
    between links of the one body, distance 0), at each configuration of Q."""
    chain = arm(name)
    cid = pb.connect(pb.DIRECT)
    try:
        body = pb.loadURDF(str(arm_path(name)), useFixedBase=True, physicsClientId=cid)
        index = {pb.getBodyInfo(body, physicsClientId=cid)[0].decode(): -1}
        joint_index = {}
        for i in range(pb.getNumJoints(body, physicsClientId=cid)):
            info = pb.getJointInfo(body, i, physicsClientId=cid)
            index[info[12].decode()] = i
            joint_index[info[1].decode()] = i
        link_pairs = sorted(
            {
                tuple(sorted((index[chain.spheres[i].link], index[chain.spheres[j].link])))
                for i, j in chain.self_pairs
            }
        )
        out = np.zeros(len(Q), dtype=bool)
        for k, q in enumerate(Q):
            for joint, v in zip(chain.joints, q, strict=True):
                pb.resetJointState(body, joint_index[joint.name], float(v), physicsClientId=cid)
            out[k] = any(
                p[8] <= 0.0
                for a, b in link_pairs
                for p in pb.getClosestPoints(body, body, 0.0, a, b, physicsClientId=cid)
            )
        return out
    finally:
        pb.disconnect(cid)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_self_collision_verdicts_equal_pybullets_on_random_configurations(name):
    """On 2,000 configurations drawn within the limits, the checker's self-collision
    verdicts (the compiled kernel's, through the checker) and PyBullet's agree on every
    one; about half the UR5's and a tenth of the Panda's self-collide."""
    chain = arm(name)
    Q = np.random.default_rng(11).uniform(chain.lower, chain.upper, (CONFIGURATIONS, chain.dof))
    world = ArmWorld(chain, ())
    ours = ArmChecker(world).in_collision(Q)
    theirs = _pybullet_verdicts(name, Q)
    assert (ours == (world.self_clearances(Q).min(axis=1) <= 0)).all()
    assert int((ours != theirs).sum()) == 0
    assert 0.05 * CONFIGURATIONS < ours.sum() < 0.95 * CONFIGURATIONS


def test_the_pairs_follow_the_srdf_and_never_join_one_body_or_adjacent_bodies():
    ur5 = arm("ur5")
    assert "SRDF ur5_spherized.srdf" in ur5.self_rule and len(ur5.self_pairs) == 383
    links = {frozenset((ur5.spheres[i].link, ur5.spheres[j].link)) for i, j in ur5.self_pairs}
    assert frozenset(("forearm_link", "wrist_3_link")) in links
    assert frozenset(("base_link", "shoulder_link")) not in links  # adjacent
    for i, j in ur5.self_pairs:
        assert abs(ur5.spheres[i].frame - ur5.spheres[j].frame) > 1
    bare = with_self_collision(ur5, None)  # without the SRDF: more pairs
    assert "no SRDF" in bare.self_rule and set(ur5.self_pairs) < set(bare.self_pairs)


def test_a_users_srdf_beside_its_urdf_is_read_and_a_wrong_one_refused(tmp_path, capsys):
    src = arm_path("ur5")
    f = tmp_path / "myarm.urdf"
    f.write_text(src.read_text())
    assert "no SRDF" in robot_of(str(f)).self_rule
    (tmp_path / "myarm.srdf").write_text(src.with_suffix(".srdf").read_text())
    assert robot_of(str(f)).self_pairs == arm("ur5").self_pairs
    (tmp_path / "myarm.srdf").write_text(
        '<robot name="x"><disable_collisions link1="a" link2="b"/></robot>'
    )
    with pytest.raises(ReproError, match="names none of the arm's links"):
        robot_of(str(f))
    assert main(["check", "paper-5.1", "--robot", str(f)]) == 2
    assert "myarm.srdf: names none of the arm's links" in capsys.readouterr().err


def test_a_pairs_bound_holds_its_distances_rate():
    """The distance of a pair changes no faster than the distal sphere moves about the
    joints between the two (finite differences at random configurations)."""
    chain = arm("panda")
    bounds = chain.pair_arms()
    rng = np.random.default_rng(2)
    for _ in range(50):
        q = rng.uniform(chain.lower, chain.upper)
        dq = rng.normal(size=chain.dof) * 1e-6
        world = ArmWorld(chain, ())
        change = np.abs(world.self_clearances(q + dq) - world.self_clearances(q))[0]
        assert (change <= np.abs(dq) @ bounds.T + 1e-12).all()


def test_a_posed_scene_starts_the_panda_where_it_does_not_collide_with_itself():
    """Table 3's T0 is the zero configuration; the Panda's folds its hand onto its fifth
    link (3.2 cm deep), so a posed paper scene starts it at its SRDF's nearest named
    configuration that is free ("extended"); the UR5's zero configuration is free."""
    from repro.scenarios.arm import posed_start

    panda = arm("panda")
    zero = np.clip(np.zeros(7), panda.lower, panda.upper)
    assert ArmWorld(panda, ()).colliding(zero)
    extended = dict(panda.named_states)["extended"]
    assert posed_start(panda) == tuple(np.clip(extended, panda.lower, panda.upper))
    assert not ArmWorld(panda, ()).colliding(np.asarray(posed_start(panda)))
    assert posed_start(arm("ur5")) == (0.0,) * 6


def test_an_arm_of_too_many_self_collision_pairs_is_refused_before_listing_them():
    """1,200 spheres on three non-adjacent links: 480,000 pairs, more than the bound; the
    count is made link by link, not pair by pair (it answers at once)."""
    rows = [dict(a=0.1, alpha=0.0, d=0.0, lower=-1.0, upper=1.0)] * 4
    spheres = tuple(Sphere(f, np.zeros(3), 0.01) for f in (0, 2, 4) for _ in range(400))
    chain = dataclasses.replace(chain_from_dh(rows, name="many"), spheres=spheres)
    with pytest.raises(ReproError, match=f"many: 480000 pairs .* more than {MAX_SELF_PAIRS}"):
        with_self_collision(chain, None)
