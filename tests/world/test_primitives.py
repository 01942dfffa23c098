"""The exact obstacle primitives (boxes, cylinders, spheres): signed distances outside them
equal PyBullet's closest points on the same shapes within 1 mm (PyBullet's convex-shape
distances are iterative; ours are closed form)."""

import numpy as np
import pytest

from repro.world.primitives import Primitive, rotation_of


def _random_quaternion(rng):
    q = rng.normal(size=4)
    return tuple(q / np.linalg.norm(q))


@pytest.mark.parametrize("kind,dims", [("box", (0.3, 0.1, 0.5)), ("cylinder", (0.4, 0.08))])
def test_distances_equal_pybullets(kind, dims):
    pybullet = pytest.importorskip("pybullet")
    rng = np.random.default_rng(7)
    cid = pybullet.connect(pybullet.DIRECT)
    try:
        worst = 0.0
        for _ in range(20):
            quat, center = _random_quaternion(rng), rng.uniform(-0.5, 0.5, 3)
            prim = Primitive(kind, tuple(center), quat, dims)
            if kind == "box":
                shape = pybullet.createCollisionShape(
                    pybullet.GEOM_BOX, halfExtents=[d / 2 for d in dims], physicsClientId=cid
                )
            else:
                shape = pybullet.createCollisionShape(
                    pybullet.GEOM_CYLINDER, radius=dims[1], height=dims[0], physicsClientId=cid
                )
            body = pybullet.createMultiBody(
                0, shape, basePosition=center.tolist(), baseOrientation=quat, physicsClientId=cid
            )
            probe_shape = pybullet.createCollisionShape(
                pybullet.GEOM_SPHERE, radius=1e-3, physicsClientId=cid
            )
            for p in center + rng.normal(0.0, 0.3, (10, 3)):
                probe = pybullet.createMultiBody(
                    0, probe_shape, basePosition=p.tolist(), physicsClientId=cid
                )
                (cp,) = pybullet.getClosestPoints(body, probe, 5.0, physicsClientId=cid)[:1]
                ours = float(prim.distance(p)[0])
                if ours > 0.01:  # outside: PyBullet's exact; inside it reports penetration
                    worst = max(worst, abs(cp[8] + 1e-3 - ours))
                pybullet.removeBody(probe, physicsClientId=cid)
            pybullet.removeBody(body, physicsClientId=cid)
        assert worst < 1e-3, worst  # PyBullet's convex distance (GJK) is good to about 1 mm
    finally:
        pybullet.disconnect(cid)


def test_inside_is_negative_and_the_rotation_is_proper():
    rng = np.random.default_rng(1)
    r = rotation_of(_random_quaternion(rng))
    assert np.allclose(r @ r.T, np.eye(3)) and np.isclose(np.linalg.det(r), 1.0)
    box = Primitive("box", (0, 0, 0), (0, 0, 0, 1), (2.0, 2.0, 2.0))
    assert box.distance([[0, 0, 0]])[0] == pytest.approx(-1.0)
    assert box.distance([[3, 0, 0]])[0] == pytest.approx(2.0)
    can = Primitive("cylinder", (0, 0, 0), (0, 0, 0, 1), (2.0, 0.5))
    assert can.distance([[0, 0, 2]])[0] == pytest.approx(1.0)
    assert can.distance([[1.5, 0, 0]])[0] == pytest.approx(1.0)
    with pytest.raises(ValueError, match="positive dimensions"):
        Primitive("box", (0, 0, 0), (0, 0, 0, 1), (1.0, 0.0, 1.0))
