import subprocess
import sys

import numpy as np
import pytest
from conftest import random_joints
from numpy.testing import assert_allclose

from repro.robot.kinematics import wrist_centre
from repro.world import AnalyticWorld, bullet_world, open_world
from repro.world.obstacles import Ball
from repro.world.render import render


def test_context_manager_disconnects():
    with bullet_world([]) as world:
        cid = world.client
        assert world.pybullet.isConnected(physicsClientId=cid)
    assert not world.pybullet.isConnected(physicsClientId=cid)


def test_several_worlds_do_not_interfere(rng):
    q_a, q_b = random_joints(rng, 2)
    with bullet_world([Ball((0.5, 0, 0), 0.1)]) as a, bullet_world([]) as b:
        assert a.client != b.client
        a.set_joints(q_a)
        b.set_joints(q_b)
        assert_allclose(a.joints(), q_a, atol=1e-12)
        assert_allclose(b.joints(), q_b, atol=1e-12)
        assert_allclose(a.current_link_frames()[3, :3, 3], wrist_centre(q_a), atol=1e-6)
        assert_allclose(b.current_link_frames()[3, :3, 3], wrist_centre(q_b), atol=1e-6)
        assert len(a.ball_ids) == 1 and len(b.ball_ids) == 0


def test_queries_restore_the_arm(rng):
    q = random_joints(rng, 4)
    with bullet_world([Ball((0.5, 0, 0), 0.1)]) as world:
        world.set_joints(q[0])
        world.in_collision(q[1:])
        world.clearance(q[1:])
        assert_allclose(world.joints(), q[0], atol=1e-12)


def test_link_points_agree(rng):
    q = random_joints(rng, 50, 3)
    with bullet_world([]) as world:
        assert_allclose(world.link_points(q), AnalyticWorld([]).link_points(q), atol=1e-6)


def test_open_world_rejects_unknown_backend():
    with pytest.raises(ValueError, match="unknown backend"), open_world("gazebo", []):
        pass


@pytest.mark.slow
def test_import_has_no_side_effects():
    """Importing every module connects no client: the first connect still gets id 0."""
    code = (
        "import pkgutil, importlib, repro, pybullet\n"
        "for m in pkgutil.walk_packages(repro.__path__, 'repro.'):\n"
        "    importlib.import_module(m.name)\n"
        "print(pybullet.connect(pybullet.DIRECT))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip().splitlines()[-1] == "0"


def test_render_makes_an_image():
    with bullet_world([Ball((0.5, 0.0, 0.0), 0.1)]) as world:
        img = render(world, 64, 48)
    assert img.shape == (48, 64, 3) and img.std() > 0


def test_the_shared_bullet_world_answers_as_a_fresh_one(rng):
    from repro.world import shared_bullet_world

    for _ in range(4):
        m = int(rng.integers(0, 5))
        balls = [
            Ball(tuple(rng.uniform(-0.6, 0.6, 3)), float(rng.uniform(0.05, 0.25))) for _ in range(m)
        ]
        q = random_joints(rng, 300, 3)
        with bullet_world(balls) as fresh:
            want = fresh.in_collision(q)
        with shared_bullet_world(balls) as shared:
            assert shared.balls == tuple(balls) and len(shared.ball_ids) == m
            assert np.array_equal(shared.in_collision(q), want)
            assert [shared.colliding(x) for x in q[:40]] == want[:40].tolist()


def test_nested_and_threaded_shared_worlds_keep_their_own_balls():
    import threading

    from repro.world import shared_bullet_world

    a, b = [Ball((0.4, -0.3, -0.15), 0.25)], [Ball((0.0, 0.5, 0.5), 0.1)]
    with shared_bullet_world(a) as outer:
        with shared_bullet_world(b) as inner:
            assert inner is not outer and inner.balls == tuple(b)
        assert outer.balls == tuple(a) and len(outer.ball_ids) == 1
    seen = {}

    def plan_in_thread(name, balls):
        with shared_bullet_world(balls) as w:
            seen[name] = (id(w), w.balls)

    threads = [
        threading.Thread(target=plan_in_thread, args=(n, x)) for n, x in (("a", a), ("b", b))
    ]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert seen["a"][0] != seen["b"][0]
    assert seen["a"][1] == tuple(a) and seen["b"][1] == tuple(b)
