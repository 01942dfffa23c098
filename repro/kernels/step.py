"""One neighbour step of Sec. 4.3 (4)-(7), compiled: the joint limits and the ranking of
:func:`repro.planners.neighbours.select` (the arm points come from
:func:`repro.kernels.geometry.neighbour_points`, the verdicts from the world)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .field import force, potential
from .geometry import arms_hit, neighbour_points

MIN_FORCE, EQ17, POTENTIAL = 0, 1, 2
"""The selection rules of Sec. 4.3 step (7), as kernel codes."""


@njit(cache=True)
def within(T, offsets, lower, upper, valid):
    """Clear ``valid`` where a neighbour T + offsets leaves the joint limits."""
    for i in range(offsets.shape[0]):
        for k in range(3):
            v = T[k] + offsets[i, k]
            if v < lower[k] or v > upper[k]:
                valid[i] = False


@njit(cache=True)
def rank_neighbours(valid, pts, f_centers, f_radii, f_rho0, k_att, eta, Xg, x_now, rule, l, digits):
    """The valid neighbours ranked by the selection rule of Sec. 4.3 step (7): indices in
    order of preference, given every neighbour's arm points (n, 4, 3).

    Keys are |F|^2 at the candidate's end point (``MIN_FORCE``), its squared distance to
    the Eq. (17) point from ``x_now`` (``EQ17``) or the potential U_att + sum U_rep at it
    (``POTENTIAL``), scaled by the power of ten below the largest and rounded to ``digits``
    decimals; ties go to the lower index.
    """
    idx = np.flatnonzero(valid)
    if len(idx) == 0:
        return idx
    key = np.empty(len(idx))
    gx, gy, gz = Xg[0], Xg[1], Xg[2]
    tx, ty, tz = 0.0, 0.0, 0.0
    if rule == EQ17:
        fx, fy, fz = force(
            x_now[0], x_now[1], x_now[2], gx, gy, gz, f_centers, f_radii, f_rho0, k_att, eta
        )
        norm = math.sqrt(fx * fx + fy * fy + fz * fz)
        tx, ty, tz = x_now[0], x_now[1], x_now[2]
        if norm > 1e-12:
            tx, ty, tz = tx + l * fx / norm, ty + l * fy / norm, tz + l * fz / norm
    for j in range(len(idx)):
        p = pts[idx[j], 3]
        if rule == EQ17:
            dx, dy, dz = p[0] - tx, p[1] - ty, p[2] - tz
            key[j] = dx * dx + dy * dy + dz * dz
        elif rule == POTENTIAL:
            key[j] = potential(p[0], p[1], p[2], gx, gy, gz, f_centers, f_radii, f_rho0, k_att, eta)
        else:
            fx, fy, fz = force(p[0], p[1], p[2], gx, gy, gz, f_centers, f_radii, f_rho0, k_att, eta)
            key[j] = fx * fx + fy * fy + fz * fz
    top = key.max()
    scale = 1.0  # a key that is not a positive finite number is not scaled (no overflow)
    if 0.0 < top < np.inf:
        scale = 10.0 ** max(-300, math.floor(math.log10(top)))
    rounded = np.rint((key / scale) * 10.0**digits)
    return idx[np.argsort(rounded, kind="mergesort")]


@njit(cache=True)
def analytic_step(
    T, offsets, trig, consts, lower, upper, centers, inflated, f_centers, f_radii, f_rho0,
    k_att, eta, Xg, x_now, rule, l, digits, pts,
):  # fmt: skip
    """One whole step on the analytic world in one call: the neighbours' arm points into
    ``pts``, the Table 2 test, the limits and the ranking (the same kernels the split path
    runs one by one).  Returns the ranked indices of the valid neighbours."""
    neighbour_points(T, trig, consts, pts)
    valid = ~arms_hit(pts, centers, inflated)
    within(T, offsets, lower, upper, valid)
    return rank_neighbours(
        valid, pts, f_centers, f_radii, f_rho0, k_att, eta, Xg, x_now, rule, l, digits
    )
