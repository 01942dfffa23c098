import numpy as np
from numpy.testing import assert_allclose

from repro.planners.field import (
    Field,
    attraction,
    eq17_step,
    inside_influence,
    magnitude,
    potential,
    repulsion,
    resultant,
)
from repro.planners.params import PlannerParams
from repro.world.obstacles import Ball

C = np.array([[0.4, -0.3, -0.15], [0.6, 0.35, -0.1]])
R = np.array([0.25, 0.15])
RHO0 = 1.0 * R
G = np.array([0.35, -0.25, 0.40])


def test_attraction_is_k_rho_towards_target():
    X = np.array([0.1, 0.2, 0.3])
    F = attraction(X, G, 10.0)
    assert_allclose(magnitude(F), 10.0 * np.linalg.norm(G - X))
    assert_allclose(F / magnitude(F), (G - X) / np.linalg.norm(G - X))


def test_force_is_minus_gradient_of_potential(rng):
    pts = rng.uniform(-0.2, 1.0, (400, 3))
    dist = np.linalg.norm(pts[:, None] - C, axis=-1) - R
    pts = pts[np.all(dist > 0.01, axis=1)]  # outside the balls, off the surfaces
    pts = pts[np.all(np.abs(dist[np.all(dist > 0.01, axis=1)] - RHO0) > 1e-3, axis=1)]
    assert len(pts) > 100
    h = 1e-6
    grad = np.zeros_like(pts)
    for k in range(3):
        e = np.zeros(3)
        e[k] = h
        grad[:, k] = (
            potential(pts + e, G, C, R, RHO0, 10.0, 1.0)
            - potential(pts - e, G, C, R, RHO0, 10.0, 1.0)
        ) / (2 * h)
    F = resultant(pts, G, C, R, RHO0, 10.0, 1.0)
    assert_allclose(F, -grad, rtol=1e-5, atol=1e-4)
    assert np.any(magnitude(repulsion(pts, C, R, RHO0, 1.0)) > 0)  # some inside a zone


def test_repulsion_vanishes_beyond_rho0_and_grows_towards_surface():
    c, r = C[:1], R[:1]
    u = np.array([1.0, 0.0, 0.0])
    gaps = np.linspace(0.01, 0.5, 50)  # distance from the surface
    pts = c[0] + (r[0] + gaps)[:, None] * u
    F = repulsion(pts, c, r, RHO0[:1], 1.0)
    mag = magnitude(F)
    assert np.all(mag[gaps > RHO0[0]] == 0.0)
    inside = gaps < RHO0[0]
    assert np.all(np.diff(mag[inside]) < 0)  # decreasing away from the surface
    assert_allclose(F[inside] / mag[inside, None], np.tile(u, (inside.sum(), 1)))


def test_repulsion_inside_a_ball_points_outwards():
    X = C[0] + np.array([0.0, 0.1, 0.0])
    F = repulsion(X, C[:1], R[:1], RHO0[:1], 1.0)
    assert F[1] > 0 and abs(F[0]) < 1e-12 and abs(F[2]) < 1e-12


def test_eq17_unit_step():
    X = np.array([0.0, 0.0, 0.0])
    F = np.array([3.0, 4.0, 0.0])
    assert_allclose(eq17_step(X, F, 0.02), [0.012, 0.016, 0.0])


def test_goal_influence_zone_detection():
    # Sec. 5.1's goal is 0.305 m above the ball's surface: inside the zone for b >= 1.22
    c, r = C[:1], R[:1]
    assert not inside_influence(G, c, r, 1.0 * r)[0]
    assert inside_influence(G, c, r, 1.25 * r)[0]


def test_planner_forces_equal_the_potential_module(rng):
    p = PlannerParams(b=1.3)
    balls = (Ball((0.4, -0.3, -0.15), 0.25), Ball((0.6, 0.35, -0.1), 0.15))
    f = Field(balls, p, Ball((0.0, 0.0, 0.0), 0.075))
    X = rng.uniform(-0.5, 1.0, (200, 3))
    g = np.array([0.3, -0.15, 0.72])
    want = resultant(X, g, f.centers, f.radii, f.rho0, p.k_att, p.eta)
    assert_allclose(f.forces(X, g), want, rtol=1e-12, atol=1e-12)
    assert_allclose([f.force_py(*x, tuple(g)) for x in X], want, rtol=1e-12, atol=1e-10)
    assert np.any(np.linalg.norm(want - p.k_att * (g - X), axis=1) > 0)  # repulsion present
