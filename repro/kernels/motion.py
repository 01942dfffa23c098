"""The exact adaptive motion test of :func:`repro.planners.motion.certify`, compiled.

The open halves of each level are split together and their midpoints' clearances computed
before any is inspected, as in the reference, so the verdict and the number of clearances
computed are the same (up to a clearance sum that ties its bound to the last bit: the
reference sums the bound with a matrix product, the kernel in order).
"""

from __future__ import annotations

import numpy as np

from .geometry import arm_points_one, pair_clearances
from .jit import kernel

FREE, COLLIDES, UNPROVEN = 0, 1, 2
"""The verdicts as kernel codes."""


@kernel
def touches(c):
    """Whether any clearance of ``c`` (3, m) is <= 0: a link touches a ball."""
    for k in range(c.shape[0]):
        for j in range(c.shape[1]):
            if c[k, j] <= 0.0:
                return True
    return False


@kernel
def open_halves(A, B, CA, CB, bounds):
    """Which halves A[s] -> B[s] (n, 3) their end clearances CA[s], CB[s] (3, m) do not
    prove free (the sweep bound ``bounds`` (3, 3) times the joint steps reaches the sum of
    the ends' clearances for some link and ball), and the largest joint step of the
    shortest of them, rad (inf when none is open)."""
    n, m = A.shape[0], CA.shape[2]
    is_open = np.zeros(n, dtype=np.bool_)
    shortest = np.inf
    for s in range(n):
        span = 0.0
        for k in range(3):
            need = 0.0
            for i in range(3):
                need += abs(B[s, i] - A[s, i]) * bounds[k, i]
            for j in range(m):
                if not CA[s, k, j] + CB[s, k, j] > need:
                    is_open[s] = True
        if is_open[s]:
            for i in range(3):
                span = max(span, abs(B[s, i] - A[s, i]))
            shortest = min(shortest, span)
    return is_open, shortest


@kernel
def split_halves(idx, A, B, CA, CB, consts, balls):
    """The open halves ``idx`` of A -> B split at their midpoints, with the midpoints'
    clearances computed: (A2, B2, CA2, CB2) of the 2 len(idx) new halves (the first
    halves, then the second ones), and whether some midpoint collides."""
    centers, radii, link_radius = balls.centers, balls.radii, balls.link_radius
    n_open, m = len(idx), CA.shape[2]
    A2 = np.empty((2 * n_open, 3))
    B2 = np.empty((2 * n_open, 3))
    CA2 = np.empty((2 * n_open, 3, m))
    CB2 = np.empty((2 * n_open, 3, m))
    pts = np.empty((4, 3))
    hit = False
    for t in range(n_open):
        s = idx[t]
        mid = 0.5 * (A[s] + B[s])
        arm_points_one(mid, consts, pts)
        cm = np.empty((3, m))
        pair_clearances(pts, centers, radii, link_radius, cm)
        hit = hit or touches(cm)
        A2[t], B2[t], CA2[t], CB2[t] = A[s], mid, CA[s], cm
        A2[n_open + t], B2[n_open + t] = mid, B[s]
        CA2[n_open + t], CB2[n_open + t] = cm, CB[s]
    return A2, B2, CA2, CB2, hit


@kernel
def certify(qa, qb, ca, cb, arm, balls, min_res, max_eval):
    """(verdict code, clearances computed) for the motion qa -> qb (3,) with end clearances
    ``ca``, ``cb`` (3, m), the :class:`~.geometry.Arm` (its lever arms bound the sweep) and
    the :class:`~.geometry.Balls`; halves shorter than ``min_res`` rad, or more than
    ``max_eval`` clearances, are UNPROVEN."""
    if touches(ca) or touches(cb):
        return COLLIDES, 0
    m = balls.centers.shape[0]
    A = np.empty((1, 3))
    B = np.empty((1, 3))
    CA = np.empty((1, 3, m))
    CB = np.empty((1, 3, m))
    A[0], B[0], CA[0], CB[0] = qa, qb, ca, cb
    used = 0
    while True:
        is_open, shortest = open_halves(A, B, CA, CB, arm.bounds)
        idx = np.flatnonzero(is_open)
        n_open = len(idx)
        if n_open == 0:
            return FREE, used
        if shortest <= min_res or used + n_open > max_eval:
            return UNPROVEN, used
        A, B, CA, CB, hit = split_halves(idx, A, B, CA, CB, arm.consts, balls)
        used += n_open
        if hit:
            return COLLIDES, used
