"""One neighbour step of Sec. 4.3 (4)-(7), compiled: the joint limits and the ranking of
:func:`repro.planners.neighbours.select` (the arm points come from
:func:`repro.kernels.geometry.neighbour_points`, the verdicts from the checker:
:func:`repro.kernels.checks.configs_free` on a world that offers its compiled balls, the
world itself otherwise)."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .checks import configs_free
from .field import force, potential
from .geometry import neighbour_points
from .jit import kernel

MIN_FORCE, EQ17, POTENTIAL = 0, 1, 2
"""The selection rules of Sec. 4.3 step (7), as kernel codes."""


class Rule(NamedTuple):
    """A selection rule of Sec. 4.3 step (7) as the ranking takes it: its ``code``
    (:data:`MIN_FORCE`, :data:`EQ17`, :data:`POTENTIAL`), the Eq. (17) step ``l``, m, and the
    significant ``digits`` its keys are rounded to."""

    code: int
    l: float
    digits: int


class Neighbours(NamedTuple):
    """The 27 neighbours of Sec. 4.3 step (4): ``offsets`` (27, 3) rad from the current
    joints and their cosines and sines ``trig`` (27, 6)
    (:func:`repro.kernels.geometry.offset_trig`)."""

    offsets: np.ndarray
    trig: np.ndarray


@kernel
def within(T, offsets, lower, upper, valid):
    """Clear ``valid`` where a neighbour T + offsets leaves the joint limits."""
    for i in range(offsets.shape[0]):
        for k in range(3):
            v = T[k] + offsets[i, k]
            if v < lower[k] or v > upper[k]:
                valid[i] = False


@kernel
def rank_neighbours(valid, pts, f, Xg, x_now, rule):
    """The valid neighbours ranked by the selection ``rule`` of Sec. 4.3 step (7) in the
    field ``f``: indices in order of preference, given every neighbour's arm points
    (n, 4, 3).

    Keys are |F|^2 at the candidate's end point (``MIN_FORCE``), its squared distance to
    the Eq. (17) point from ``x_now`` (``EQ17``) or the potential U_att + sum U_rep at it
    (``POTENTIAL``), scaled by the power of ten below the largest and rounded to
    ``rule.digits`` decimals; ties go to the lower index.
    """
    idx = np.flatnonzero(valid)
    if len(idx) == 0:
        return idx
    key = np.empty(len(idx))
    gx, gy, gz = Xg[0], Xg[1], Xg[2]
    tx, ty, tz = 0.0, 0.0, 0.0
    l, code = rule.l, rule.code
    if code == EQ17:
        fx, fy, fz = force(x_now[0], x_now[1], x_now[2], gx, gy, gz, f)
        norm = math.sqrt(fx * fx + fy * fy + fz * fz)
        tx, ty, tz = x_now[0], x_now[1], x_now[2]
        if norm > 1e-12:
            tx, ty, tz = tx + l * fx / norm, ty + l * fy / norm, tz + l * fz / norm
    for j in range(len(idx)):
        p = pts[idx[j], 3]
        if code == EQ17:
            dx, dy, dz = p[0] - tx, p[1] - ty, p[2] - tz
            key[j] = dx * dx + dy * dy + dz * dz
        elif code == POTENTIAL:
            key[j] = potential(p[0], p[1], p[2], gx, gy, gz, f)
        else:
            fx, fy, fz = force(p[0], p[1], p[2], gx, gy, gz, f)
            key[j] = fx * fx + fy * fy + fz * fz
    top = key.max()
    scale = 1.0  # a key that is not a positive finite number is not scaled (no overflow)
    if 0.0 < top < np.inf:
        scale = 10.0 ** max(-300, math.floor(math.log10(top)))
    rounded = np.rint((key / scale) * 10.0**rule.digits)
    return idx[np.argsort(rounded, kind="mergesort")]


@kernel
def compiled_step(T, nb, arm, balls, f, Xg, x_now, rule, pts, counts):
    """One whole step in one call, for a checker whose world offers its compiled
    ``balls``: the neighbours' arm points into ``pts``, their Table 2 verdicts (counted in
    the checker's ``counts``), the limits and the ranking (the same kernels the split path
    runs one by one).  Returns the ranked indices of the valid neighbours."""
    neighbour_points(T, nb.trig, arm.consts, pts)
    valid = configs_free(pts, balls, counts)
    within(T, nb.offsets, arm.lower, arm.upper, valid)
    return rank_neighbours(valid, pts, f, Xg, x_now, rule)
