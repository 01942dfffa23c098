import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from repro.world.obstacles import Box, box_to_balls, points_to_balls, rotation_from_rpy


def covered(points, balls, tol=1e-9):
    centers = np.array([b.center for b in balls])
    radii = np.array([b.radius for b in balls])
    d = np.linalg.norm(points[:, None, :] - centers[None], axis=-1)
    return np.all(np.any(d <= radii + tol, axis=1))


def test_cube_gives_one_ball():
    balls = box_to_balls(Box((0.1, 0.2, 0.3), (0.4, 0.4, 0.4)))
    assert len(balls) == 1
    assert_allclose(balls[0].radius, np.sqrt(3) / 2 * 0.4)
    assert_allclose(balls[0].center, (0.1, 0.2, 0.3))


def test_long_box_is_split():
    balls = box_to_balls(Box((0, 0, 0), (1, 1, 4)))
    # 1 x 1 x 4 -> two 1 x 1 x 2 halves (2 < 3), each with its circumscribed ball
    assert len(balls) == 2
    assert_allclose(sorted(b.center[2] for b in balls), [-1.0, 1.0])
    assert_allclose([b.radius for b in balls], [np.sqrt(6) / 2] * 2)


def test_rotated_box_splits_along_its_own_long_axis():
    R = rotation_from_rpy([0, 0, np.pi / 2])
    balls = box_to_balls(Box((0, 0, 0), (4, 1, 1), tuple(map(tuple, R))))
    assert_allclose(sorted(b.center[1] for b in balls), [-1.0, 1.0], atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(
    size=st.tuples(*[st.floats(0.05, 2.0)] * 3),
    rpy=st.tuples(*[st.floats(-np.pi, np.pi)] * 3),
    center=st.tuples(*[st.floats(-1, 1)] * 3),
)
def test_every_point_of_a_box_is_inside_its_balls(size, rpy, center):
    box = Box(center, size, tuple(map(tuple, rotation_from_rpy(rpy))))
    balls = box_to_balls(box)
    rng = np.random.default_rng(0)
    local = rng.uniform(-0.5, 0.5, (300, 3)) * np.array(size)
    pts = np.vstack([box.corners(), np.array(center) + local @ box.R.T])
    assert covered(pts, balls)
    for b in balls:  # no ball is elongated any more: radius <= circumscribed radius of the box
        assert b.radius <= 0.5 * np.linalg.norm(size) + 1e-12


def test_too_elongated_box_is_refused():
    import pytest

    with pytest.raises(ValueError, match="halvings"):
        box_to_balls(Box((0, 0, 0), (1e-9, 1e-9, 10.0)))


def test_point_set_is_covered(rng):
    pts = rng.normal(size=(400, 3)) * [0.05, 0.05, 0.5]
    balls = points_to_balls(pts)
    assert len(balls) > 1
    assert covered(pts, balls)


def test_flat_point_set_terminates():
    pts = np.array([[x, y, 0.0] for x in np.linspace(0, 1, 5) for y in np.linspace(0, 1, 5)])
    balls = points_to_balls(pts, max_depth=4)
    assert covered(pts, balls) and len(balls) <= 16
