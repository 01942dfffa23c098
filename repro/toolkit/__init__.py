"""Building blocks for a plug-in planner (:mod:`repro.planners.plugins`), in the style of
pybullet-planning's ``sample_fn`` / ``extend_fn`` / ``collision_fn``: plain callables made
from the :class:`~repro.planners.plugins.Query` a plug-in is handed, every collision
question asked of its one counted checker (so that the plan's ``checks`` and
``motion_checks`` are what it cost).

A configuration here is ``query.joints`` angles (rad): on the PUMA560 its three first,
joints 4-6 moving no link of the collision model (Sec. 3.2; a plug-in's path may give 3 or
6 joints a state); on any other arm every joint.

    from repro import toolkit

    def solve(world, query, params, seed):
        rng = np.random.default_rng(seed)
        sample = toolkit.sample_fn(query, rng)
        free = toolkit.motion_fn(query)
        ...
        return toolkit.shortcut(path, query, rng)

What the checker answers (and what not):

- ``query.checker.colliding(q)``: does the arm at ``q`` touch a ball (Sec. 3.2's link
  capsules against the balls)?  It does **not** look at the joint limits;
  :func:`collision_fn` does both.
- ``query.checker.free(qa, qb)``: is the straight joint motion qa -> qb provably free of
  the balls (an exact adaptive test, not sampling)?  It does not look at the limits
  either; :func:`motion_fn` does (a straight move between two configurations within the
  limits stays within them: the joint ranges form a box).
- The limits are the arm's: ``query.lower``, ``query.upper`` (rad; the PUMA560's Table
  1 for joints 1-3), :func:`limits`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import numpy.typing as npt

from ..planners.motion import motion_steps
from ..planners.plugins import Query
from ..planners.result import REPLAY_STEP

Array = npt.NDArray[np.float64]

__all__ = [
    "Query",
    "collision_fn",
    "configuration",
    "extend_fn",
    "limits",
    "motion_fn",
    "sample_fn",
    "shortcut",
]

def limits(query: Query) -> tuple[Array, Array]:
    """The lower and upper limits of a configuration's joints, rad, shape (joints,) each
    (the PUMA560's joints 1-3: Table 1)."""
    return np.array(query.lower, dtype=float), np.array(query.upper, dtype=float)


def configuration(query: Query, q: npt.ArrayLike) -> Array:
    """``q`` as a toolkit configuration of ``query``'s arm, (joints,) rad: the PUMA560's
    joints 1-3 of 3 or 6 given, another arm's every joint (``query.start`` too)."""
    return _arm(q, query.joints)


LIMIT_TOL = 1e-12
"""rad: how far past a limit a joint may lie and still count as within it (Table 1's
limits as :func:`repro.robot.model.within_limits` reads them)."""


def _inside(q: Array, lo: Array, hi: Array) -> bool:
    return bool(np.all((q >= lo - LIMIT_TOL) & (q <= hi + LIMIT_TOL)))


def _arm(q: npt.ArrayLike, joints: int = 3) -> Array:
    a = np.asarray(q, dtype=float).reshape(-1)
    if joints == 3 and a.shape in ((3,), (6,)):
        return a[:3]
    if joints != 3 and a.shape == (joints,):
        return a
    given = "3 or 6" if joints == 3 else str(joints)
    raise ValueError(f"a configuration has {given} joints, not {a.size}")


def sample_fn(query: Query, rng: np.random.Generator) -> Callable[[], Array]:
    """A sampler of configurations (joints,) rad drawn uniformly within the joint limits from
    ``rng`` (a seeded ``numpy.random.Generator``: the same seed, the same samples).  It
    asks the checker nothing."""
    lo, hi = limits(query)

    def sample() -> Array:
        return rng.uniform(lo, hi)

    return sample


def extend_fn(
    resolution: float = REPLAY_STEP, query: Query | None = None
) -> Callable[[Array, Array], Array]:
    """Joint-space interpolation: ``extend(qa, qb)`` gives the configurations (n, joints)
    from qa to qb (qa left out, qb the last), at most ``resolution`` rad apart in every
    joint (default :data:`~repro.planners.result.REPLAY_STEP`, 0.01 rad); ``query`` says
    the arm (default: the PUMA560's three joints).  It asks nothing."""
    if not resolution > 0:
        raise ValueError(f"resolution {resolution!r}: give a positive number of radians")
    joints = 3 if query is None else query.joints

    def extend(qa: npt.ArrayLike, qb: npt.ArrayLike) -> Array:
        return motion_steps(_arm(qa, joints), _arm(qb, joints), resolution)

    return extend


def collision_fn(query: Query) -> Callable[[Array], bool]:
    """``collides(q)``: True when ``q`` (a configuration, rad) lies outside the joint
    limits or the arm there touches an obstacle.  A configuration within the limits costs
    one counted check; one outside them costs none."""
    checker = query.checker
    lo, hi = limits(query)

    def collides(q: npt.ArrayLike) -> bool:
        a = _arm(q, query.joints)
        if not _inside(a, lo, hi):
            return True
        return bool(checker.colliding(a))

    return collides


def motion_fn(query: Query) -> Callable[[Array, Array], bool]:
    """``free(qa, qb)``: True when both ends lie within the joint limits and the straight
    joint motion between them is provably free of the balls (one counted motion check;
    none when an end is outside the limits)."""
    checker = query.checker
    lo, hi = limits(query)

    def free(qa: npt.ArrayLike, qb: npt.ArrayLike) -> bool:
        a, b = _arm(qa, query.joints), _arm(qb, query.joints)
        if not (_inside(a, lo, hi) and _inside(b, lo, hi)):
            return False
        return bool(checker.free(a, b))

    return free


def shortcut(
    path: Sequence[npt.ArrayLike], query: Query, rng: np.random.Generator, attempts: int = 100
) -> list[Array]:
    """``path`` (configurations, its moves free) shortened by random
    shortcuts: ``attempts`` times two states are drawn from ``rng`` and the states between
    them dropped when the straight move joining them is free (:func:`motion_fn`).  The
    first and the last state are kept; each attempt costs at most one motion check."""
    if attempts < 0:
        raise ValueError(f"attempts {attempts!r}: give a whole number >= 0")
    free = motion_fn(query)
    states = [_arm(q, query.joints).copy() for q in path]
    for _ in range(attempts):
        if len(states) < 3:
            break
        i, j = sorted(rng.choice(len(states), size=2, replace=False))
        if j - i > 1 and free(states[i], states[j]):
            states = states[: i + 1] + states[j:]
    return states
