"""The extreme-point jump-out of Sec. 4.2.4, compiled: BQGA's fitness (in pieces, and in one
pass on a world with compiled balls) and the
workspace RRT's growth (references: ``bqga_move``'s fitness in
:mod:`repro.planners.improved.jump_out` and :func:`repro.planners.improved.rrt.grow_tree`)."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .checks import CHECKS, motion_memo
from .field import force
from .geometry import arm_hits, arm_points_one, segment_hits
from .jit import kernel
from .motion import FREE


@kernel
def bqga_points(T, lam, lower, upper, consts, tol):
    """For the BQGA displacements ``lam`` (n, 3) from T: which stay within the limits
    (``tol`` of slack) and the arm points (n, 4, 3) of every one."""
    n = lam.shape[0]
    ok = np.ones(n, dtype=np.bool_)
    pts = np.empty((n, 4, 3))
    q = np.empty(3)
    for i in range(n):
        for k in range(3):
            q[k] = T[k] + lam[i, k]
            if q[k] < lower[k] - tol or q[k] > upper[k] + tol:
                ok[i] = False
        arm_points_one(q, consts, pts[i])
    return ok, pts


@kernel
def force_norms(ends, Xg, f):
    """|F| of Eq. (16) of the field ``f`` at the end points (n, 3) towards Xg."""
    out = np.empty(ends.shape[0])
    for i in range(ends.shape[0]):
        fx, fy, fz = force(ends[i, 0], ends[i, 1], ends[i, 2], Xg[0], Xg[1], Xg[2], f)
        out[i] = math.sqrt(fx * fx + fy * fy + fz * fz)
    return out


@kernel
def bqga_fitness(T, lam, lower, upper, consts, tol, moved_only, balls, f, Xg, counts):
    """BQGA's fitness in one pass, for a checker whose world offers its compiled ``balls``:
    |F| of Eq. (16) towards Xg at the end of each displacement ``lam`` (n, 3) from T, inf
    where it leaves the limits (``tol`` of slack), is zero (with ``moved_only``) or collides.
    The same operations as :func:`bqga_points`, the Table 2 verdict
    (:func:`repro.kernels.checks.configs_free`) and :func:`force_norms`, one check counted
    per displacement within the limits."""
    n = lam.shape[0]
    fit = np.full(n, np.inf)
    pts = np.empty((4, 3))
    q = np.empty(3)
    checked = 0
    for i in range(n):
        ok = True
        moved = False
        for k in range(3):
            q[k] = T[k] + lam[i, k]
            if q[k] < lower[k] - tol or q[k] > upper[k] + tol:
                ok = False
            if lam[i, k] != 0.0:
                moved = True
        if not ok or (moved_only and not moved):
            continue
        checked += 1
        arm_points_one(q, consts, pts)
        if arm_hits(pts, balls.centers, balls.inflated):
            continue
        fx, fy, fz = force(pts[3, 0], pts[3, 1], pts[3, 2], Xg[0], Xg[1], Xg[2], f)
        fit[i] = math.sqrt(fx * fx + fy * fy + fz * fz)
    counts[CHECKS] += checked
    return fit


@kernel
def grow_tree(start, samples, centers, radii, step):
    """The workspace RRT from ``start`` through the drawn ``samples`` (n, 3): (nodes,
    parents, how many nodes)."""
    n = samples.shape[0]
    nodes = np.empty((n + 1, 3))
    parents = np.full(n + 1, -1, dtype=np.intp)
    nodes[0] = start
    k = 1
    q_new = np.empty(3)
    for s in range(n):
        best, near = np.inf, 0
        for i in range(k):
            dx = nodes[i, 0] - samples[s, 0]
            dy = nodes[i, 1] - samples[s, 1]
            dz = nodes[i, 2] - samples[s, 2]
            d = dx * dx + dy * dy + dz * dz
            if d < best:
                best, near = d, i
        vx = samples[s, 0] - nodes[near, 0]
        vy = samples[s, 1] - nodes[near, 1]
        vz = samples[s, 2] - nodes[near, 2]
        dist = math.sqrt(vx * vx + vy * vy + vz * vz)
        if dist < step:
            q_new[:] = samples[s]
        else:
            q_new[0] = nodes[near, 0] + step * vx / dist
            q_new[1] = nodes[near, 1] + step * vy / dist
            q_new[2] = nodes[near, 2] + step * vz / dist
        if centers.shape[0] and segment_hits(nodes[near], q_new, centers, radii):
            continue
        nodes[k] = q_new
        parents[k] = near
        k += 1
    return nodes, parents, k


@kernel
def bloch_solutions(phi, theta, lower, upper):
    """BQGA's step (2)/(6): the three solutions (3P, n) of each chromosome's Bloch
    coordinates (cos phi sin theta, sin phi sin theta, cos theta), mapped to the box."""
    P, n = phi.shape
    x = np.empty((3 * P, n))
    for i in range(P):
        for j in range(n):
            st = math.sin(theta[i, j])
            u0 = math.cos(phi[i, j]) * st
            u1 = math.sin(phi[i, j]) * st
            u2 = math.cos(theta[i, j])
            span = upper[j] - lower[j]
            x[i, j] = lower[j] + 0.5 * (u0 + 1.0) * span
            x[P + i, j] = lower[j] + 0.5 * (u1 + 1.0) * span
            x[2 * P + i, j] = lower[j] + 0.5 * (u2 + 1.0) * span
    return x


@kernel
def rotate_and_mutate(phi, theta, g_phi, g_theta, rotation, flip):
    """BQGA's step (5): turn every qubit by ``rotation`` towards the global best chromosome
    (the shortest way round for phi), then apply the quantum NOT where ``flip``."""
    P, n = phi.shape
    new_phi, new_theta = np.empty((P, n)), np.empty((P, n))
    half_pi = 0.5 * np.pi
    for i in range(P):
        for j in range(n):
            d = g_phi[j] - phi[i, j]
            dphi = math.atan2(math.sin(d), math.cos(d))
            p = phi[i, j] + rotation * np.sign(dphi)
            t = theta[i, j] + rotation * np.sign(g_theta[j] - theta[i, j])
            if flip[i, j]:
                p, t = half_pi - p, half_pi - t
            new_phi[i, j], new_theta[i, j] = p, t
    return new_phi, new_theta


@kernel
def bqga_search(phi, theta, flips, lower, upper, rotation, T, limits, consts, balls, f, Xg, counts):
    """The generations of :func:`repro.planners.improved.bqga.bqga_minimise` in one call,
    for the continuous displacement (no quantum) on a world with compiled ``balls``: from
    the initial Bloch angles ``phi``, ``theta`` (P, n) and each generation's mutation flags
    ``flips`` (G + 1, P, n) (drawn by the caller, in the reference's order), every solution
    (3P (G + 1), n) in the box [lower, upper] and its fitness (:func:`bqga_fitness` with
    the joint ``limits`` (2, 3)), unsorted."""
    P, n = phi.shape
    G = flips.shape[0]
    X = np.empty((3 * P * G, n))
    F = np.empty(3 * P * G)
    g_phi, g_theta = phi[0].copy(), theta[0].copy()
    g_fit = np.inf
    for g in range(G):
        x = bloch_solutions(phi, theta, lower, upper)
        fit = bqga_fitness(T, x, limits[0], limits[1], consts, 1e-12, False, balls, f, Xg, counts)
        X[3 * P * g : 3 * P * (g + 1)] = x
        F[3 * P * g : 3 * P * (g + 1)] = fit
        b = np.argmin(fit)
        if fit[b] < g_fit or g == 0:
            g_fit = fit[b]
            c = b % P
            g_phi, g_theta = phi[c].copy(), theta[c].copy()
        phi, theta = rotate_and_mutate(phi, theta, g_phi, g_theta, rotation, flips[g])
    return X, F


class BQGA(NamedTuple):
    """BQGA's settings as :func:`bqga_jump` takes them: the box half-width ``box`` and the
    ``rotation`` step, rad, the ``population``, the ``generations`` after the first, the
    ``mutation`` probability and how many of the best solutions are ``tries`` for a free
    motion."""

    box: float
    population: int
    generations: int
    rotation: float
    mutation: float
    tries: int


@kernel
def bqga_jump(T, Xg, bq, rng, geo, balls, f, memo, counts):
    """BQGA's whole move of Sec. 4.2.4 from joints T trapped while heading for Xg, for a
    checker whose world offers its compiled ``balls``, with the settings ``bq``
    (:class:`BQGA`): the box of +-``bq.box`` rad within the limits of ``geo.arm``, the draws
    from ``rng`` in the reference's order (the initial angles, then every generation's
    mutation flags), :func:`bqga_search`, every solution ranked by fitness (ties to the
    earlier), and the first of the best ``bq.tries`` with a finite fitness whose motion from
    T is provably free (:func:`~.checks.motion_memo`, the checker's memo and counts).
    Returns (whether one was found, its joints (3,), its end point (3,))."""
    arm = geo.arm
    lo, hi = np.empty(3), np.empty(3)
    for k in range(3):
        lo[k] = max(T[k] - bq.box, arm.lower[k]) - T[k]
        hi[k] = min(T[k] + bq.box, arm.upper[k]) - T[k]
    phi = rng.uniform(0.0, 2.0 * np.pi, (bq.population, 3))
    theta = rng.uniform(0.0, np.pi, (bq.population, 3))
    flips = rng.random((bq.generations + 1, bq.population, 3)) < bq.mutation
    limits = np.empty((2, 3))
    limits[0], limits[1] = arm.lower, arm.upper
    X, F = bqga_search(
        phi, theta, flips, lo, hi, bq.rotation, T, limits, arm.consts, balls, f, Xg, counts
    )
    order = np.argsort(F, kind="mergesort")
    q = np.empty(3)
    pts_a, pts_b = np.empty((4, 3)), np.empty((4, 3))
    for t in range(min(bq.tries, len(order))):
        i = order[t]
        if not np.isfinite(F[i]):
            break
        for k in range(3):
            q[k] = T[k] + X[i, k]
        if motion_memo(T, q, pts_a, pts_b, False, False, memo, geo, counts) == FREE:
            arm_points_one(q, arm.consts, pts_b)
            return True, q, pts_b[3].copy()
    return False, q, q
