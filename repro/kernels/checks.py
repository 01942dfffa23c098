"""The checker's verdicts, compiled, each counted where it is computed.

Every kernel here adds what it computes to a ``counts`` array (int64, 3), the counters of
one :class:`repro.planners.motion.Checker`: slot :data:`CHECKS` counts configurations whose
Table 2 verdict or link-ball clearances were computed, :data:`MOTIONS` the motion
validations, :data:`UNPROVEN` those that ended UNPROVEN.  The checker's Python methods and
the compiled searches (the neighbour step, the lattice A*) call these same kernels with
the checker's own array, so a check means the same thing for every planner and is counted
in one place.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .geometry import Arm, Balls, arm_hits, arm_points_one, pair_clearances
from .jit import kernel
from .motion import FREE, UNPROVEN, certify

CHECKS, MOTIONS, UNPROVEN_MOTIONS = 0, 1, 2
"""The slots of a checker's ``counts`` array."""


class Geometry(NamedTuple):
    """What the compiled checker needs: the :class:`~.geometry.Arm`, the
    :class:`~.geometry.Balls` and the motion test's limits (``min_res`` rad, ``max_eval``
    clearances; :data:`repro.planners.motion.MIN_RESOLUTION`, ``MAX_EVALUATIONS``)."""

    arm: Arm
    balls: Balls
    min_res: float
    max_eval: int


def new_counts() -> np.ndarray:
    """A checker's zeroed counters."""
    return np.zeros(3, dtype=np.int64)


@kernel
def config_free(pts, balls, counts):
    """The Table 2 verdict on one configuration's arm points (4, 3): is it free?  One
    check."""
    counts[CHECKS] += 1
    return not arm_hits(pts, balls.centers, balls.inflated)


@kernel
def configs_free(pts, balls, counts):
    """The Table 2 verdicts on many configurations' arm points (n, 4, 3): (n,) free.  n
    checks."""
    out = np.empty(pts.shape[0], dtype=np.bool_)
    for i in range(pts.shape[0]):
        out[i] = not arm_hits(pts[i], balls.centers, balls.inflated)
    counts[CHECKS] += pts.shape[0]
    return out


@kernel
def clearances(pts, balls, out, counts):
    """The link-ball clearances (3, m) of one configuration's arm points (4, 3) into
    ``out``, m.  One check."""
    pair_clearances(pts, balls.centers, balls.radii, balls.link_radius, out)
    counts[CHECKS] += 1


@kernel
def ends_decide(qa, qb, ca, cb, bounds):
    """The first level of :func:`~.motion.certify` without its allocations: are the end
    clearances ``ca``, ``cb`` (3, m), all positive, larger in sum than every link's sweep
    bound?  Then ``certify`` returns FREE having computed no clearance."""
    for k in range(3):
        need = 0.0
        for i in range(3):
            need += abs(qb[i] - qa[i]) * bounds[k, i]
        for j in range(ca.shape[1]):
            if ca[k, j] <= 0.0 or cb[k, j] <= 0.0 or not ca[k, j] + cb[k, j] > need:
                return False
    return True


@kernel
def motion(qa, qb, ca, cb, geo, counts):
    """The exact motion test of qa -> qb (3,) given its ends' clearances ``ca``, ``cb``
    (3, m) (computed and counted by the caller): the verdict code of
    :mod:`~.motion`.  One motion validation, one check per clearance computed in between."""
    counts[MOTIONS] += 1
    if ends_decide(qa, qb, ca, cb, geo.arm.bounds):
        return FREE
    code, used = certify(qa, qb, ca, cb, geo.arm, geo.balls, geo.min_res, geo.max_eval)
    counts[CHECKS] += used
    if code == UNPROVEN:
        counts[UNPROVEN_MOTIONS] += 1
    return code


MEMO_SLOTS = 4
"""How many configurations' clearances a checker remembers (a planner's motions often
share an end: the walk's current joints are the last motion's far end)."""


class Memo(NamedTuple):
    """A checker's remembered clearances, first in first out: the joints ``keys``
    (:data:`MEMO_SLOTS`, 3), their link-ball clearances ``clear`` (MEMO_SLOTS, 3, m) and
    ``state`` (int64, 2): how many slots are filled and which holds the oldest.  A joint
    vector is remembered by its value and sign (0.0 and -0.0 are two keys; every NaN is
    one); a hit does not make an entry younger."""

    keys: np.ndarray
    clear: np.ndarray
    state: np.ndarray


def new_memo(m: int) -> Memo:
    """An empty memo for m balls."""
    return Memo(
        np.zeros((MEMO_SLOTS, 3)), np.zeros((MEMO_SLOTS, 3, m)), np.zeros(2, dtype=np.int64)
    )


@kernel
def memo_find(memo, q):
    """The slot remembering joints q (3,) (the same values and signs; NaN matches NaN), or
    -1."""
    for s in range(memo.state[0]):
        same = True
        for i in range(3):
            a, b = memo.keys[s, i], q[i]
            if a != a or b != b:  # NaN: the same key only as NaN (as bytes compare it)
                if not (a != a and b != b):
                    same = False
            elif not (a == b and math.copysign(1.0, a) == math.copysign(1.0, b)):
                same = False
        if same:
            return s
    return -1


@kernel
def memo_clearances(q, pts, have_pts, memo, geo, out, counts):
    """The clearances (3, m) of joints q (3,) into ``out``: the remembered ones, else
    computed (one check) from its arm points ``pts`` (4, 3) when ``have_pts``, else from q
    (its points written into ``pts``), and remembered, the oldest entry forgotten when the
    memo is full."""
    s = memo_find(memo, q)
    if s >= 0:
        out[:, :] = memo.clear[s]
        return
    if not have_pts:
        arm_points_one(q, geo.arm.consts, pts)
    clearances(pts, geo.balls, out, counts)
    filled, oldest = memo.state[0], memo.state[1]
    if filled < memo.keys.shape[0]:
        s = filled
        memo.state[0] = filled + 1
    else:
        s = oldest
        memo.state[1] = (oldest + 1) % memo.keys.shape[0]
    memo.keys[s] = q
    memo.clear[s] = out


@kernel
def motion_memo(qa, qb, pts_a, pts_b, have_a, have_b, memo, geo, counts):
    """:func:`motion` with its ends' clearances from the checker's ``memo``
    (:func:`memo_clearances`, end a first): the verdict code of :mod:`~.motion`."""
    m = geo.balls.radii.shape[0]
    ca = np.empty((3, m))
    cb = np.empty((3, m))
    memo_clearances(qa, pts_a, have_a, memo, geo, ca, counts)
    memo_clearances(qb, pts_b, have_b, memo, geo, cb, counts)
    return motion(qa, qb, ca, cb, geo, counts)
