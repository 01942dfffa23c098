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

MIN_FORCE, EQ17, POTENTIAL, SCALAR_SUM, SCALAR_ABS = 0, 1, 2, 3, 4
"""The selection rules of Sec. 4.3 step (7), as kernel codes."""
AT_WRIST, AT_ELBOW, AT_LINKS = 0, 1, 2
"""Where the rules evaluate the force: the end; also the elbow's repulsion; also the
elbow's and the two links' midpoints' (``PlannerParams.force_at``)."""


class Rule(NamedTuple):
    """A selection rule of Sec. 4.3 step (7) as the ranking takes it: its ``code``
    (:data:`MIN_FORCE`, :data:`EQ17`, :data:`POTENTIAL`, :data:`SCALAR_SUM`,
    :data:`SCALAR_ABS`), the Eq. (17) step ``l``, m, the significant ``digits`` its keys are
    rounded to, and where it evaluates the force (``at``: :data:`AT_WRIST`,
    :data:`AT_ELBOW`, :data:`AT_LINKS`)."""

    code: int
    l: float
    digits: int
    at: int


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
def point_key(x, y, z, gx, gy, gz, f, code):
    """One point's key under the rule ``code`` towards (gx, gy, gz): |F|^2, the potential,
    F_x + F_y + F_z or its absolute value (Eqs. 15-16, 6 and 12).  A control point off the
    end takes its own position as the target, so only its repulsion counts."""
    if code == POTENTIAL:
        return potential(x, y, z, gx, gy, gz, f)
    fx, fy, fz = force(x, y, z, gx, gy, gz, f)
    if code == SCALAR_SUM:
        return fx + fy + fz
    if code == SCALAR_ABS:
        return abs(fx + fy + fz)
    return fx * fx + fy * fy + fz * fz


@kernel
def control_key(arm, f, code, at, k):
    """The end's key ``k`` plus, in order, the repulsion keys of the control points off the
    end of one candidate's arm points ``arm`` (4, 3): the elbow (``AT_ELBOW``), and then
    the upper arm's and forearm's midpoints (``AT_LINKS``); ``k`` itself at ``AT_WRIST``."""
    if at == AT_WRIST:
        return k
    e = arm[2]
    k += point_key(e[0], e[1], e[2], e[0], e[1], e[2], f, code)
    if at == AT_LINKS:
        for a, b in ((1, 2), (2, 3)):
            mx = 0.5 * (arm[a, 0] + arm[b, 0])
            my = 0.5 * (arm[a, 1] + arm[b, 1])
            mz = 0.5 * (arm[a, 2] + arm[b, 2])
            k += point_key(mx, my, mz, mx, my, mz, f, code)
    return k


@kernel
def rank_neighbours(valid, pts, f, Xg, x_now, rule):
    """The valid neighbours ranked by the selection ``rule`` of Sec. 4.3 step (7) in the
    field ``f``: indices in order of preference, given every neighbour's arm points
    (n, 4, 3).

    Keys are |F|^2 at the candidate's end point (``MIN_FORCE``), its squared distance to
    the Eq. (17) point from ``x_now`` (``EQ17``), the potential U_att + sum U_rep at it
    (``POTENTIAL``) or Eq. (15)'s scalar F_x + F_y + F_z, signed (``SCALAR_SUM``) or
    absolute (``SCALAR_ABS``), plus the control points' repulsion keys (``rule.at``,
    :func:`control_key`); scaled by the power of ten below the largest magnitude and
    rounded to ``rule.digits`` decimals; ties go to the lower index.
    """
    idx = np.empty(valid.shape[0], dtype=np.intp)
    n = 0
    for i in range(valid.shape[0]):
        if valid[i]:
            idx[n] = i
            n += 1
    if n == 0:
        return idx[:0]
    key = np.empty(n)
    gx, gy, gz = Xg[0], Xg[1], Xg[2]
    tx, ty, tz = 0.0, 0.0, 0.0
    l, code = rule.l, rule.code
    if code == EQ17:
        fx, fy, fz = force(x_now[0], x_now[1], x_now[2], gx, gy, gz, f)
        norm = math.sqrt(fx * fx + fy * fy + fz * fz)
        tx, ty, tz = x_now[0], x_now[1], x_now[2]
        if norm > 1e-12:
            tx, ty, tz = tx + l * fx / norm, ty + l * fy / norm, tz + l * fz / norm
    top = 0.0
    for j in range(n):
        p = pts[idx[j], 3]
        if code == EQ17:
            dx, dy, dz = p[0] - tx, p[1] - ty, p[2] - tz
            key[j] = dx * dx + dy * dy + dz * dz
        else:
            k = point_key(p[0], p[1], p[2], gx, gy, gz, f, code)
            key[j] = k if rule.at == AT_WRIST else control_key(pts[idx[j]], f, code, rule.at, k)
        if np.isnan(key[j]) or np.isnan(top):  # as np.abs(key).max(): a NaN wins
            top = np.nan
        else:
            top = max(top, abs(key[j]))
    scale = 1.0  # a key that is not a positive finite number is not scaled (no overflow)
    if 0.0 < top < np.inf:
        scale = 10.0 ** max(-300, math.floor(math.log10(top)))
    digits = 10.0**rule.digits
    for j in range(n):
        key[j] = np.rint((key[j] / scale) * digits)
    sort_by(idx[:n], key)
    return idx[:n]


@kernel
def _before(a, b):
    """The order of a stable sort: a < b, with NaN after every number (numpy's)."""
    if np.isnan(b):
        return not np.isnan(a)
    return a < b


@kernel
def sort_by(idx, key):
    """Sort ``idx`` (n,) and ``key`` (n,) together by key, in place, stably (equal keys
    keep their order; NaN last): the order of ``np.argsort(key, kind="mergesort")``, by
    insertion, for the few keys of one step."""
    for j in range(1, key.shape[0]):
        k, i = key[j], idx[j]
        m = j - 1
        while m >= 0 and _before(k, key[m]):
            key[m + 1], idx[m + 1] = key[m], idx[m]
            m -= 1
        key[m + 1], idx[m + 1] = k, i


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
