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
def certify(qa, qb, ca, cb, arm, balls, min_res, max_eval):
    """(verdict code, clearances computed) for the motion qa -> qb (3,) with end clearances
    ``ca``, ``cb`` (3, m), the :class:`~.geometry.Arm` (its lever arms bound the sweep) and
    the :class:`~.geometry.Balls`; halves shorter than ``min_res`` rad, or more than
    ``max_eval`` clearances, are UNPROVEN."""
    bounds, consts = arm.bounds, arm.consts
    centers, radii, link_radius = balls.centers, balls.radii, balls.link_radius
    m = centers.shape[0]
    for k in range(3):
        for j in range(m):
            if ca[k, j] <= 0.0 or cb[k, j] <= 0.0:
                return COLLIDES, 0
    A = np.empty((1, 3))
    B = np.empty((1, 3))
    CA = np.empty((1, 3, m))
    CB = np.empty((1, 3, m))
    A[0], B[0], CA[0], CB[0] = qa, qb, ca, cb
    used = 0
    pts = np.empty((4, 3))
    while True:
        n = A.shape[0]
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
        idx = np.flatnonzero(is_open)
        n_open = len(idx)
        if n_open == 0:
            return FREE, used
        if shortest <= min_res or used + n_open > max_eval:
            return UNPROVEN, used
        A2 = np.empty((2 * n_open, 3))
        B2 = np.empty((2 * n_open, 3))
        CA2 = np.empty((2 * n_open, 3, m))
        CB2 = np.empty((2 * n_open, 3, m))
        hit = False
        for t in range(n_open):
            s = idx[t]
            mid = 0.5 * (A[s] + B[s])
            arm_points_one(mid, consts, pts)
            cm = np.empty((3, m))
            pair_clearances(pts, centers, radii, link_radius, cm)
            for k in range(3):
                for j in range(m):
                    if cm[k, j] <= 0.0:
                        hit = True
            A2[t], B2[t], CA2[t], CB2[t] = A[s], mid, CA[s], cm
            A2[n_open + t], B2[n_open + t] = mid, B[s]
            CA2[n_open + t], CB2[n_open + t] = cm, CB[s]
        used += n_open
        if hit:
            return COLLIDES, used
        A, B, CA, CB = A2, B2, CA2, CB2
